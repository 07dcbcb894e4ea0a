#include "sim/robot_model.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/input_error.h"

namespace cogrec::sim {
namespace {

constexpr const char* kBaseLink = "base_link";
constexpr const char* kPanJoint = "pan_joint";
constexpr const char* kTiltJoint = "tilt_joint";
constexpr const char* kRgbFrame = "camera_rgb_optical_frame";
constexpr const char* kDepthFrame = "camera_depth_optical_frame";
constexpr const char* kRequiredLinks =
    "base_link, camera_rgb_optical_frame, camera_depth_optical_frame";
constexpr const char* kRequiredJoints = "pan_joint, tilt_joint";

// Keeps the first error urdfdom logs while parsing, so that it can go into the exception's one
// line instead of onto stderr.
class ParseErrorCapture final : public console_bridge::OutputHandler {
 public:
  ParseErrorCapture() { console_bridge::useOutputHandler(this); }
  ~ParseErrorCapture() override { console_bridge::restorePreviousOutputHandler(); }
  ParseErrorCapture(const ParseErrorCapture&) = delete;
  ParseErrorCapture& operator=(const ParseErrorCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char* filename,
           int line) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error_.empty()) {
      first_error_ = text;
    }
  }

  std::string first_error() const {
    std::string text = first_error_.empty() ? "urdfdom rejected it" : first_error_;
    std::replace(text.begin(), text.end(), '\n', ' ');
    while (!text.empty() && text.back() == ' ') text.pop_back();
    return text;
  }

 private:
  std::string first_error_;
};

RigidTransform ToTransform(const urdf::Pose& pose) {
  RigidTransform X = RigidTransform::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return X;
}

class UrdfReader {
 public:
  UrdfReader(const std::string& file, const urdf::ModelInterface& model)
      : file_(file), model_(model) {}

  urdf::LinkConstSharedPtr Link(const std::string& name) const {
    urdf::LinkConstSharedPtr link = model_.getLink(name);
    if (!link) Fail("missing link '" + name + "' (required: " + kRequiredLinks + ")");
    return link;
  }

  urdf::JointConstSharedPtr RevoluteJoint(const std::string& name) const {
    urdf::JointConstSharedPtr joint = model_.getJoint(name);
    if (!joint) Fail("missing joint '" + name + "' (required: " + kRequiredJoints + ")");
    if (joint->type != urdf::Joint::REVOLUTE || !joint->limits) {
      Fail("joint '" + name + "' must be revolute (with limits), got " + TypeName(*joint));
    }
    return joint;
  }

  // Joints from base_link down to `tip`, in order.
  std::vector<urdf::JointConstSharedPtr> ChainFromBase(const std::string& tip) const {
    std::vector<urdf::JointConstSharedPtr> chain;
    urdf::LinkConstSharedPtr link = Link(tip);
    while (link->name != kBaseLink) {
      urdf::JointConstSharedPtr joint = link->parent_joint;
      if (!joint) Fail("link '" + tip + "' is not below " + kBaseLink);
      chain.push_back(joint);
      link = Link(joint->parent_link_name);
    }
    std::reverse(chain.begin(), chain.end());
    return chain;
  }

  Eigen::Vector3d UnitAxis(const urdf::Joint& joint) const {
    const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (!(axis.norm() > 1e-9)) Fail("joint '" + joint.name + "' has a zero axis");
    return axis.normalized();
  }

  [[noreturn]] void Fail(const std::string& rule) const { throw InputError(file_ + ": " + rule); }

  static std::string TypeName(const urdf::Joint& joint) {
    switch (joint.type) {
      case urdf::Joint::REVOLUTE:
        return "revolute";
      case urdf::Joint::CONTINUOUS:
        return "continuous";
      case urdf::Joint::PRISMATIC:
        return "prismatic";
      case urdf::Joint::FLOATING:
        return "floating";
      case urdf::Joint::PLANAR:
        return "planar";
      case urdf::Joint::FIXED:
        return "fixed";
      default:
        return "unknown";
    }
  }

 private:
  const std::string& file_;
  const urdf::ModelInterface& model_;
};

// The chain base_link -> optical frame split at the pan and tilt joints: X_BPan, X_PanTilt (both
// ending at the joint's frame at zero angle) and X_TiltOptical. Only fixed joints may lie between.
struct SplitChain {
  RigidTransform X_BPan = RigidTransform::Identity();
  RigidTransform X_PanTilt = RigidTransform::Identity();
  RigidTransform X_TiltOptical = RigidTransform::Identity();
};

SplitChain SplitAtPanTilt(const UrdfReader& reader, const std::string& optical_frame) {
  SplitChain split;
  RigidTransform* segment = &split.X_BPan;
  int moving_joints_seen = 0;
  for (const urdf::JointConstSharedPtr& joint : reader.ChainFromBase(optical_frame)) {
    *segment = *segment * ToTransform(joint->parent_to_joint_origin_transform);
    const bool expected_pan = moving_joints_seen == 0 && joint->name == kPanJoint;
    const bool expected_tilt = moving_joints_seen == 1 && joint->name == kTiltJoint;
    if (expected_pan || expected_tilt) {
      segment = expected_pan ? &split.X_PanTilt : &split.X_TiltOptical;
      ++moving_joints_seen;
    } else if (joint->type != urdf::Joint::FIXED) {
      reader.Fail("joint '" + joint->name + "' between " + kBaseLink + " and " + optical_frame +
                  " is " + UrdfReader::TypeName(*joint) +
                  "; only pan_joint and then tilt_joint may move");
    }
  }
  if (moving_joints_seen != 2) {
    reader.Fail(std::string("the chain from ") + kBaseLink + " to " + optical_frame +
                " must pass pan_joint and then tilt_joint");
  }
  return split;
}

