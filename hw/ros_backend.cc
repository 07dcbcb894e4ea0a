#include "hw/ros_backend.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <optional>
#include <thread>

#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/TransformStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/console.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/Float64.h>
#include <tf2/exceptions.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "core/input_error.h"
#include "hw/freenect_camera.h"

namespace cogrec::hw {
namespace {

using MoveBaseClient = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f s", s);
  return text;
}

RigidTransform ToEigen(const geometry_msgs::Transform& t) {
  RigidTransform X = RigidTransform::Identity();
  X.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  X.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

BasePose2d ToBasePose(const RigidTransform& X_WB) {
  return {X_WB.translation().x(), X_WB.translation().y(),
          std::atan2(X_WB.linear()(1, 0), X_WB.linear()(0, 0))};
}

MoveResult::Status ToStatus(const actionlib::SimpleClientGoalState& state) {
  using State = actionlib::SimpleClientGoalState;
  switch (state.state_) {
    case State::SUCCEEDED: return MoveResult::Status::kSucceeded;
    case State::PREEMPTED:
    case State::RECALLED: return MoveResult::Status::kPreempted;
    case State::REJECTED: return MoveResult::Status::kRejected;
    default: return MoveResult::Status::kAborted;
  }
}

CameraIntrinsics IntrinsicsOf(const sensor_msgs::CameraInfo& info) {
  CameraIntrinsics K;
  K.width = static_cast<int>(info.width);
  K.height = static_cast<int>(info.height);
  K.fx = info.K[0];
  K.fy = info.K[4];
  K.cx = info.K[2];
  K.cy = info.K[5];
  return K;
}

// The RGB image as 8-bit RGB; false for an encoding other than rgb8 or bgr8 or a short buffer.
bool ToRgb(const sensor_msgs::Image& image, std::vector<std::uint8_t>* rgb, std::string* why) {
  namespace enc = sensor_msgs::image_encodings;
  const bool bgr = image.encoding == enc::BGR8;
  if (image.encoding != enc::RGB8 && !bgr) {
    *why = "RGB image encoding '" + image.encoding + "' (rgb8 or bgr8 expected)";
    return false;
  }
  if (image.step < 3 * image.width || image.data.size() < image.step * image.height) {
    *why = "RGB image shorter than its size";
    return false;
  }
  rgb->resize(3 * static_cast<std::size_t>(image.width) * image.height);
  for (std::uint32_t v = 0; v < image.height; ++v) {
    const std::uint8_t* row = image.data.data() + static_cast<std::size_t>(v) * image.step;
    std::uint8_t* out = rgb->data() + 3 * static_cast<std::size_t>(v) * image.width;
    for (std::uint32_t u = 0; u < image.width; ++u) {
      out[3 * u + 0] = row[3 * u + (bgr ? 2 : 0)];
      out[3 * u + 1] = row[3 * u + 1];
      out[3 * u + 2] = row[3 * u + (bgr ? 0 : 2)];
    }
  }
  return true;
}

// The depth image in metres, NaN for no reading: 16UC1 [mm] (0 = none) or 32FC1 [m].
bool ToDepth(const sensor_msgs::Image& image, std::vector<float>* depth_m, std::string* why) {
  namespace enc = sensor_msgs::image_encodings;
  const bool mm = image.encoding == enc::TYPE_16UC1 || image.encoding == enc::MONO16;
  if (!mm && image.encoding != enc::TYPE_32FC1) {
    *why = "depth image encoding '" + image.encoding + "' (16UC1 or 32FC1 expected)";
    return false;
  }
  const std::size_t bytes = mm ? 2 : 4;
  if (image.step < bytes * image.width || image.data.size() < image.step * image.height) {
    *why = "depth image shorter than its size";
    return false;
  }
  const bool swap = image.is_bigendian != 0;
  depth_m->resize(static_cast<std::size_t>(image.width) * image.height);
  for (std::uint32_t v = 0; v < image.height; ++v) {
    const std::uint8_t* row = image.data.data() + static_cast<std::size_t>(v) * image.step;
    for (std::uint32_t u = 0; u < image.width; ++u) {
      std::uint8_t b[4];
      std::memcpy(b, row + bytes * u, bytes);
      if (swap) std::reverse(b, b + bytes);
      float z;
      if (mm) {
        std::uint16_t raw;
        std::memcpy(&raw, b, 2);
        z = raw == 0 ? NAN : 0.001f * raw;
      } else {
        std::memcpy(&z, b, 4);
        if (!(z > 0.0f)) z = NAN;
      }
      (*depth_m)[static_cast<std::size_t>(v) * image.width + u] = z;
    }
  }
  return true;
}

}  // namespace

class RosBackend::Impl {
 public:
  Impl(const HwBackendParams& params, const HeadLimits& limits)
      : params_(params), limits_(limits) {
    std::string error;
    if (!params_.IsValid(&error)) throw InputError("hw: " + error);
    Connect();
    if (params_.camera == CameraSource::kRos) {
      SubscribeCamera();
    } else {
      FreenectCameraParams camera;
      camera.device_index = params_.freenect_device_index;
      camera.capture_timeout_s = params_.capture_timeout_s;
      camera.registration_file = params_.freenect_registration_file;
      freenect_ = std::make_unique<FreenectCamera>(camera);
    }
    ConnectMoveBase();
    // The base's pose must be known before anything moves.
    try {
      LookUp(params_.base_frame, ros::Time(0), params_.connect_timeout_s);
    } catch (const RobotError& e) {
      throw InputError(std::string("hw: ") + e.what());
    }
    MotionEnded();
  }

