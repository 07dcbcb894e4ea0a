#include "sim/sim_backend.h"

#include <cmath>
#include <sstream>

#include "core/input_error.h"

namespace cogrec::sim {
namespace {

std::string Degrees(double rad) {
  std::ostringstream out;
  out.precision(1);
  out << std::fixed << rad * 180.0 / M_PI << " deg";
  return out.str();
}

}  // namespace

SimBackend::SimBackend(TestBench* bench, std::optional<BasePose2d> start) : bench_(bench) {
  const RobotConfig& robot = bench_->world().robot;
  base_ = start.value_or(BasePose2d{robot.start_x_m, robot.start_y_m, robot.start_yaw_rad});
  if (bench_->physics().BaseCollides(base_)) {
    std::ostringstream where;
    where.precision(2);
    where << std::fixed << "(" << base_.x_m << ", " << base_.y_m << ")";
    throw InputError("robot base at " + where.str() +
                     " would stand inside furniture or a wall; choose a free pose");
  }
  pan_rad_ = robot.start_pan_rad;
  tilt_rad_ = robot.start_tilt_rad;
}

RgbdFrame SimBackend::DoCapture() {
  SimFrame frame = bench_->Capture(base_, pan_rad_, tilt_rad_);
  last_labels_ = std::move(frame.labels);
  return std::move(frame.frame);
}

MoveResult SimBackend::DoMoveBase(const BasePose2d& goal) {
  MoveResult result = bench_->physics().MoveBase(base_, goal);
  base_ = result.final_pose;
  return result;
}

void SimBackend::DoSetPanTilt(double pan_rad, double tilt_rad) {
  const RobotModel& robot = bench_->robot();
  if (pan_rad < robot.pan_min_rad() - 1e-9 || pan_rad > robot.pan_max_rad() + 1e-9) {
    throw InputError("pan " + Degrees(pan_rad) + " is outside the pan joint's limits [" +
                     Degrees(robot.pan_min_rad()) + ", " + Degrees(robot.pan_max_rad()) +
                     "] of " + robot.urdf_path());
  }
  if (tilt_rad < robot.tilt_min_rad() - 1e-9 || tilt_rad > robot.tilt_max_rad() + 1e-9) {
    throw InputError("tilt " + Degrees(tilt_rad) + " is outside the tilt joint's limits [" +
                     Degrees(robot.tilt_min_rad()) + ", " + Degrees(robot.tilt_max_rad()) +
                     "] of " + robot.urdf_path());
  }
  pan_rad_ = pan_rad;
  tilt_rad_ = tilt_rad;
}

}  // namespace cogrec::sim
