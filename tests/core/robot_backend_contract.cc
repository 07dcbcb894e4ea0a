// The RobotBackend contract (tests/core/robot_backend_contract.h); compiled into each backend's
// test binary, which instantiates it with its factory.
#include "tests/core/robot_backend_contract.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace cogrec::testing {
namespace {

// What a reached head may be off its command [rad] (the hw block's default tolerance).
constexpr double kHeadToleranceRad = 0.02;
// What "returns after about the timeout" allows beyond it on a loaded machine [s].
constexpr double kReturnSlackS = 1.5;

double WallSecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void ExpectValid(const CameraIntrinsics& K, const std::string& which) {
  SCOPED_TRACE(which);
  EXPECT_GT(K.width, 0);
  EXPECT_GT(K.height, 0);
  EXPECT_GT(K.fx, 0.0);
  EXPECT_GT(K.fy, 0.0);
  EXPECT_GE(K.cx, 0.0);
  EXPECT_LT(K.cx, K.width);
  EXPECT_GE(K.cy, 0.0);
  EXPECT_LT(K.cy, K.height);
}

bool SameIntrinsics(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy;
}

bool IsRigid(const RigidTransform& X) {
  return X.matrix().allFinite() &&
         (X.linear() * X.linear().transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-6) &&
         std::abs(X.linear().determinant() - 1.0) < 1e-6;
}

// A goal 0.22 m from where the base stands, turned by 0.5 rad: free on the bench's room from
// its start pose, and short enough for every robot to reach in a few seconds.
MoveGoal NearGoal(const BasePose2d& from) {
  MoveGoal goal;
  goal.pose = {from.x_m + 0.1, from.y_m + 0.2, from.yaw_rad + 0.5};
  goal.timeout_s = 30.0;
  return goal;
}

// The next capture's images, both no older than `since_s` on the robot's clock (to a
// nanosecond: the bench's frame grid and its motions' ends are sums of doubles).
void ExpectNextFrameSince(RobotBackend& robot, double since_s) {
  const CaptureResult capture = robot.Capture();
  ASSERT_EQ(capture.status, CaptureResult::Status::kOk) << capture.message;
  EXPECT_GE(capture.frame.rgb_time_s, since_s - 1e-9);
  EXPECT_GE(capture.frame.depth_time_s, since_s - 1e-9);
}

}  // namespace

void RobotBackendContract::SetUp() {
  const std::string why = GetParam().unavailable();
  if (!why.empty()) GTEST_SKIP() << why;
}

RobotBackend& RobotBackendContract::robot(const HarnessOptions& options) {
  if (!harness_) harness_ = GetParam().make(options);
  return harness_->backend();
}

TEST_P(RobotBackendContract, CalibrationAndLimitsAreUsable) {
  const CameraCalibration calibration = robot().camera_calibration();
  ExpectValid(calibration.rgb, "rgb");
  ExpectValid(calibration.depth, "depth");
  EXPECT_TRUE(calibration.rgb_distortion.empty() || calibration.rgb_distortion.size() == 5)
      << calibration.rgb_distortion.size() << " coefficients (plumb_bob has 5)";
  for (double d : calibration.rgb_distortion) EXPECT_TRUE(std::isfinite(d));
  EXPECT_GT(calibration.min_range_m, 0.0);
  EXPECT_GT(calibration.max_range_m, calibration.min_range_m);

  const HeadLimits limits = robot().head_limits();
  EXPECT_LT(limits.pan_min_rad, limits.pan_max_rad);
  EXPECT_LT(limits.tilt_min_rad, limits.tilt_max_rad);
  EXPECT_TRUE(limits.Contains(limits.pan_min_rad, limits.tilt_max_rad));
  EXPECT_TRUE(std::isfinite(robot().now_s()));
}

