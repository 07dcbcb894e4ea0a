# The case study's room (homemate_room.yaml) with a bench across its whole width between the
# robot's corner and the table: every standing cell beyond it is out of the robot's reach, so the
# search can look at the table only from the near side, over the bench (issue 15, limits: a
# target the base cannot reach). Everything else is as in homemate_room.yaml.
# Schema: docs/world_schema.md. World frame: origin at a floor corner, x along the width, y along
# the length, z up; lengths [m], angles [deg].
seed: 7
catalogue: ../models/catalogue.yaml

room:
  width_m: 2.2
  length_m: 3.6
  wall_height_m: 2.4
  wall_thickness_m: 0.1
  floor_rgb: [0.55, 0.5, 0.45]
  wall_rgb: [0.85, 0.85, 0.8]

tables:
  - name: table
    center_m: [1.1, 1.8]
    size_m: [0.6, 0.6, 0.73]
    yaw_deg: 0
    top_thickness_m: 0.03
    rgb: [0.6, 0.45, 0.3]
  # Wall to wall, 0.5 m lower than the table: nothing stands on it.
  - name: bench
    center_m: [1.1, 1.0]
    size_m: [2.2, 0.3, 0.45]
    top_thickness_m: 0.03
    rgb: [0.35, 0.3, 0.25]

# The cup sits on the line from the robot's start to the table centre (heading 63.4 deg), with a
# cereal box 11 cm in front of it and a larger one 11.5 cm behind it, both turned face-on to that
# line: it is hidden from the start corner and from the far (north-east) side, fully visible from
# the south-east side of the table (around x 1.9, y 1.4) and partly from the east and west.
# Table top spans x [0.8, 1.4], y [1.5, 2.1]; every object stays >= 2 cm from its neighbours and
# >= 4 cm inside the table edge.
objects:
  - model: yellow_cup
    table: table
    xy_m: [1.1, 1.8]
    yaw_deg: 0
  - model: cereal_box_a
    table: table
    xy_m: [1.051, 1.702]
    yaw_deg: -26.6
  - model: cereal_box_b
    table: table
    xy_m: [1.151, 1.903]
    yaw_deg: -26.6
  # Clutter: partly hides the cup from the west.
  - model: green_bottle
    table: table
    xy_m: [0.96, 1.85]
    yaw_deg: 0
  - model: orange_jar
    table: table
    xy_m: [1.29, 1.99]
    yaw_deg: 0
  # Random spots (drawn from the seed), kept clear of the cup's south-east line of sight.
  - model: red_can
    table: table
    region: {center_m: [0.13, -0.19], size_m: [0.05, 0.04]}
  - model: blue_box
    table: table
    region: {center_m: [-0.17, 0.185], size_m: [0.06, 0.03]}

ambient: 0.15
lights:
  - {position_m: [1.1, 1.8, 2.3], intensity: 1.0, rgb: [1, 1, 1]}

robot:
  urdf: ../models/robot/homemate.urdf
  # In the corner, facing the table centre: atan2(1.8 - 0.4, 1.1 - 0.4) = 63.4 deg.
  start: {x_m: 0.4, y_m: 0.4, yaw_deg: 63.4}
  pan_deg: 0
  # Negative looks down.
  tilt_deg: -18

kinect: {ideal: false}
