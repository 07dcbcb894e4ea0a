#include "recognition/front_end.h"

#include <optional>

#include "core/input_error.h"
#include "recognition/cloud_io.h"

namespace cogrec::recognition {

bool FrontEndParams::IsValid(std::string* error) const {
  std::string inner;
  auto fail = [&](const char* part) {
    if (error != nullptr) *error = std::string(part) + "." + inner;
    return false;
  };
  if (!contexts.IsValid(&inner)) return fail("contexts");
  if (!octree.IsValid(&inner)) return fail("octree");
  if (!segmentation.IsValid(&inner)) return fail("segmentation");
  if (!sensor.IsValid(&inner)) return fail("sensor");
  return true;
}

std::vector<ContextSegments> RunFrontEnd(const OrganizedCloud& input,
                                         const std::optional<RigidTransform>& X_WC,
                                         const std::optional<CameraIntrinsics>& intrinsics,
                                         const FrontEndParams& params) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("FrontEndParams: " + error);
  // As the recognizer does: readings no sensor gives are no reading.
  std::optional<OrganizedCloud> cleaned;
  const OrganizedCloud& cloud = PlausibleCloud(input, &cleaned);
  std::vector<ContextSegments> out;
  std::vector<Context> contexts = FindContexts(cloud, X_WC, params.contexts);
  if (contexts.empty()) return out;
  const CameraIntrinsics K = intrinsics ? *intrinsics : FitIntrinsics(cloud);
  for (Context& context : contexts) {
    Octree octree(cloud, context, params.octree);
    std::vector<ObjectSegment> segments = SegmentOctree(octree, cloud, K, params.segmentation, params.sensor);
    out.push_back({std::move(context), std::move(octree), std::move(segments)});
  }
  return out;
}

}  // namespace cogrec::recognition