  ~Impl() {
    if (move_base_) move_base_->cancelAllGoals();
    spinner_->stop();
    // Subscriptions, the action client and TF go before the node handle.
    move_base_.reset();
    subscribers_.clear();
    listener_.reset();
    node_.reset();
    ros::shutdown();
  }

  CaptureResult Capture(const CaptureRequest& request) {
    const double timeout_s = request.timeout_s > 0.0 ? request.timeout_s : params_.capture_timeout_s;
    return freenect_ ? CaptureFreenect(request, timeout_s) : CaptureRos(request, timeout_s);
  }

  MoveResult MoveBase(const MoveGoal& goal) {
    MoveResult result;
    const BasePose2d start = BasePose();
    const ros::Time t0 = ros::Time::now();
    move_base_msgs::MoveBaseGoal message;
    message.target_pose.header.frame_id = params_.map_frame;
    message.target_pose.header.stamp = t0;
    message.target_pose.pose.position.x = goal.pose.x_m;
    message.target_pose.pose.position.y = goal.pose.y_m;
    message.target_pose.pose.orientation.z = std::sin(0.5 * goal.pose.yaw_rad);
    message.target_pose.pose.orientation.w = std::cos(0.5 * goal.pose.yaw_rad);
    move_base_->sendGoal(message);
    if (move_base_->waitForResult(ros::Duration(goal.timeout_s))) {
      const actionlib::SimpleClientGoalState state = move_base_->getState();
      result.status = ToStatus(state);
      result.message = state.getText().empty() ? "move_base: " + state.toString()
                                               : "move_base: " + state.getText();
    } else {
      move_base_->cancelGoal();
      move_base_->waitForResult(ros::Duration(params_.connect_timeout_s));
      result.status = MoveResult::Status::kTimedOut;
      result.message = "move_base did not reach the goal within " + Seconds(goal.timeout_s) +
                       "; cancelled";
    }
    result.final_pose = BasePose();
    // move_base reports no path: the straight distance stands for it.
    result.travel_m =
        std::hypot(result.final_pose.x_m - start.x_m, result.final_pose.y_m - start.y_m);
    result.stops_xy_W.emplace_back(result.final_pose.x_m, result.final_pose.y_m);
    MotionEnded();
    result.duration_s = (motion_end_ - t0).toSec();
    return result;
  }

