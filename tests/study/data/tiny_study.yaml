# A small study for the tests: 2 conditions x 1 target x 3 worlds x 2 planners = 12 trials,
# a short budget. Schema: docs/studies.md.
study: tiny
seed: 5
trials: 3
budget: {max_poses: 3, confirmation_threshold: 0.9}
targets: [yellow_cup]
planners: [proposed, occlusion_blind]
worlds:
  base: ../../../worlds/homemate_room.yaml
  tables: {count: [1, 2], x_m: [0.6, 0.8], y_m: [0.6, 0.7], height_m: [0.7, 0.76], centred: false}
  clutter: {count: [2, 4], placement: [apart, touching]}
  robot_start: any_corner
conditions:
  - name: open
  - name: hidden
    worlds: {occluders: {count: [1, 2], where: between_target_and_start}}
