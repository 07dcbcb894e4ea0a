#include "study/findability.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"
#include "errand/scenario_run.h"
#include "search/object_search.h"

namespace cogrec::study {

bool FindabilityParams::IsValid(std::string* error) const {
  if (!(min_visible_fraction > 0.0 && min_visible_fraction <= 1.0)) {
    *error = "min_visible_fraction: must be in (0, 1]";
    return false;
  }
  if (min_visible_px < 1) {
    *error = "min_visible_px: must be a positive number of pixels";
    return false;
  }
  if (max_poses_tried < 1) {
    *error = "max_poses_tried: must be at least 1";
    return false;
  }
  return true;
}

namespace {

// The standing cells of the search's action space for the target's table alone.
std::vector<search::ActionSpace::Cell> StandingCells(const sim::TestBench& bench,
                                                     const std::string& target_table) {
  const sim::WorldConfig& world = bench.world();
  search::SearchWorld search_world = errand::SearchWorldOf(world);
  search::TargetPrior prior;
  prior.name = "target";
  for (std::size_t k = 0; k < world.tables.size(); ++k) {
    if (world.tables[k].name == target_table) prior.contexts.push_back({static_cast<int>(k), 1.0});
  }
  const search::CameraModel camera = errand::CameraModelOf(bench);
  const BasePose2d start{world.robot.start_x_m, world.robot.start_y_m, world.robot.start_yaw_rad};
  search::SearchParams params;
  const search::ObjectSearch search(search_world, prior, camera,
                                    search::DetectionModel::Constant(params.algorithm, 1.0), params,
                                    start);
  return search.actions().cells();
}

}  // namespace

Findability EvaluateFindability(sim::TestBench* bench, const std::string& target,
                                const std::string& target_table, const FindabilityParams& params) {
  const sim::SettledObject* object = nullptr;
  for (const sim::SettledObject& o : bench->physics().objects()) {
    if (o.model == target) object = &o;
  }
  if (object == nullptr) throw InputError(bench->world().file + ": has no " + target);
  const Eigen::Vector3d centre = bench->ObjectCentreW(*object);
  const sim::RobotModel& robot = bench->robot();
  const double min_range = bench->kinect().params().MinRangeM();
  const double max_range = bench->kinect().params().MaxRangeM();

  const std::vector<search::ActionSpace::Cell> cells = StandingCells(*bench, target_table);
  Findability out;
  if (cells.empty()) return out;
  const int stride = std::max<int>(1, (cells.size() + params.max_poses_tried - 1) /
                                          params.max_poses_tried);
  for (std::size_t k = 0; k < cells.size(); k += stride) {
    TargetView view;
    const Eigen::Vector2d xy = cells[k].xy_W;
    view.base = {xy.x(), xy.y(), std::atan2(centre.y() - xy.y(), centre.x() - xy.x())};
    // Aimed at the centre: the tilt from the camera's height at tilt 0 (the optical centre moves
    // a few centimetres with the tilt; the label view below is what counts).
    const RigidTransform level = robot.X_WRgb(view.base.ToTransform(), 0.0, 0.0);
    const Eigen::Vector3d to_target = centre - level.translation();
    view.tilt_rad = std::clamp(std::atan2(to_target.z(), to_target.head<2>().norm()),
                               robot.tilt_min_rad(), robot.tilt_max_rad());
    view.pan_rad = std::clamp(0.0, robot.pan_min_rad(), robot.pan_max_rad());
    const RigidTransform X_WC = robot.X_WRgb(view.base.ToTransform(), view.pan_rad, view.tilt_rad);
    view.distance_m = (centre - X_WC.translation()).norm();
    ++out.poses_tried;
    if (view.distance_m < min_range || view.distance_m > max_range) continue;
    const std::vector<std::uint16_t> labels = bench->RenderLabels(X_WC);
    view.visible_px = static_cast<int>(std::count(labels.begin(), labels.end(), object->label_id));
    if (view.visible_px == 0) continue;
    view.unoccluded_px = bench->UnoccludedPixelCount(object->label_id, X_WC);
    const bool better = !out.best || view.visible_fraction() > out.best->visible_fraction() ||
                        (view.visible_fraction() == out.best->visible_fraction() &&
                         view.visible_px > out.best->visible_px);
    if (better) out.best = view;
  }
  out.findable = out.best && out.best->visible_fraction() >= params.min_visible_fraction &&
                 out.best->visible_px >= params.min_visible_px;
  return out;
}

}  // namespace cogrec::study
