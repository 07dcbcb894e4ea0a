# The paper's case study (section 4, Figs. 7 to 9): one 0.6 x 0.6 m table with cluttered objects
# in the 2.2 x 3.6 m room, the yellow cup between two cereal boxes so that only the accessible
# (south-east) side sees it, the robot starting in a corner. Schema: docs/scenarios.md.
world: ../worlds/homemate_room.yaml
target: yellow_cup
seed: 7
light_scale: 1.0
search:
  planner: proposed
  stop: {confirmation_threshold: 0.9, max_poses: 5}
