#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/scene_observation.h"
#include "search/action_space.h"
#include "search/belief_update.h"
#include "search/camera_model.h"
#include "search/detection_model.h"
#include "search/navigation.h"
#include "search/occlusion.h"
#include "search/planner.h"
#include "search/search_params.h"
#include "search/search_space.h"
#include "search/search_world.h"

namespace cogrec::search {

// One object search (paper section 3): Ω, Ψ, the registered boxes and the belief, the planner
// chosen by name, and the stopping rules. The caller loops PlanNextPose() -> move and look ->
// Update() until a status other than kPoseFound.
class ObjectSearch {
 public:
  // Throws InputError for invalid params or an algorithm without a detection table. Bad world or
  // target input (no context, empty Ω, no standing cell) is reported by status(), not thrown.
  ObjectSearch(SearchWorld world, TargetPrior target, CameraModel camera,
               DetectionModel detection, SearchParams params, const BasePose2d& robot);

  // kPoseFound while the search can go on; otherwise why it stopped or could not start.
  PlanStatus status() const { return status_; }
  const std::string& message() const { return message_; }

  // The next pose, or the status that ends the search.
  PlanResult PlanNextPose();
  // Folds in the look taken with `action`; registers its objects and updates p.
  LookSummary Update(const Action& action, const SceneObservation& observation);
  // Floor-level obstacles found in the depth frames (x, y in W); Ψ is rebuilt.
  void AddFloorObstacles(const std::vector<Eigen::Vector2d>& points_xy_W);
  void SetRobotPose(const BasePose2d& robot);
  // The robot could not reach `action`'s standing cell (its goal was aborted, rejected or timed
  // out): later plans leave that cell out, so the next one is the next best pose.
  void ExcludeStanding(const Action& action);

  const SearchSpace& space() const { return space_; }
  const ActionSpace& actions() const { return actions_; }
  const OcclusionMap& occlusion() const { return *occlusion_; }
  const ObjectRegistry& registry() const { return registry_; }
  const OccupancyGrid2d& grid() const { return grid_; }
  const SearchParams& params() const { return params_; }
  // P(target in Ω and not yet missed): the product of the looks' missed masses.
  double remaining_mass() const { return remaining_mass_; }
  int looks() const { return looks_; }
  PlanningContext Context() const;
  // u(s) = sum p(c) d(c, s) of a look from X_WC with the current belief, registered boxes and
  // light (the reference sum, cell by cell).
  double UtilityOf(const RigidTransform& X_WC) const;

 private:
  void RebuildActions();
  void RebuildOcclusion();

  SearchWorld world_;
  TargetPrior target_;
  CameraModel camera_;
  DetectionModel detection_;
  SearchParams params_;
  int algorithm_ = 0;
  BasePose2d robot_;
  SearchSpace space_;
  OccupancyGrid2d grid_;
  ActionSpace actions_;
  ObjectRegistry registry_;
  std::unique_ptr<OcclusionMap> occlusion_;
  std::unique_ptr<SearchPlanner> planner_;
  std::vector<int> used_grid_cells_;
  std::vector<int> unreachable_grid_cells_;
  double light_ = 1.0;
  double remaining_mass_ = 1.0;
  int looks_ = 0;
  PlanStatus status_ = PlanStatus::kPoseFound;
  std::string message_;
};

// A look rendered without rendering: what recognition would report from X_WC given the true boxes
// on the tables. Seen bare surface points (1 cm grid) are the table points in view and range that
// no box hides; objects are the boxes whose centre or top-face centre is in view and unhidden. For tests and the
// benchmark.
SceneObservation SynthesizeObservation(const SearchWorld& world, const std::vector<Box3d>& boxes,
                                       const CameraModel& camera, const RigidTransform& X_WC);

}  // namespace cogrec::search