TEST_P(RobotBackendContract, AFrameHoldsBothImagesOnTheCalibratedGrid) {
  const CaptureResult capture = robot().Capture();
  ASSERT_EQ(capture.status, CaptureResult::Status::kOk) << capture.message;
  const RgbdFrame& frame = capture.frame;
  const CameraIntrinsics rgb = robot().camera_calibration().rgb;
  EXPECT_TRUE(SameIntrinsics(frame.rgb_intrinsics, rgb))
      << "the frame's RGB intrinsics are the calibration's";
  const std::size_t pixels = static_cast<std::size_t>(rgb.width) * rgb.height;
  ASSERT_EQ(frame.rgb.size(), 3 * pixels);
  ASSERT_EQ(frame.depth_registered_m.size(), pixels);
  // Depth is there (a Kinect reads most of a room) and every reading is a distance.
  const auto readings = std::count_if(frame.depth_registered_m.begin(),
                                      frame.depth_registered_m.end(),
                                      [](float z) { return std::isfinite(z); });
  EXPECT_GT(readings, static_cast<long>(pixels / 4));
  EXPECT_TRUE(std::none_of(frame.depth_registered_m.begin(), frame.depth_registered_m.end(),
                           [](float z) { return z <= 0.0f; }));
  EXPECT_TRUE(std::any_of(frame.rgb.begin(), frame.rgb.end(), [](std::uint8_t c) { return c; }))
      << "the RGB image is not all black";
  EXPECT_TRUE(IsRigid(frame.X_WC));
  EXPECT_TRUE(IsRigid(frame.X_WD));
}

TEST_P(RobotBackendContract, EachStreamsTimesIncreaseFromFrameToFrame) {
  double rgb_s = -INFINITY, depth_s = -INFINITY;
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE("frame " + std::to_string(k + 1));
    const CaptureResult capture = robot().Capture();
    ASSERT_EQ(capture.status, CaptureResult::Status::kOk) << capture.message;
    EXPECT_GT(capture.frame.rgb_time_s, rgb_s);
    EXPECT_GT(capture.frame.depth_time_s, depth_s);
    EXPECT_LE(capture.frame.rgb_time_s, robot().now_s()) << "a frame is not from the future";
    EXPECT_LE(capture.frame.depth_time_s, robot().now_s());
    rgb_s = capture.frame.rgb_time_s;
    depth_s = capture.frame.depth_time_s;
  }
}

TEST_P(RobotBackendContract, AFrameAfterAMotionIsNewerThanTheMotion) {
  robot().Capture();
  const double before_move_s = robot().now_s();
  const MoveResult move = robot().MoveBase(NearGoal(robot().base_pose()));
  ASSERT_EQ(move.status, MoveResult::Status::kSucceeded) << move.message;
  EXPECT_GT(move.duration_s, 0.0);
  {
    SCOPED_TRACE("after the base's motion");
    ExpectNextFrameSince(robot(), before_move_s + move.duration_s);
  }

  const HeadLimits limits = robot().head_limits();
  const double before_head_s = robot().now_s();
  const HeadResult head = robot().SetPanTilt(0.5 * (limits.pan_min_rad + limits.pan_max_rad) + 0.4,
                                             0.5 * (limits.tilt_min_rad + limits.tilt_max_rad));
  ASSERT_EQ(head.status, HeadResult::Status::kReached) << head.message;
  EXPECT_GT(head.duration_s, 0.0);
  SCOPED_TRACE("after the head's motion");
  ExpectNextFrameSince(robot(), before_head_s + head.duration_s);
}

TEST_P(RobotBackendContract, MoveBaseReachesAGoalAndStopsAtItsTimeout) {
  const BasePose2d start = robot().base_pose();
  const MoveGoal near = NearGoal(start);
  const MoveResult reached = robot().MoveBase(near);
  ASSERT_EQ(reached.status, MoveResult::Status::kSucceeded) << reached.message;
  EXPECT_NEAR(reached.final_pose.x_m, near.pose.x_m, 0.05);
  EXPECT_NEAR(reached.final_pose.y_m, near.pose.y_m, 0.05);
  EXPECT_LE(reached.duration_s, near.timeout_s);
  EXPECT_GT(reached.travel_m, 0.0);
  EXPECT_NEAR(robot().base_pose().x_m, reached.final_pose.x_m, 1e-3);
  EXPECT_NEAR(robot().base_pose().y_m, reached.final_pose.y_m, 1e-3);

  // Two metres on with too little time for them: cancelled on the way.
  MoveGoal hurried;
  hurried.pose = {reached.final_pose.x_m, reached.final_pose.y_m + 2.0, reached.final_pose.yaw_rad};
  hurried.timeout_s = 0.1;
  const auto wall_start = std::chrono::steady_clock::now();
  const MoveResult cut = robot().MoveBase(hurried);
  EXPECT_LT(WallSecondsSince(wall_start), hurried.timeout_s + kReturnSlackS);
  ASSERT_EQ(cut.status, MoveResult::Status::kTimedOut) << cut.message;
  EXPECT_FALSE(cut.message.empty());
  EXPECT_LT(cut.duration_s, hurried.timeout_s + kReturnSlackS);
  EXPECT_GT(std::hypot(cut.final_pose.x_m - hurried.pose.x_m, cut.final_pose.y_m - hurried.pose.y_m),
            1.0)
      << "the base stopped short of the goal";
  EXPECT_NEAR(robot().base_pose().x_m, cut.final_pose.x_m, 1e-3);
  EXPECT_NEAR(robot().base_pose().y_m, cut.final_pose.y_m, 1e-3);
}

