#include "search/object_search.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"
#include "search/utility.h"

namespace cogrec::search {
namespace {
// Standing cells this close to one the robot failed to reach are not planned again [m].
constexpr double kUnreachableRadiusM = 0.15;
}  // namespace

ObjectSearch::ObjectSearch(SearchWorld world, TargetPrior target, CameraModel camera,
                           DetectionModel detection, SearchParams params, const BasePose2d& robot)
    : world_(std::move(world)),
      target_(std::move(target)),
      camera_(std::move(camera)),
      detection_(std::move(detection)),
      params_(std::move(params)),
      robot_(robot),
      grid_(world_, params_.action_space.cell_size_m, camera_.base_radius_m) {
  std::string error;
  if (!params_.IsValid(&error)) throw InputError("search params: " + error);
  for (double pan : params_.action_space.pans_rad) {
    if (pan < camera_.pan_min_rad || pan > camera_.pan_max_rad) {
      throw InputError("search params: action_space.pans_deg: outside the camera's pan limits");
    }
  }
  for (double tilt : params_.action_space.tilts_rad) {
    if (tilt < camera_.tilt_min_rad || tilt > camera_.tilt_max_rad) {
      throw InputError("search params: action_space.tilts_deg: outside the camera's tilt limits");
    }
  }
  algorithm_ = detection_.AlgorithmIndex(params_.algorithm);
  planner_ = MakeSearchPlanner(params_);
  light_ = params_.initial_light;
  const bool any_context = std::any_of(
      target_.contexts.begin(), target_.contexts.end(),
      [&](const ContextPrior& c) { return world_.FindTable(c.table_id) != nullptr; });
  space_ = SearchSpace::Build(world_, target_, params_.search_space);
  RebuildOcclusion();
  if (!any_context) {
    status_ = PlanStatus::kNoContextForTarget;
    message_ = "target '" + target_.name + "': none of its contexts is a table of the world";
    return;
  }
  if (space_.empty()) {
    status_ = PlanStatus::kEmptySearchSpace;
    message_ = "target '" + target_.name + "': its contexts hold no cell of " +
               std::to_string(params_.search_space.cell_size_m) + " m";
    return;
  }
  RebuildActions();
}

void ObjectSearch::RebuildOcclusion() {
  std::vector<Box3d> occluders = registry_.Boxes();
  for (const TableLayout& table : world_.tables) occluders.push_back(table.AsBox());
  // The boxes that stayed in the registry and the tables keep their ranges from the last map.
  occlusion_ = std::make_unique<OcclusionMap>(space_, std::move(occluders), params_.occlusion,
                                              occlusion_.get());
}

void ObjectSearch::RebuildActions() {
  actions_ = ActionSpace::Build(grid_, {robot_.x_m, robot_.y_m}, space_, camera_);
  if (status_ == PlanStatus::kPoseFound && actions_.empty()) {
    status_ = PlanStatus::kNoReachablePose;
    message_ = "no standing cell is free, reachable from the robot and within range of the "
               "search space";
  } else if (status_ == PlanStatus::kNoReachablePose && !actions_.empty()) {
    status_ = PlanStatus::kPoseFound;
    message_.clear();
  }
}

void ObjectSearch::ExcludeStanding(const Action& action) {
  // By the base's grid cell: the standing index changes when the robot's pose rebuilds Ψ.
  const int cell = grid_.CellAt({action.base.x_m, action.base.y_m});
  if (cell >= 0) unreachable_grid_cells_.push_back(cell);
}

PlanningContext ObjectSearch::Context() const {
  PlanningContext context;
  context.space = &space_;
  context.occlusion = occlusion_.get();
  context.detection = &detection_;
  context.algorithm = algorithm_;
  context.light = light_;
  context.camera = &camera_;
  context.grid = &grid_;
  context.actions = &actions_;
  context.robot_grid_cell = grid_.CellAt({robot_.x_m, robot_.y_m});
  for (int g : used_grid_cells_) {
    const int s = actions_.FindGridCell(g);
    if (s >= 0) context.used_standing.push_back(s);
  }
  // A spot the robot failed to reach rules out the standing cells around it too: a goal that
  // move_base aborted or that timed out is rarely reachable a grid step away.
  for (int g : unreachable_grid_cells_) {
    const Eigen::Vector2d xy_W = grid_.CellCenter(g);
    for (int s = 0; s < static_cast<int>(actions_.cells().size()); ++s) {
      if ((actions_.cells()[s].xy_W - xy_W).norm() <= kUnreachableRadiusM) {
        context.unreachable_standing.push_back(s);
      }
    }
  }
  context.params = &params_;
  return context;
}

double ObjectSearch::UtilityOf(const RigidTransform& X_WC) const {
  if (space_.empty()) return 0.0;
  return UtilityReference(space_, occlusion_.get(), detection_, algorithm_, light_, camera_, X_WC);
}

PlanResult ObjectSearch::PlanNextPose() {
  PlanResult result;
  if (status_ == PlanStatus::kPoseFound && looks_ >= params_.stop.max_poses) {
    status_ = PlanStatus::kBudgetExhausted;
    message_ = "looked from " + std::to_string(looks_) + " poses, the budget";
  }
  if (status_ != PlanStatus::kPoseFound) {
    result.status = status_;
    result.message = message_;
    return result;
  }
  result = planner_->Plan(Context());
  if (result.status != PlanStatus::kPoseFound) {
    status_ = result.status;
    message_ = result.message;
  }
  return result;
}

LookSummary ObjectSearch::Update(const Action& action, const SceneObservation& observation) {
  COGREC_CHECK(!space_.empty(), "ObjectSearch::Update: no search space");
  registry_.Register(observation.objects);
  RebuildOcclusion();
  if (!observation.floor_obstacles_xy_W.empty()) {
    grid_.AddObstaclePoints(observation.floor_obstacles_xy_W);
    RebuildActions();
  }
  light_ = std::clamp(observation.illumination, 0.0, 1.0);
  const std::vector<double> d = DetectionProbabilities(space_, occlusion_.get(), detection_,
                                                       algorithm_, light_, camera_,
                                                       observation.X_WC);
  const LookSummary summary = ApplyLook(observation, d, registry_, *occlusion_, camera_, &space_,
                                        params_.belief);
  ++looks_;
  if (action.standing >= 0 && action.standing < static_cast<int>(actions_.cells().size())) {
    used_grid_cells_.push_back(actions_.cells()[action.standing].grid_cell);
  }
  remaining_mass_ *= summary.missed_mass;
  if (summary.best_candidate_posterior >= params_.stop.confirmation_threshold) {
    status_ = PlanStatus::kTargetConfirmed;
    message_ = "object " + std::to_string(observation.objects[summary.best_candidate].id) +
               " is the target with posterior " + std::to_string(summary.best_candidate_posterior);
  } else if (remaining_mass_ + summary.best_candidate_posterior <
             params_.stop.min_remaining_mass) {
    // Exhausted only when the unseen cells and this look's best candidate together leave too
    // little: a candidate not yet confirmed is where the target most probably is, and the next
    // look goes to confirm it.
    status_ = PlanStatus::kMassExhausted;
    message_ = "probability that the target is still in the search space unseen: " +
               std::to_string(remaining_mass_);
  }
  return summary;
}

void ObjectSearch::AddFloorObstacles(const std::vector<Eigen::Vector2d>& points_xy_W) {
  grid_.AddObstaclePoints(points_xy_W);
  if (!space_.empty()) RebuildActions();
}

void ObjectSearch::SetRobotPose(const BasePose2d& robot) {
  robot_ = robot;
  if (!space_.empty()) RebuildActions();
}

SceneObservation SynthesizeObservation(const SearchWorld& world, const std::vector<Box3d>& boxes,
                                       const CameraModel& camera, const RigidTransform& X_WC) {
  SceneObservation observation;
  observation.X_WC = X_WC;
  const Eigen::Vector3d camera_W = X_WC.translation();
  std::vector<Box3d> occluders = boxes;
  for (const TableLayout& table : world.tables) {
    ContextObservation context;
    context.id = table.id;
    context.height_m = table.top_height_m;
    context.offset_m = -table.top_height_m;
    const double c = std::cos(table.yaw_rad), s = std::sin(table.yaw_rad);
    for (int i : {0, 1, 3, 2}) {
      const double x = ((i & 1) ? 0.5 : -0.5) * table.size_xy_m.x();
      const double y = ((i & 2) ? 0.5 : -0.5) * table.size_xy_m.y();
      context.hull_xy_W.push_back(table.center_xy_W + Eigen::Vector2d(c * x - s * y, s * x + c * y));
    }
    const double step = 0.01;
    for (double x = -0.5 * table.size_xy_m.x() + 0.5 * step; x < 0.5 * table.size_xy_m.x();
         x += step) {
      for (double y = -0.5 * table.size_xy_m.y() + 0.5 * step; y < 0.5 * table.size_xy_m.y();
           y += step) {
        const Eigen::Vector2d xy = table.center_xy_W + Eigen::Vector2d(c * x - s * y, s * x + c * y);
        // Just above the top, so the table's own box does not count as hiding it.
        const Eigen::Vector3d p(xy.x(), xy.y(), table.top_height_m + 1e-4);
        if (!InViewAndRange(camera, X_WC, p)) continue;
        bool hidden = false;
        for (const Box3d& b : boxes) {
          if (b.FootprintContains(xy) || SegmentHitsBox(p, camera_W, b)) {
            hidden = true;
            break;
          }
        }
        if (!hidden) context.seen_surface_xy_W.push_back(xy);
      }
    }
    observation.contexts.push_back(std::move(context));
  }
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box3d& b = boxes[i];
    // Segmented when its centre or the centre of its top face is seen.
    bool visible = false;
    for (const Eigen::Vector3d& p :
         {b.center_W, Eigen::Vector3d(b.center_W.x(), b.center_W.y(), b.TopZ() - 1e-3)}) {
      if (visible || !InViewAndRange(camera, X_WC, p)) continue;
      bool hidden = false;
      for (std::size_t j = 0; j < boxes.size() && !hidden; ++j) {
        hidden = j != i && SegmentHitsBox(p, camera_W, boxes[j]);
      }
      visible = !hidden;
    }
    if (!visible) continue;
    ObservedObject object;
    object.id = static_cast<int>(i) + 1;
    object.center_W = b.center_W;
    object.width_m = b.size_m.x();
    object.depth_m = b.size_m.y();
    object.height_m = b.size_m.z();
    object.yaw_rad = b.yaw_rad;
    observation.objects.push_back(object);
  }
  return observation;
}

}  // namespace cogrec::search
