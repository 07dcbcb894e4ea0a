#include "training/solo_views.h"

#include <algorithm>

#include "core/input_error.h"
#include "search/camera_model.h"

namespace cogrec::training {

sim::WorldConfig SoloWorld(const sim::WorldConfig& base, const std::string& object,
                           double light_scale, unsigned seed,
                           std::optional<double> table_height_m) {
  sim::WorldConfig world = base;
  world.tables = {base.tables.front()};
  if (table_height_m) world.tables.front().size_m[2] = *table_height_m;
  sim::ObjectConfig solo;
  solo.name = object;
  solo.model = object;
  solo.placement.table = world.tables.front().name;
  solo.placement.fixed_xy_m = world.tables.front().center_m;
  solo.placement.fixed_yaw_rad = 0.0;
  world.objects = {solo};
  for (sim::LightConfig& light : world.lights) light.intensity *= light_scale;
  world.ambient *= light_scale;
  world.seed = seed;
  return world;
}

double TiltOnto(const sim::RobotModel& robot, const RigidTransform& X_WB,
                const Eigen::Vector3d& p_WTarget, double initial_tilt_rad) {
  double tilt = initial_tilt_rad;
  for (int step = 0; step < 3; ++step) {
    const Eigen::Vector3d p_WC = robot.X_WRgb(X_WB, 0.0, tilt).translation();
    tilt = std::clamp(-search::ViewingAngleRad(p_WC, p_WTarget), robot.tilt_min_rad(),
                      robot.tilt_max_rad());
  }
  return tilt;
}

const recognition::RecognizedObject* MatchSoloObject(const recognition::RecognitionResult& result,
                                                     const std::vector<std::uint16_t>& labels,
                                                     int* object_pixels, int* overlap_pixels) {
  COGREC_CHECK(result.segments_image.size() == labels.size(),
               "segments and labels must share the RGB grid");
  std::vector<int> overlap(result.objects.size() + 1, 0);
  int pixels = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != 1) continue;
    ++pixels;
    ++overlap[result.segments_image[i]];
  }
  if (object_pixels != nullptr) *object_pixels = pixels;
  // overlap[0] counts the object's pixels outside every segment.
  int best = 0;
  for (std::size_t k = 1; k < overlap.size(); ++k) {
    if (overlap[k] > (best == 0 ? 0 : overlap[best])) best = static_cast<int>(k);
  }
  if (best == 0) return nullptr;
  if (overlap_pixels != nullptr) *overlap_pixels = overlap[best];
  return &result.objects[best - 1];
}

std::optional<recognition::RecognizedObject> WholeSoloObject(
    const recognition::Recognizer& recognizer, const recognition::OrganizedCloud& cloud,
    const CameraIntrinsics& K, const recognition::RecognitionResult& result,
    const std::vector<std::uint16_t>& labels, int* object_pixels, int* overlap_pixels) {
  const recognition::RecognizedObject* best = MatchSoloObject(result, labels, object_pixels);
  if (best == nullptr) return std::nullopt;
  std::vector<int> on(result.objects.size() + 1, 0), all(result.objects.size() + 1, 0);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    ++all[result.segments_image[i]];
    if (labels[i] == 1) ++on[result.segments_image[i]];
  }
  std::vector<int> parts;
  int overlap = 0;
  for (const recognition::RecognizedObject& object : result.objects) {
    const bool mostly_on = 2 * on[object.id] > all[object.id];
    if (object.id == best->id ||
        (object.context_index == best->context_index && mostly_on)) {
      parts.push_back(object.id);
      overlap += on[object.id];
    }
  }
  if (overlap_pixels != nullptr) *overlap_pixels = overlap;
  if (parts.size() == 1) return *best;
  return recognizer.AnalyseJoined(cloud, K, result, parts);
}

}  // namespace cogrec::training