  HeadResult SetPanTilt(double pan_rad, double tilt_rad, double timeout_s) {
    const ros::Time t0 = ros::Time::now();
    std_msgs::Float64 command;
    command.data = pan_rad;
    pan_publisher_.publish(command);
    command.data = tilt_rad;
    tilt_publisher_.publish(command);
    HeadResult result;
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    std::optional<ros::WallTime> within_since;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      if (head_) {
        result.pan_rad = head_->pan_rad;
        result.tilt_rad = head_->tilt_rad;
        const bool within = std::abs(head_->pan_rad - pan_rad) <= params_.head_tolerance_rad &&
                            std::abs(head_->tilt_rad - tilt_rad) <= params_.head_tolerance_rad;
        if (!within) within_since.reset();
        if (within && !within_since) within_since = ros::WallTime::now();
        if (within_since &&
            (ros::WallTime::now() - *within_since).toSec() >= params_.head_settle_s) {
          result.status = HeadResult::Status::kReached;
          break;
        }
      }
      if (ros::WallTime::now() >= deadline) {
        result.status = HeadResult::Status::kNotReached;
        result.message =
            head_ ? HeadStoppedMessage(result, pan_rad, tilt_rad, timeout_s)
                  : "no " + params_.joint_states_topic + " with joints " + params_.pan_joint +
                        " and " + params_.tilt_joint + " within " + Seconds(timeout_s);
        break;
      }
      changed_.wait_for(lock, std::chrono::milliseconds(20));
    }
    lock.unlock();
    MotionEnded();
    result.duration_s = (motion_end_ - t0).toSec();
    return result;
  }

  BasePose2d BasePose() const {
    return ToBasePose(LookUp(params_.base_frame, ros::Time(0), params_.transform_timeout_s));
  }

  HeadLimits limits() const { return limits_; }

  CameraCalibration Calibration() const {
    CameraCalibration calibration;
    calibration.min_range_m = params_.min_range_m;
    calibration.max_range_m = params_.max_range_m;
    if (freenect_) {
      calibration.rgb = freenect_->registration().rgb;
      calibration.depth = freenect_->registration().depth;
      return calibration;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    calibration.rgb = IntrinsicsOf(*info_);
    // Depth comes registered to the RGB camera: the same grid.
    calibration.depth = calibration.rgb;
    calibration.rgb_distortion.assign(info_->D.begin(), info_->D.end());
    return calibration;
  }

 private:
  struct HeadState {
    double pan_rad = 0.0, tilt_rad = 0.0;
  };

  void Connect() {
    ros::M_string remappings;
    if (!params_.master_uri.empty()) remappings["__master"] = params_.master_uri;
    if (!ros::isInitialized()) {
      ros::init(remappings, params_.node_name,
                ros::init_options::NoSigintHandler | ros::init_options::AnonymousName |
                    ros::init_options::NoRosout);
    }
    // roscpp's own info and warning lines stay off the CLI's output; errors still show.
    if (ros::console::set_logger_level(ROSCONSOLE_DEFAULT_NAME, ros::console::levels::Error)) {
      ros::console::notifyLoggerLevelsChanged();
    }
    // Calls to a master that is gone fail after this instead of retrying for ever.
    ros::master::setRetryTimeout(ros::WallDuration(params_.connect_timeout_s));
    if (!ros::master::check()) {
      throw InputError("hw: no ROS master at " + ros::master::getURI() +
                       " (hw.master_uri or $ROS_MASTER_URI); start roscore or the robot's launch");
    }
    node_ = std::make_unique<ros::NodeHandle>();
    spinner_ = std::make_unique<ros::AsyncSpinner>(2);
    spinner_->start();
    buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(30.0));
    listener_ = std::make_unique<tf2_ros::TransformListener>(*buffer_, *node_);
    pan_publisher_ = node_->advertise<std_msgs::Float64>(params_.pan_command_topic, 1, true);
    tilt_publisher_ = node_->advertise<std_msgs::Float64>(params_.tilt_command_topic, 1, true);
    subscribers_.push_back(node_->subscribe(params_.joint_states_topic, 10,
                                            &Impl::OnJointStates, this));
  }

  void SubscribeCamera() {
    subscribers_.push_back(node_->subscribe(params_.rgb_topic, 2, &Impl::OnRgb, this));
    subscribers_.push_back(node_->subscribe(params_.depth_topic, 2, &Impl::OnDepth, this));
    subscribers_.push_back(
        node_->subscribe(params_.camera_info_topic, 2, &Impl::OnCameraInfo, this));
    std::unique_lock<std::mutex> lock(mutex_);
    if (!changed_.wait_for(lock, std::chrono::duration<double>(params_.connect_timeout_s),
                           [&] { return info_ != nullptr; })) {
      throw InputError("hw: no camera_info on " + params_.camera_info_topic + " within " +
                       Seconds(params_.connect_timeout_s) + " (hw.camera_topics.camera_info)");
    }
  }

