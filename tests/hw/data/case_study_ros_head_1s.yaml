# The ROS case study (case_study_ros.yaml) with 1 s for the head to settle, for the test robot whose
# head stops short of its commands (ros_backend_test). The paper's case study: the same world,
# seed and search as scenarios/paper_case_study.yaml, the robot through ROS with its camera on the
# standard topics. The master comes from $ROS_MASTER_URI.
world: ../../../worlds/homemate_room.yaml
target: yellow_cup
seed: 7
search:
  planner: proposed
  stop: {confirmation_threshold: 0.9, max_poses: 5}
backend: hw
hw:
  camera: ros
  head:
    pan_command_topic: /head/pan_controller/command
    tilt_command_topic: /head/tilt_controller/command
    pan_joint: head_pan_joint
    tilt_joint: head_tilt_joint
  timeouts: {connect_s: 10, capture_s: 3, transform_s: 1, move_s: 30, head_s: 1}