// Half of a collision geometry's extent along the parent's z, for the geometry rotated by R.
double HalfHeight(const urdf::Geometry& geometry, const Eigen::Matrix3d& R) {
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      return 0.5 * (std::abs(R(2, 0)) * box.dim.x + std::abs(R(2, 1)) * box.dim.y +
                    std::abs(R(2, 2)) * box.dim.z);
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      const double cos_axis = std::min(1.0, std::abs(R(2, 2)));
      return 0.5 * cos_axis * cylinder.length +
             cylinder.radius * std::sqrt(1.0 - cos_axis * cos_axis);
    }
    case urdf::Geometry::SPHERE:
      return static_cast<const urdf::Sphere&>(geometry).radius;
    default:
      return 0.0;
  }
}

// Highest point of the collision geometry of `link` and the links below it, in base_link.
double TopOfSubtree(const urdf::Link& link, const RigidTransform& X_BL) {
  std::vector<urdf::CollisionSharedPtr> collisions = link.collision_array;
  if (collisions.empty() && link.collision) collisions.push_back(link.collision);
  double top = 0.0;
  for (const urdf::CollisionSharedPtr& collision : collisions) {
    if (!collision || !collision->geometry) continue;
    const RigidTransform X_BG = X_BL * ToTransform(collision->origin);
    top = std::max(top, X_BG.translation().z() + HalfHeight(*collision->geometry, X_BG.linear()));
  }
  for (const urdf::JointSharedPtr& joint : link.child_joints) {
    for (const urdf::LinkSharedPtr& child : link.child_links) {
      if (child->name == joint->child_link_name) {
        top = std::max(
            top, TopOfSubtree(*child, X_BL * ToTransform(joint->parent_to_joint_origin_transform)));
      }
    }
  }
  return top;
}

// Reads the file here rather than in urdfdom, whose reader throws std::ios_failure on a folder.
std::string ReadUrdfText(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError(path + ": cannot read URDF: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read URDF: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read URDF: read failed");
  return text.str();
}

}  // namespace

RobotModel RobotModel::Load(const std::string& urdf_path) {
  const std::string xml = ReadUrdfText(urdf_path);
  urdf::ModelInterfaceSharedPtr parsed;
  {
    ParseErrorCapture capture;
    try {
      parsed = urdf::parseURDF(xml);
    } catch (const std::exception& error) {
      throw InputError(urdf_path + ": cannot parse URDF: " + error.what());
    }
    if (!parsed) throw InputError(urdf_path + ": cannot parse URDF: " + capture.first_error());
  }
  const UrdfReader reader(urdf_path, *parsed);

  RobotModel model;
  model.urdf_path_ = urdf_path;

  const urdf::LinkConstSharedPtr base = reader.Link(kBaseLink);
  const urdf::Collision* footprint = base->collision.get();
  if (!footprint || !footprint->geometry || footprint->geometry->type != urdf::Geometry::CYLINDER) {
    reader.Fail(std::string("link '") + kBaseLink +
                "' needs a cylinder collision geometry (the base footprint)");
  }
  const auto& cylinder = static_cast<const urdf::Cylinder&>(*footprint->geometry);
  model.base_radius_m_ = cylinder.radius;
  model.base_height_m_ = cylinder.length;
  model.height_m_ = std::max(cylinder.length, TopOfSubtree(*base, RigidTransform::Identity()));

  const urdf::JointConstSharedPtr pan = reader.RevoluteJoint(kPanJoint);
  const urdf::JointConstSharedPtr tilt = reader.RevoluteJoint(kTiltJoint);
  model.pan_axis_ = reader.UnitAxis(*pan);
  model.tilt_axis_ = reader.UnitAxis(*tilt);
  model.pan_min_rad_ = pan->limits->lower;
  model.pan_max_rad_ = pan->limits->upper;
  model.tilt_min_rad_ = tilt->limits->lower;
  model.tilt_max_rad_ = tilt->limits->upper;

  reader.Link(kRgbFrame);
  reader.Link(kDepthFrame);
  const SplitChain rgb = SplitAtPanTilt(reader, kRgbFrame);
  const SplitChain depth = SplitAtPanTilt(reader, kDepthFrame);
  model.X_BPan_ = rgb.X_BPan;
  model.X_PanTilt_ = rgb.X_PanTilt;
  model.X_TiltRgb_ = rgb.X_TiltOptical;
  model.X_TiltDepth_ = depth.X_TiltOptical;
  return model;
}

RigidTransform RobotModel::X_WRgb(const RigidTransform& X_WB, double pan_rad,
                                  double tilt_rad) const {
  return X_WB * X_BPan_ * Eigen::AngleAxisd(pan_rad, pan_axis_) * X_PanTilt_ *
         Eigen::AngleAxisd(tilt_rad, tilt_axis_) * X_TiltRgb_;
}

RigidTransform RobotModel::X_WDepth(const RigidTransform& X_WB, double pan_rad,
                                    double tilt_rad) const {
  return X_WB * X_BPan_ * Eigen::AngleAxisd(pan_rad, pan_axis_) * X_PanTilt_ *
         Eigen::AngleAxisd(tilt_rad, tilt_axis_) * X_TiltDepth_;
}

}  // namespace cogrec::sim
