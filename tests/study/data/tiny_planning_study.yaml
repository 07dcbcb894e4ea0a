# tiny_study.yaml with planning only (docs/studies.md, "Planning only"): the same name, seed and
# worlds, so its world files and ground truth equal the full study's; every planner.
study: tiny
seed: 5
mode: planning_only
trials: 3
budget: {max_poses: 3, confirmation_threshold: 0.9}
targets: [yellow_cup]
planners: [proposed, occlusion_blind, nearest, coverage, random]
worlds:
  base: ../../../worlds/homemate_room.yaml
  tables: {count: [1, 2], x_m: [0.6, 0.8], y_m: [0.6, 0.7], height_m: [0.7, 0.76], centred: false}
  clutter: {count: [2, 4], placement: [apart, touching]}
  robot_start: any_corner
conditions:
  - name: open
  - name: hidden
    worlds: {occluders: {count: [1, 2], where: between_target_and_start}}
