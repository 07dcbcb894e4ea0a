# A 10,000-trial study with planning only (docs/studies.md, "Planning only"): the worlds of
# occlusion_study.yaml's distribution and a fourth, heavily cluttered condition, 500 worlds per
# condition, every planner on each world (4 x 500 x 5 = 10,000 trials). No frame is rendered for a
# look and nothing is recognised: the looks are synthesized from the settled boxes and the target
# is recognised at the detection table's rate. The worlds are still drawn, settled and rendered for
# their ground truth (findable or not), as in a full study.
study: planning_study
seed: 11
mode: planning_only
trials: 500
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
  - name: heavy_clutter
    worlds:
      clutter: {count: [8, 12], placement: [apart, touching, stacked]}
      occluders: {count: [1, 2], where: around_target}