TEST_P(RobotBackendContract, TheHeadReachesAnglesUpToItsLimits) {
  const HeadLimits limits = robot().head_limits();
  for (const auto& [pan, tilt] : {std::pair{limits.pan_max_rad, limits.tilt_max_rad},
                                  std::pair{limits.pan_max_rad - 0.3, limits.tilt_min_rad}}) {
    SCOPED_TRACE("pan " + std::to_string(pan) + ", tilt " + std::to_string(tilt));
    const HeadResult head = robot().SetPanTilt(pan, tilt);
    ASSERT_EQ(head.status, HeadResult::Status::kReached) << head.message;
    EXPECT_NEAR(head.pan_rad, pan, kHeadToleranceRad);
    EXPECT_NEAR(head.tilt_rad, tilt, kHeadToleranceRad);
    EXPECT_LE(head.duration_s, MotionTimeouts{}.head_s);
  }
}

TEST_P(RobotBackendContract, AHeadGivenTooLittleTimeReportsWhereItStopped) {
  // From where the head starts (well inside the limits) to a far corner of them.
  const HeadLimits limits = robot().head_limits();
  const double timeout_s = 0.2;
  const auto wall_start = std::chrono::steady_clock::now();
  const HeadResult head = robot().SetPanTilt(limits.pan_max_rad, limits.tilt_max_rad, timeout_s);
  const double wall_s = WallSecondsSince(wall_start);
  ASSERT_EQ(head.status, HeadResult::Status::kNotReached);
  EXPECT_NE(head.message.find("the head stopped at pan"), std::string::npos) << head.message;
  EXPECT_GE(head.duration_s, timeout_s - 1e-6);
  EXPECT_LT(head.duration_s, timeout_s + kReturnSlackS);
  EXPECT_LT(wall_s, timeout_s + kReturnSlackS);
  // Where the joints were: inside the limits, short of the command.
  EXPECT_TRUE(limits.Contains(head.pan_rad, head.tilt_rad))
      << head.pan_rad << ", " << head.tilt_rad;
  EXPECT_LT(head.pan_rad, limits.pan_max_rad - kHeadToleranceRad);
}

TEST_P(RobotBackendContract, AnAngleOutsideTheLimitsAborts) {
  // The backends run threads (the ROS one's spinner, the bench's workers): a forked child that
  // only runs the statement is unsafe among them, so the child runs the test again from the start.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const HeadLimits limits = robot().head_limits();
  EXPECT_DEATH(robot().SetPanTilt(limits.pan_max_rad + 0.01, 0.5 * limits.tilt_max_rad),
               "outside the head's limits");
  EXPECT_DEATH(robot().SetPanTilt(0.0, limits.tilt_min_rad - 0.01), "outside the head's limits");
  EXPECT_DEATH(robot().SetPanTilt(NAN, 0.0), "outside the head's limits");
}

TEST_P(RobotBackendContract, ACameraThatStopsEndsCapturesWithATimeout) {
  if (!GetParam().camera_can_stop) GTEST_SKIP() << GetParam().name << ": its camera cannot stop";
  RobotBackend& stopping = robot(HarnessOptions{.camera_stops = true});
  CaptureRequest request;
  request.after_last_motion = false;
  request.timeout_s = 0.5;
  // The frames before the stream stops, then a timeout, and timeouts from then on.
  CaptureResult capture;
  int frames = 0;
  for (; frames < 10; ++frames) {
    capture = stopping.Capture(request);
    if (capture.status != CaptureResult::Status::kOk) break;
  }
  ASSERT_LT(frames, 10) << "the camera did not stop";
  EXPECT_EQ(capture.status, CaptureResult::Status::kTimeout) << capture.message;
  EXPECT_FALSE(capture.message.empty());
  const auto wall_start = std::chrono::steady_clock::now();
  const CaptureResult again = stopping.Capture(request);
  const double wall_s = WallSecondsSince(wall_start);
  EXPECT_EQ(again.status, CaptureResult::Status::kTimeout) << again.message;
  EXPECT_GE(wall_s, request.timeout_s - 0.05);
  EXPECT_LT(wall_s, request.timeout_s + kReturnSlackS);
}

}  // namespace cogrec::testing
