# The case study under a dim light: the ceiling light at 15 % and little ambient light, so the
# geometric features must carry the recognition. Schema: docs/scenarios.md.
world: ../worlds/homemate_room.yaml
target: yellow_cup
seed: 7
light_scale: 0.15
search:
  planner: proposed
  stop: {max_poses: 6}
