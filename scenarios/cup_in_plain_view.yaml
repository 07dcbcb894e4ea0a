# The cup on the near corner of the table, in plain view of the robot's start 0.85 m away: found
# at the first pose. Schema: docs/scenarios.md.
world: ../worlds/cup_in_plain_view.yaml
target: yellow_cup
seed: 7
search:
  planner: proposed
  stop: {max_poses: 5}
