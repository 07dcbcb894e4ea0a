#include "training/solo_views.h"

#include "core/input_error.h"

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

}  // namespace cogrec::training
