#pragma once

#include <string>

#include "core/robot_backend.h"
#include "core/yaml_reader.h"

namespace cogrec::hw {

// Where the real robot's frames come from: libfreenect on this computer, or the standard ROS
// camera topics (openni_launch / freenect_launch on the robot).
enum class CameraSource { kFreenect, kRos };
const char* ToString(CameraSource source);

// The real robot (a scenario's `hw:` block, docs/hardware.md): the base through move_base and
// TF, the head through command topics and joint_states, the camera through libfreenect or ROS.
struct HwBackendParams {
  CameraSource camera = CameraSource::kRos;

  // ROS: the master (empty: $ROS_MASTER_URI) and this node's name.
  std::string master_uri;
  std::string node_name = "cogrec";
  // TF frames: the map W, the base, the RGB and depth optical frames (used when an image's
  // header names none, and for libfreenect frames).
  std::string map_frame = "map";
  std::string base_frame = "base_link";
  std::string camera_frame = "camera_rgb_optical_frame";
  std::string depth_frame = "camera_depth_optical_frame";
  // The move_base action server's name.
  std::string move_base_action = "move_base";
  // The head: std_msgs/Float64 position commands [rad] and the joints' names in joint_states.
  std::string pan_command_topic = "/head/pan_controller/command";
  std::string tilt_command_topic = "/head/tilt_controller/command";
  std::string joint_states_topic = "/joint_states";
  std::string pan_joint = "head_pan_joint";
  std::string tilt_joint = "head_tilt_joint";
  // The head has reached a command when both joints are within this of it [rad] and have stayed
  // so for head_settle_s [s].
  double head_tolerance_rad = 0.02;
  double head_settle_s = 0.3;
  // The camera topics (camera source ros): RGB, depth registered to RGB, and RGB camera_info.
  std::string rgb_topic = "/camera/rgb/image_color";
  std::string depth_topic = "/camera/depth_registered/image_raw";
  std::string camera_info_topic = "/camera/rgb/camera_info";
  // RGB and depth images further apart than this are not one frame [s].
  double max_stream_skew_s = 0.1;
  // libfreenect (camera source freenect): the device and its registration file (empty: the
  // device's own data).
  int freenect_device_index = 0;
  std::string freenect_registration_file;
  // Depth range the search's camera model assumes [m].
  double min_range_m = kKinectMinRangeM;
  double max_range_m = kKinectMaxRangeM;
  // Timeouts [s]: the master, action server and first camera_info at start; a capture; a TF
  // lookup.
  double connect_timeout_s = 5.0;
  double capture_timeout_s = 2.0;
  double transform_timeout_s = 1.0;
  // A base goal and the head's settling (timeouts.move_s, head_s): the errand loop applies them.
  MotionTimeouts motion_timeouts;

  // Error names the key as the scenario's hw block spells it and the rule.
  bool IsValid(std::string* error) const;
};

// Reads a scenario's `hw:` block; unknown keys and bad values throw InputError naming the file
// and the key path (hw.timeouts.capture_s: must be positive).
HwBackendParams ReadHwBackendParams(const YamlReader& hw);

// Whether this build has the ROS 1 backend (ROS was found when it was configured).
bool HwBackendBuilt();

}  // namespace cogrec::hw
