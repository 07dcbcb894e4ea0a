# Randomized occlusion study: the yellow cup on one of one or two tables placed anywhere in the
# room, with clutter and occluders drawn from the seed; 200 worlds per condition, every planner
# on each world (paired). Schema: docs/studies.md.
study: occlusion_study
seed: 1
trials: 200
budget: {max_poses: 8, confirmation_threshold: 0.9}
targets: [yellow_cup]
planners: [proposed, occlusion_blind, nearest, coverage, random]
worlds:
  base: ../worlds/homemate_room.yaml
  tables: {count: [1, 2], x_m: [0.6, 0.9], y_m: [0.6, 0.8], height_m: [0.68, 0.78], centred: false}
  clutter: {count: [3, 7], placement: [apart, touching]}
  light_scale: [0.6, 1.2]
  robot_start: any_corner
conditions:
  - name: no_occluder
    worlds: {occluders: {where: none}}
  - name: in_front
    worlds: {occluders: {count: [1, 2], where: between_target_and_start}}
  - name: around
    worlds: {occluders: {count: [2, 3], where: around_target}}
