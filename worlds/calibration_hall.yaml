# A 9 m x 9 m hall with the room's table, light and robot, for calibrating the search's detection
# table (`cogrec calibrate --world worlds/calibration_hall.yaml`): the HomeMate room is too small to
# stand 2.2 to 4 m from its table. `cogrec calibrate` puts the target alone on the table and raises
# or lowers the table for each viewing angle; the objects below are only the world's own.
# Schema: docs/world_schema.md. Lengths [m], angles [deg].
seed: 7
catalogue: ../models/catalogue.yaml

room:
  width_m: 9.0
  length_m: 9.0
  wall_height_m: 2.4
  wall_thickness_m: 0.1
  floor_rgb: [0.55, 0.5, 0.45]
  wall_rgb: [0.85, 0.85, 0.8]

tables:
  - name: table
    center_m: [4.5, 4.5]
    size_m: [0.6, 0.6, 0.73]
    yaw_deg: 0
    top_thickness_m: 0.03
    rgb: [0.6, 0.45, 0.3]

objects:
  - model: yellow_cup
    table: table
    xy_m: [4.5, 4.5]
    yaw_deg: 0

# The room's light: the same height above the table and intensity, so that light factors mean the
# same in both worlds.
ambient: 0.15
lights:
  - {position_m: [4.5, 4.5, 2.3], intensity: 1.0, rgb: [1, 1, 1]}

robot:
  urdf: ../models/robot/homemate.urdf
  start: {x_m: 1.0, y_m: 1.0, yaw_deg: 45}
  pan_deg: 0
  tilt_deg: -18

kinect: {ideal: false}
