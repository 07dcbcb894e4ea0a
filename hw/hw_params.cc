#include "hw/hw_params.h"

namespace cogrec::hw {

const char* ToString(CameraSource source) {
  switch (source) {
    case CameraSource::kFreenect: return "freenect";
    case CameraSource::kRos: return "ros";
  }
  return "?";
}

bool HwBackendParams::IsValid(std::string* error) const {
  if (!(head_tolerance_rad > 0.0)) {
    *error = "head.tolerance_deg: must be positive";
  } else if (!(head_settle_s >= 0.0)) {
    *error = "head.settle_s: must be zero or positive";
  } else if (!(max_stream_skew_s > 0.0)) {
    *error = "camera_topics.max_skew_s: must be positive";
  } else if (!(min_range_m > 0.0 && max_range_m > min_range_m)) {
    *error = "range_m: must be two numbers 0 < min < max";
  } else if (!(connect_timeout_s > 0.0 && capture_timeout_s > 0.0 && transform_timeout_s > 0.0)) {
    *error = "timeouts: each must be positive";
  } else if (!motion_timeouts.IsValid(error)) {
    *error = "timeouts." + *error;
  } else if (freenect_device_index < 0) {
    *error = "freenect.device_index: must be zero or positive";
  } else {
    return true;
  }
  return false;
}

namespace {

// A ROS name (topic, frame, action): non-empty, no spaces.
std::string Name(const YamlReader& block, const std::string& key, const std::string& fallback) {
  const std::string name = block.String(key, fallback);
  if (name.empty() || name.find_first_of(" \t") != std::string::npos) {
    block.Fail(key, "must be a ROS name without spaces, got '" + name + "'");
  }
  return name;
}

double Positive(const YamlReader& block, const std::string& key, double fallback) {
  return block.PositiveNumber(key, fallback);
}

}  // namespace

HwBackendParams ReadHwBackendParams(const YamlReader& hw) {
  HwBackendParams p;
  p.camera = hw.Choice("camera", {"ros", "freenect"}, "ros") == "freenect" ? CameraSource::kFreenect
                                                                           : CameraSource::kRos;
  p.master_uri = hw.String("master_uri", "");
  p.node_name = Name(hw, "node_name", p.node_name);
  p.move_base_action = Name(hw, "move_base_action", p.move_base_action);

  const YamlReader frames = hw.OptionalMap("frames");
  p.map_frame = Name(frames, "map", p.map_frame);
  p.base_frame = Name(frames, "base", p.base_frame);
  p.camera_frame = Name(frames, "camera", p.camera_frame);
  p.depth_frame = Name(frames, "depth", p.depth_frame);
  frames.Finish();

  const YamlReader head = hw.OptionalMap("head");
  p.pan_command_topic = Name(head, "pan_command_topic", p.pan_command_topic);
  p.tilt_command_topic = Name(head, "tilt_command_topic", p.tilt_command_topic);
  p.joint_states_topic = Name(head, "joint_states_topic", p.joint_states_topic);
  p.pan_joint = Name(head, "pan_joint", p.pan_joint);
  p.tilt_joint = Name(head, "tilt_joint", p.tilt_joint);
  p.head_tolerance_rad =
      Positive(head, "tolerance_deg", p.head_tolerance_rad * 180.0 / M_PI) * M_PI / 180.0;
  p.head_settle_s = head.NonNegativeNumber("settle_s", p.head_settle_s);
  head.Finish();

  const YamlReader topics = hw.OptionalMap("camera_topics");
  p.rgb_topic = Name(topics, "rgb", p.rgb_topic);
  p.depth_topic = Name(topics, "depth", p.depth_topic);
  p.camera_info_topic = Name(topics, "camera_info", p.camera_info_topic);
  p.max_stream_skew_s = Positive(topics, "max_skew_s", p.max_stream_skew_s);
  topics.Finish();

  const YamlReader freenect = hw.OptionalMap("freenect");
  p.freenect_device_index = freenect.Integer("device_index", p.freenect_device_index);
  if (p.freenect_device_index < 0) freenect.Fail("device_index", "must be zero or positive");
  if (freenect.Has("registration_file")) {
    p.freenect_registration_file = freenect.ExistingPath("registration_file");
  }
  freenect.Finish();

  const std::vector<double> range =
      hw.Numbers("range_m", 2, {p.min_range_m, p.max_range_m}, /*positive=*/true);
  if (!(range[1] > range[0])) hw.Fail("range_m", "the maximum must be above the minimum");
  p.min_range_m = range[0];
  p.max_range_m = range[1];

  const YamlReader timeouts = hw.OptionalMap("timeouts");
  p.connect_timeout_s = Positive(timeouts, "connect_s", p.connect_timeout_s);
  p.capture_timeout_s = Positive(timeouts, "capture_s", p.capture_timeout_s);
  p.transform_timeout_s = Positive(timeouts, "transform_s", p.transform_timeout_s);
  p.motion_timeouts.move_s = Positive(timeouts, "move_s", p.motion_timeouts.move_s);
  p.motion_timeouts.head_s = Positive(timeouts, "head_s", p.motion_timeouts.head_s);
  timeouts.Finish();
  hw.Finish();

  std::string error;
  if (!p.IsValid(&error)) hw.Fail("", error);
  return p;
}

bool HwBackendBuilt() {
#ifdef COGREC_HAVE_ROS
  return true;
#else
  return false;
#endif
}

}  // namespace cogrec::hw
