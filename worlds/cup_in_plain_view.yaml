# The room of worlds/homemate_room.yaml with the yellow cup moved to the table's near (south-west)
# corner and the robot starting in front of it, 0.85 m away, so that the cup is in plain view of
# the first look. (From the corner start of homemate_room.yaml, 1.4 m away and seen at a grazing
# angle, one look gave the cup a posterior of 0.28 to 0.79: in view, but not confirmed.)
# Keep the rest in step with homemate_room.yaml.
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

# The clutter of homemate_room.yaml; the cup is on the near corner instead of between the two
# cereal boxes. Table top spans x [0.8, 1.4], y [1.5, 2.1]; every object stays >= 2 cm from its neighbours and
# >= 4 cm inside the table edge.
objects:
  - model: yellow_cup
    table: table
    xy_m: [0.90, 1.60]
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
  # In front of the table's near corner, facing the table centre:
  # atan2(1.8 - 0.85, 1.1 - 0.5) = 57.7 deg.
  start: {x_m: 0.5, y_m: 0.85, yaw_deg: 57.7}
  pan_deg: 0
  # Negative looks down.
  tilt_deg: -18

kinect: {ideal: false}
