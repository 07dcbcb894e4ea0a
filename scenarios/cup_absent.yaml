# The clutter of the case study without the cup: the run must end "not found" once the belief is
# exhausted or the budget runs out, not loop. Schema: docs/scenarios.md.
world: ../worlds/cup_absent.yaml
target: yellow_cup
seed: 7
search:
  planner: proposed
  stop: {max_poses: 6}
