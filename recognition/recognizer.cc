#include "recognition/recognizer.h"

#include <chrono>

#include "core/input_error.h"
#include "recognition/scene_builder.h"

namespace cogrec::recognition {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Stage order of RecognitionResult::timings.
enum Stage { kContexts, kOctree, kSegmentation, kOcclusion, kObservation };

}  // namespace

bool RecognizerParams::IsValid(std::string* error) const {
  std::string inner;
  if (!front_end.IsValid(&inner)) {
    if (error != nullptr) *error = "front_end." + inner;
    return false;
  }
  if (!occlusion.IsValid(&inner)) {
    if (error != nullptr) *error = "occlusion." + inner;
    return false;
  }
  return true;
}

Recognizer::Recognizer(const RecognizerParams& params) : params_(params) {
  std::string error;
  if (!params_.IsValid(&error)) throw InputError("RecognizerParams: " + error);
}

RecognitionResult Recognizer::Recognize(const OrganizedCloud& cloud,
                                        const std::optional<RigidTransform>& X_WC,
                                        const std::optional<CameraIntrinsics>& intrinsics) const {
  RecognitionResult result;
  result.timings = {{"contexts", 0.0}, {"octree", 0.0}, {"segmentation", 0.0},
                    {"occlusion", 0.0}, {"observation", 0.0}};
  auto start = Clock::now();
  const CameraIntrinsics K = intrinsics ? *intrinsics : FitIntrinsics(cloud);
  std::vector<Context> contexts = FindContexts(cloud, X_WC, params_.front_end.contexts);
  result.timings[kContexts].ms = MsSince(start);
  for (Context& context : contexts) {
    start = Clock::now();
    Octree octree(cloud, context, params_.front_end.octree);
    result.timings[kOctree].ms += MsSince(start);
    start = Clock::now();
    std::vector<ObjectSegment> segments =
        SegmentOctree(octree, cloud, K, params_.front_end.segmentation);
    result.timings[kSegmentation].ms += MsSince(start);
    result.front_end.push_back({std::move(context), std::move(octree), std::move(segments)});
  }

  start = Clock::now();
  std::vector<std::vector<SegmentOcclusion>> occlusion(result.front_end.size());
  int id = 0;
  for (std::size_t c = 0; c < result.front_end.size(); ++c) {
    const ContextSegments& cs = result.front_end[c];
    for (std::size_t s = 0; s < cs.segments.size(); ++s) {
      occlusion[c].push_back(FindOcclusionBoundary(cloud, K, cs.context, cs.octree,
                                                   cs.segments[s], cs.segments,
                                                   params_.occlusion));
      RecognizedObject object;
      object.id = ++id;
      object.context_index = static_cast<int>(c);
      object.segment_index = static_cast<int>(s);
      object.occlusion = occlusion[c].back();
      for (int f = 0; f < kFeatureCount; ++f) {
        object.confidence[f] =
            FeatureConfidence(static_cast<Feature>(f), object.occlusion.summary);
      }
      result.objects.push_back(std::move(object));
    }
  }
  result.timings[kOcclusion].ms = MsSince(start);

  // HOOK(features): a "features" timing here: per RecognizedObject, the geometric, colour and
  // SIFT features of its segment (recognition/features*).
  // HOOK(fusion): a "fusion" timing here: likelihoods per catalogue object, each scaled by
  // ScaleLikelihood(l, object.confidence[f]), fused into posteriors (recognition/fusion*), then
  // copied into observation.objects[k - 1].best_match / best_posterior / target_posterior.

  start = Clock::now();
  result.world_known = X_WC.has_value();
  RigidTransform X = RigidTransform::Identity();
  if (X_WC) X = *X_WC;
  else if (!result.front_end.empty()) X = LevelledCameraFrame(result.front_end[0].context);
  result.observation = BuildSceneObservation(cloud, result.front_end, occlusion, X, K);
  result.segments_image.assign(cloud.size(), 0);
  for (const RecognizedObject& object : result.objects) {
    const ObjectSegment& segment =
        result.front_end[object.context_index].segments[object.segment_index];
    for (int i : segment.pixels) result.segments_image[i] = static_cast<std::uint16_t>(object.id);
  }
  result.timings[kObservation].ms = MsSince(start);
  return result;
}

}  // namespace cogrec::recognition