  void ConnectMoveBase() {
    move_base_ = std::make_unique<MoveBaseClient>(*node_, params_.move_base_action, false);
    if (!move_base_->waitForServer(ros::Duration(params_.connect_timeout_s))) {
      throw InputError("hw: no move_base action server at " + params_.move_base_action +
                       " within " + Seconds(params_.connect_timeout_s) + " (hw.move_base_action)");
    }
  }

  // X_W<frame> at `stamp` (0: the latest). Throws RobotError when TF has none within timeout_s.
  RigidTransform LookUp(const std::string& frame, const ros::Time& stamp, double timeout_s) const {
    try {
      return ToEigen(buffer_->lookupTransform(params_.map_frame, frame, stamp,
                                              ros::Duration(timeout_s))
                         .transform);
    } catch (const tf2::TransformException& e) {
      std::string what = e.what();
      std::replace(what.begin(), what.end(), '\n', ' ');
      throw RobotError("no transform " + params_.map_frame + " -> " + frame +
                       (stamp.isZero() ? std::string() : " at t = " + std::to_string(stamp.toSec())) +
                       " within " + Seconds(timeout_s) + ": " + what);
    }
  }

  void OnJointStates(const sensor_msgs::JointState::ConstPtr& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    HeadState state = head_.value_or(HeadState{});
    int found = head_ ? 2 : 0;
    for (std::size_t k = 0; k < message->name.size() && k < message->position.size(); ++k) {
      if (message->name[k] == params_.pan_joint) {
        state.pan_rad = message->position[k];
        ++found;
      } else if (message->name[k] == params_.tilt_joint) {
        state.tilt_rad = message->position[k];
        ++found;
      }
    }
    if (found >= 2) head_ = state;
    changed_.notify_all();
  }

  void OnRgb(const sensor_msgs::Image::ConstPtr& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    rgb_ = message;
    changed_.notify_all();
  }
  void OnDepth(const sensor_msgs::Image::ConstPtr& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    depth_ = message;
    changed_.notify_all();
  }
  void OnCameraInfo(const sensor_msgs::CameraInfo::ConstPtr& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    info_ = message;
    changed_.notify_all();
  }

