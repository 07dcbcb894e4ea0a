# BM_StudyThroughput's study: case-study-sized trials (one 0.6 m table in the middle of the room,
# the cup with 3 to 5 objects and one or two occluders in front of it, the robot in a corner, a
# budget of 5 poses), 16 worlds, the proposed planner. Schema: docs/studies.md.
study: throughput
seed: 3
trials: 16
budget: {max_poses: 5, confirmation_threshold: 0.9}
targets: [yellow_cup]
planners: [proposed]
worlds:
  base: ../../worlds/homemate_room.yaml
  tables: {count: [1, 1], centred: true}
  clutter: {count: [3, 5]}
  occluders: {count: [1, 2], where: between_target_and_start}
  robot_start: corner
