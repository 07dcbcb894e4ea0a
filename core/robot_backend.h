#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera_intrinsics.h"
#include "core/pose.h"
#include "core/rgbd_frame.h"

namespace cogrec {

// The robot failed in a way the run cannot go on from (no transform to the base, the middleware
// gone). The errand loop ends the run with it and keeps the report so far; the CLI prints the
// message and exits non-zero.
class RobotError : public std::runtime_error {
 public:
  explicit RobotError(const std::string& message) : std::runtime_error(message) {}
};

// The head's joint limits [rad].
struct HeadLimits {
  double pan_min_rad = 0.0, pan_max_rad = 0.0;
  double tilt_min_rad = 0.0, tilt_max_rad = 0.0;

  bool Contains(double pan_rad, double tilt_rad) const;
};

// What the robot's RGB-D camera reports of itself: both images' intrinsics (with distortion) and
// the range it measures depth in [m].
struct CameraCalibration {
  CameraIntrinsics rgb;
  CameraIntrinsics depth;
  // The RGB camera's lens distortion as camera_info's D (plumb_bob: k1, k2, t1, t2, k3); empty
  // for none. Recognition uses the images as pinhole images: a camera with notable distortion
  // should publish rectified images.
  std::vector<double> rgb_distortion;
  double min_range_m = kKinectMinRangeM;
  double max_range_m = kKinectMaxRangeM;
};

struct CaptureRequest {
  // Only images that both started after the last base or head motion ended (no motion blur, the
  // camera pose is the one the loop asked for).
  bool after_last_motion = true;
  // Waits at most this long for the frame [s]; 0: the backend's own default.
  double timeout_s = 0.0;
};

// One capture: a frame, or why there is none. None of these is an exception.
struct CaptureResult {
  enum class Status {
    kOk,          // frame holds the images, intrinsics, stream times and camera poses
    kTimeout,     // no complete frame within the timeout (a stalled stream)
    kDropped,     // images came but could not be used (corrupt, no camera pose); retry
    kDeviceLost,  // the camera is gone
  };
  Status status = Status::kTimeout;
  RgbdFrame frame;
  std::string message;
};
const char* ToString(CaptureResult::Status status);

// How long the robot's motions may take [s]: a base goal is cancelled after move_s, the head is
// given head_s to settle. A scenario's hw block sets them (timeouts.move_s, timeouts.head_s); the
// bench runs with these defaults on its simulated clock.
struct MotionTimeouts {
  double move_s = 120.0;
  double head_s = 10.0;

  // Error names the field as the hw block's timeouts spell it ("head_s: must be positive, got 0").
  bool IsValid(std::string* error) const;
};

// Where the base should go. A robot with its own planner (move_base) drives there its own way;
// the simulated one follows the search's path through via_xy_W.
struct MoveGoal {
  BasePose2d pose;  // in the world (map) frame W
  // The search's path to the goal as the points where it turns (x, y in W [m]), the goal's
  // position not included; may be empty.
  std::vector<Eigen::Vector2d> via_xy_W;
  // The motion is cancelled after this long [s] and ends as kTimedOut.
  double timeout_s = MotionTimeouts{}.move_s;
};

// How a motion ended: move_base's (actionlib's) terminal states, and our own timeout. A blocked
// or unreachable goal is an outcome, not an exception.
struct MoveResult {
  enum class Status { kSucceeded, kAborted, kPreempted, kRejected, kTimedOut };
  Status status = Status::kAborted;
  // Where the base ended up: the goal when succeeded.
  BasePose2d final_pose;
  // Where the base stopped after each leg of the way (x, y in W [m]; the simulated robot's
  // straight legs, the final position on a robot that reports none).
  std::vector<Eigen::Vector2d> stops_xy_W;
  double travel_m = 0.0;    // the path driven [m]
  double duration_s = 0.0;  // on the robot's clock [s]
  std::string message;
};
const char* ToString(MoveResult::Status status);

// Where the head went. The angles are those the joints reported after settling.
struct HeadResult {
  enum class Status { kReached, kNotReached };
  Status status = Status::kNotReached;
  double pan_rad = 0.0, tilt_rad = 0.0;
  double duration_s = 0.0;  // on the robot's clock [s]
  std::string message;
};
// A kNotReached result's message, the same on every backend: "the head stopped at pan 10.0 deg,
// tilt -5.0 deg for pan 20.0 deg, tilt -10.0 deg within 1.0 s".
std::string HeadStoppedMessage(const HeadResult& result, double pan_rad, double tilt_rad,
                               double timeout_s);

// The one contract between the robot software and a robot: the simulated test bench (sim/) and
// the real robot (hw/) both implement it, and nothing above can tell which one it talks to.
// Public methods check the contract, then call the protected Do*() of the implementation.
class RobotBackend {
 public:
  virtual ~RobotBackend() = default;
  RobotBackend(const RobotBackend&) = delete;
  RobotBackend& operator=(const RobotBackend&) = delete;

  // One RGB-D frame with intrinsics, per-stream times and the camera poses in W at those times.
  // On kOk: the RGB image and the registered depth are on the grid of frame.rgb_intrinsics,
  // which is camera_calibration().rgb; each stream's time is later than the previous frame's
  // and no later than now_s(); with request.after_last_motion, both times are no earlier than
  // the end of the last MoveBase or SetPanTilt (the robot's clock before that call plus its
  // duration_s). Otherwise returns after about the timeout at most. Aborts when
  // request.timeout_s is negative.
  CaptureResult Capture(const CaptureRequest& request = {});

  // Drives the base to goal.pose and returns how that ended, after about goal.timeout_s at most
  // (kTimedOut, the goal cancelled). final_pose is where base_pose() then is. Aborts on a
  // non-finite pose or a timeout that is not positive.
  MoveResult MoveBase(const MoveGoal& goal);

  // Points the head and waits until it settles (kReached: both joints within the robot's
  // tolerance of the command) or timeout_s [s] passes (kNotReached, returned after about
  // timeout_s with the angles the joints were at). An angle outside head_limits() is a bug of
  // the caller and aborts.
  HeadResult SetPanTilt(double pan_rad, double tilt_rad,
                        double timeout_s = MotionTimeouts{}.head_s);

  // The base in W now. Throws RobotError when the robot cannot tell (no transform).
  BasePose2d base_pose() const { return DoGetBasePose(); }
  HeadLimits head_limits() const { return DoGetHeadLimits(); }
  CameraCalibration camera_calibration() const { return DoGetCameraCalibration(); }
  // The robot's clock [s]: simulated time on the bench, ROS time on the robot.
  double now_s() const { return DoGetTime(); }

 protected:
  RobotBackend() = default;
  virtual CaptureResult DoCapture(const CaptureRequest& request) = 0;
  virtual MoveResult DoMoveBase(const MoveGoal& goal) = 0;
  virtual HeadResult DoSetPanTilt(double pan_rad, double tilt_rad, double timeout_s) = 0;
  virtual BasePose2d DoGetBasePose() const = 0;
  virtual HeadLimits DoGetHeadLimits() const = 0;
  virtual CameraCalibration DoGetCameraCalibration() const = 0;
  virtual double DoGetTime() const = 0;
};

}  // namespace cogrec
