#include "tests/hw/ros/robot_bench.h"

#include "sim/sim_backend.h"
#include "sim/test_bench.h"
#include "sim/world_config.h"

namespace cogrec::testing {

struct RobotBench::Impl {
  Impl(const std::string& world_path, unsigned seed)
      : bench(sim::LoadWorldConfig(world_path), Options(seed)) {}
  static sim::TestBenchOptions Options(unsigned seed) {
    sim::TestBenchOptions options;
    options.seed = seed;
    return options;
  }
  sim::TestBench bench;
};

RobotBench::RobotBench(const std::string& world_path, unsigned seed)
    : impl_(std::make_unique<Impl>(world_path, seed)) {}
RobotBench::~RobotBench() = default;

BasePose2d RobotBench::start() const {
  const sim::RobotConfig& robot = impl_->bench.world().robot;
  return {robot.start_x_m, robot.start_y_m, robot.start_yaw_rad};
}
double RobotBench::start_pan_rad() const { return impl_->bench.world().robot.start_pan_rad; }
double RobotBench::start_tilt_rad() const { return impl_->bench.world().robot.start_tilt_rad; }

HeadLimits RobotBench::limits() const {
  return impl_->bench.robot().head_limits();
}

CameraIntrinsics RobotBench::rgb_intrinsics() const {
  return impl_->bench.kinect().rgb_intrinsics();
}

RigidTransform RobotBench::X_BC(double pan_rad, double tilt_rad) const {
  return impl_->bench.robot().X_WRgb(RigidTransform::Identity(), pan_rad, tilt_rad);
}

RigidTransform RobotBench::X_BD(double pan_rad, double tilt_rad) const {
  return impl_->bench.robot().X_WDepth(RigidTransform::Identity(), pan_rad, tilt_rad);
}

RobotBench::View RobotBench::Render(const BasePose2d& base, double pan_rad, double tilt_rad) {
  sim::SimFrame frame = impl_->bench.Capture(base, pan_rad, tilt_rad);
  View view;
  view.rgb = std::move(frame.frame.rgb);
  view.depth_m = std::move(frame.frame.depth_registered_m);
  view.K = frame.frame.rgb_intrinsics;
  view.X_BC = base.ToTransform().inverse() * frame.frame.X_WC;
  return view;
}

}  // namespace cogrec::testing