  CaptureResult CaptureRos(const CaptureRequest& request, double timeout_s) {
    CaptureResult result;
    // Newer than the last frame always (a retry after a dropped frame waits for new images).
    const ros::Time after =
        request.after_last_motion ? std::max(motion_end_, last_frame_) : last_frame_;
    sensor_msgs::Image::ConstPtr rgb, depth;
    sensor_msgs::CameraInfo::ConstPtr info;
    {
      // Both images taken after `after`, and close enough in time to be one frame.
      std::unique_lock<std::mutex> lock(mutex_);
      const bool ready = changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
        return rgb_ && depth_ && rgb_->header.stamp > after && depth_->header.stamp > after &&
               std::abs((rgb_->header.stamp - depth_->header.stamp).toSec()) <=
                   params_.max_stream_skew_s;
      });
      if (!ready) {
        result.status = CaptureResult::Status::kTimeout;
        result.message = "no RGB and depth images newer than t = " +
                         std::to_string(after.toSec()) + " on " + params_.rgb_topic + " and " +
                         params_.depth_topic + " within " + Seconds(timeout_s);
        return result;
      }
      rgb = rgb_;
      depth = depth_;
      info = info_;
    }
    last_frame_ = std::max(rgb->header.stamp, depth->header.stamp);
    RgbdFrame& frame = result.frame;
    frame.rgb_intrinsics = IntrinsicsOf(*info);
    frame.depth_intrinsics = frame.rgb_intrinsics;
    std::string why;
    if (rgb->width != info->width || rgb->height != info->height || depth->width != rgb->width ||
        depth->height != rgb->height) {
      why = "image sizes differ from camera_info's";
    }
    if (why.empty() && ToRgb(*rgb, &frame.rgb, &why) &&
        ToDepth(*depth, &frame.depth_registered_m, &why)) {
      frame.rgb_time_s = rgb->header.stamp.toSec();
      frame.depth_time_s = depth->header.stamp.toSec();
      try {
        const std::string& camera =
            rgb->header.frame_id.empty() ? params_.camera_frame : rgb->header.frame_id;
        const std::string& depth_frame =
            depth->header.frame_id.empty() ? params_.camera_frame : depth->header.frame_id;
        frame.X_WC = LookUp(camera, rgb->header.stamp, params_.transform_timeout_s);
        frame.X_WD = LookUp(depth_frame, depth->header.stamp, params_.transform_timeout_s);
        result.status = CaptureResult::Status::kOk;
        return result;
      } catch (const RobotError& e) {
        why = e.what();
      }
    }
    result.status = CaptureResult::Status::kDropped;
    result.message = why;
    result.frame = RgbdFrame{};
    return result;
  }

  CaptureResult CaptureFreenect(const CaptureRequest& request, double timeout_s) {
    CaptureResult result;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      const double left_s =
          std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
      FreenectCapture capture = freenect_->Capture(std::max(left_s, 1e-3));
      if (capture.status == FreenectCapture::Status::kTimeout) {
        result.status = CaptureResult::Status::kTimeout;
        result.message = capture.message;
        return result;
      }
      if (capture.status == FreenectCapture::Status::kDeviceLost) {
        result.status = CaptureResult::Status::kDeviceLost;
        result.message = capture.message;
        return result;
      }
      // libfreenect's times are the host's steady clock: both images must have arrived after
      // the motion ended on that clock; their times go to ROS time by the clocks' offset now.
      if (!request.after_last_motion || (capture.rgb_time_s > motion_end_steady_s_ &&
                                         capture.depth_time_s > motion_end_steady_s_)) {
        const double ros_minus_steady_s = ros::Time::now().toSec() - SteadySeconds();
        result.frame = std::move(capture.frame);
        result.frame.rgb_time_s = capture.rgb_time_s + ros_minus_steady_s;
        result.frame.depth_time_s = capture.depth_time_s + ros_minus_steady_s;
        try {
          result.frame.X_WC = LookUp(params_.camera_frame, ros::Time(0), params_.transform_timeout_s);
          result.frame.X_WD = LookUp(params_.depth_frame, ros::Time(0), params_.transform_timeout_s);
          result.status = CaptureResult::Status::kOk;
        } catch (const RobotError& e) {
          result.status = CaptureResult::Status::kDropped;
          result.message = e.what();
        }
        return result;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        result.status = CaptureResult::Status::kTimeout;
        result.message = "no Kinect frame after the last motion within " + Seconds(timeout_s);
        return result;
      }
    }
  }

  // The steady clock as libfreenect's frame times count it [s].
  static double SteadySeconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }

  // A motion ended now: on ROS time, and on the steady clock for libfreenect's frames.
  void MotionEnded() {
    motion_end_ = ros::Time::now();
    motion_end_steady_s_ = SteadySeconds();
  }

  const HwBackendParams params_;
  const HeadLimits limits_;
  std::unique_ptr<ros::NodeHandle> node_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  std::unique_ptr<tf2_ros::Buffer> buffer_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  std::unique_ptr<MoveBaseClient> move_base_;
  std::unique_ptr<FreenectCamera> freenect_;
  ros::Publisher pan_publisher_, tilt_publisher_;
  std::vector<ros::Subscriber> subscribers_;
  // When the last base or head motion ended, and the last frame's newest image (ROS time); the
  // motion's end on the steady clock.
  ros::Time motion_end_, last_frame_;
  double motion_end_steady_s_ = 0.0;

  // What the callbacks (the spinner's threads) hand over.
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<HeadState> head_;
  sensor_msgs::Image::ConstPtr rgb_, depth_;
  sensor_msgs::CameraInfo::ConstPtr info_;
};

RosBackend::RosBackend(const HwBackendParams& params, const HeadLimits& limits)
    : impl_(std::make_unique<Impl>(params, limits)) {}
RosBackend::~RosBackend() = default;

CaptureResult RosBackend::DoCapture(const CaptureRequest& request) {
  return impl_->Capture(request);
}
MoveResult RosBackend::DoMoveBase(const MoveGoal& goal) { return impl_->MoveBase(goal); }
HeadResult RosBackend::DoSetPanTilt(double pan_rad, double tilt_rad, double timeout_s) {
  return impl_->SetPanTilt(pan_rad, tilt_rad, timeout_s);
}
BasePose2d RosBackend::DoGetBasePose() const { return impl_->BasePose(); }
HeadLimits RosBackend::DoGetHeadLimits() const { return impl_->limits(); }
CameraCalibration RosBackend::DoGetCameraCalibration() const { return impl_->Calibration(); }
double RosBackend::DoGetTime() const { return ros::Time::now().toSec(); }

}  // namespace cogrec::hw
