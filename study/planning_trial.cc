#include "study/planning_trial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "search/action_space.h"
#include "search/camera_model.h"

namespace cogrec::study {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// A uniform number in [0, 1) from the top 53 bits of one draw: the same on every platform, which
// std::uniform_real_distribution does not promise.
double Uniform(std::mt19937_64* draws) { return static_cast<double>((*draws)() >> 11) * 0x1.0p-53; }

// The look from `action`: the true boxes as recognition would segment them, the target recognised
// when `draw` falls below its detection rate.
SceneObservation Look(const PlanningTrialInputs& in, int algorithm, const search::Action& action,
                      double draw) {
  const RigidTransform X_WC =
      search::CameraPoseInWorld(in.camera, action.base, action.pan_rad, action.tilt_rad);
  SceneObservation look = search::SynthesizeObservation(in.world, in.boxes, in.camera, X_WC);
  look.illumination = std::clamp(in.light, 0.0, 1.0);
  for (ObservedObject& object : look.objects) {
    if (object.id - 1 != in.target_box) continue;
    const Eigen::Vector3d centre = object.center_W, camera_W = X_WC.translation();
    const double rate =
        in.detection.Rate(algorithm, (centre - camera_W).norm(),
                          std::max(0.0, search::ViewingAngleRad(camera_W, centre)),
                          look.illumination);
    if (draw < rate) {
      object.target_posterior = 1.0;
      object.candidate = true;
    }
  }
  return look;
}

}  // namespace

PlanningTrialResult RunPlanningTrial(const PlanningTrialInputs& in) {
  PlanningTrialResult out;
  search::ObjectSearch search(in.world, in.target, in.camera, in.detection, in.search, in.start);
  if (search.status() != search::PlanStatus::kPoseFound) {
    out.status = search.status();
    out.message = search.message();
    return out;
  }
  const int algorithm = in.detection.AlgorithmIndex(in.search.algorithm);
  std::mt19937_64 draws(in.seed);

  // The first look: from the start, the head aimed at the search space's centre.
  search::Action action;
  action.base = in.start;
  action.algorithm = in.search.algorithm;
  search::AimAt(in.camera, action.base, search.space().Center(), &action.pan_rad,
                &action.tilt_rad);
  for (;;) {
    auto start = Clock::now();
    const SceneObservation look = Look(in, algorithm, action, Uniform(&draws));
    out.observation_ms += MsSince(start);
    const search::LookSummary summary = search.Update(action, look);
    ++out.poses;
    if (search.status() == search::PlanStatus::kTargetConfirmed) {
      out.found = true;
      out.estimate_W = look.objects[summary.best_candidate].center_W;
      break;
    }
    start = Clock::now();
    const search::PlanResult plan = search.PlanNextPose();
    out.planning_ms += MsSince(start);
    if (plan.status != search::PlanStatus::kPoseFound) break;
    out.path_length_m += plan.path.length_m;
    search.SetRobotPose(plan.action.base);
    action = plan.action;
  }
  out.status = search.status();
  out.message = search.message();
  return out;
}

std::vector<search::Box3d> TrueBoxes(const sim::TestBench& bench, const std::string& target,
                                     int* target_box) {
  *target_box = -1;
  std::vector<search::Box3d> boxes;
  for (const sim::SettledObject& object : bench.physics().objects()) {
    const Eigen::AlignedBox3d& bounds = bench.ModelBoundsO(object.model);
    const Eigen::Matrix3d R = object.X_WO.rotation();
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    // The bounds' corners in the frame turned by the yaw about W's z.
    const Eigen::Matrix2d turn = Eigen::Rotation2Dd(yaw).toRotationMatrix();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner_W =
          object.X_WO * bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k));
      Eigen::Vector3d in_turned = corner_W;
      in_turned.head<2>() = turn.transpose() * corner_W.head<2>();
      lo = lo.cwiseMin(in_turned);
      hi = hi.cwiseMax(in_turned);
    }
    search::Box3d box;
    const Eigen::Vector3d mid = 0.5 * (lo + hi);
    box.center_W << turn * mid.head<2>(), mid.z();
    box.size_m = hi - lo;
    box.yaw_rad = yaw;
    // The last of the model, as the ground truth takes it (findability, the run's evaluator).
    if (object.model == target) *target_box = static_cast<int>(boxes.size());
    boxes.push_back(box);
  }
  return boxes;
}

}  // namespace cogrec::study
