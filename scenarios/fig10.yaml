# The paper's Fig. 10 protocol (section 4): each of the 7 targets, 3 runs under each of 4
# conditions, the maximum number of poses recorded. One 0.6 x 0.6 m table in the middle of the
# 2.2 x 3.6 m room, the robot starting in a corner; every run draws its own clutter and target
# placement from its seed. `occlusion_blind` runs on the same worlds for a paired comparison.
# Schema: docs/studies.md.
study: fig10
seed: 10
trials: 3
budget: {max_poses: 10, confirmation_threshold: 0.9}
targets: [yellow_cup, red_can, green_bottle, blue_box, white_bowl, orange_jar, purple_prism]
planners: [proposed, occlusion_blind]
worlds:
  base: ../worlds/homemate_room.yaml
  tables: {count: [1, 1], x_m: [0.6, 0.6], y_m: [0.6, 0.6], height_m: [0.73, 0.73], centred: true}
  clutter: {count: [3, 5], placement: [apart]}
  occluders: {where: none}
  light_scale: [1.0, 1.0]
  robot_start: corner
conditions:
  - name: normal_light
  - name: dim_light
    worlds: {light_scale: [0.25, 0.25]}
  - name: occlusion
    worlds: {occluders: {count: [2, 2], where: between_target_and_start}}
  - name: heavy_clutter
    worlds: {clutter: {count: [8, 12], placement: [apart, touching]}}
