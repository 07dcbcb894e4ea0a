# The case study with a bench across the room between the robot and the table
# (worlds/cup_behind_a_barrier.yaml): the base cannot reach any pose beyond it. The run must plan
# only poses it can drive to and end cleanly, found from the near side or "not found" within the
# budget. Schema: docs/scenarios.md.
world: ../worlds/cup_behind_a_barrier.yaml
target: yellow_cup
seed: 7
light_scale: 1.0
search:
  planner: proposed
  stop: {confirmation_threshold: 0.9, max_poses: 5}
