#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/camera_intrinsics.h"
#include "core/pose.h"
#include "core/scene_observation.h"
#include "recognition/adaptive_confidence.h"
#include "recognition/cloud_io.h"
#include "recognition/feature_models.h"
#include "recognition/front_end.h"
#include "recognition/occlusion_boundary.h"

namespace cogrec::recognition {

struct RecognizerParams {
  FrontEndParams front_end;
  OcclusionParams occlusion;
  AdaptiveConfidenceParams adaptive;
  // With models: two segments of one context that border each other as occluder and occluded
  // (an OBC of one names the other), that best-match the same model, and whose union matches it
  // about as well as the better part alone (its evidence, the log of equation (1)'s ratio, at
  // most merge_evidence_tolerance below the part's), are one object that the segmentation split
  // by its own shape (a bowl's near rim hides its inside) and become one segment. The union's
  // occlusion, features and posteriors are computed anew; two touching objects, even two of a
  // kind, do not pass, since their union measures like neither.
  bool merge_parts_of_one_object = true;
  // ln 10: a union within a factor 10 of the better part's ratio. The yellow cup seen into from
  // the cup_in_plain_view start splits into its body (evidence 13.4) and its inside (0.8); the
  // whole cup has 12.7, all three sure of the cup, and with no tolerance the body alone stood for
  // the cup 2 cm off its centre. 1, ln 10 and 5 all join it, and gave the same tuning views and
  // scenarios (docs/recognition.md).
  double merge_evidence_tolerance = 2.302585092994046;
  // And the union must be explained: its evidence at least this. Without it, on mOSD (whose
  // objects no model knows) real stacked boxes that both best-matched one bench box were joined
  // at evidence far below 0 (181 objects found by the front end, 178 with models; 181 with this
  // floor). Chosen on the tuning seeds 3 and 5 and all 53 mOSD scenes (docs/recognition.md,
  // "Parts of one object, joined by their models").
  double merge_min_union_evidence = 0.0;
  // With models: stacked objects that the segmentation left as one segment (flush sides, one
  // colour) are cut apart where the models say so. A segment that no model explains (its best
  // evidence, the log of equation (1)'s ratio, below split_max_whole_evidence) is tried cut
  // across at the height of each model's body (its mean height feature) above what it stands
  // on: the part below is measured from there, the part above from the cut (it stands on the
  // lower object; ObjectSegment::base_height_m). The split_screened_cuts cuts whose parts' shapes
  // alone match a model best are analysed in full, and the best of them is taken when the weaker
  // part's evidence is at least split_min_part_evidence and exceeds the whole's by
  // split_evidence_gain. Cutting repeats on the parts (a stack of three).
  // Chosen on the tuning seeds 3 and 5 (150 rendered views each, 30 an arrangement) and all 53
  // mOSD scenes (docs/recognition.md, "Stacks cut by the models").
  bool split_stacked_objects = true;
  // Touching objects left as one segment (two cans side by side, a box against a bottle) are cut
  // the same way, by upright planes across the long axis of the segment's footprint,
  // split_side_step_m apart; both parts stand where the segment stands, and the same gain
  // decides, with each part explained (evidence at least split_min_side_part_evidence). Only the
  // side cuts whose parts' shapes alone have evidence at least split_min_side_shape_evidence are
  // analysed in full. On the tuning seeds 3 and 5 and the 53 mOSD scenes: a shape floor of 0
  // found 2 objects fewer than -2 (of 2193) and kept real scenes at the time they took without
  // side cuts (-2: 1.8 times as long); the long axis alone found as many as 2 or 4 directions; a
  // step of 1 cm found 1 more than 5 mm and 3 more than 2 cm, screening half as many cuts as
  // 5 mm; a part floor of -2 (the stack cut's) cut a real box in a complex mOSD scene, -1 too, 0
  // none, all three finding the same rendered objects (docs/recognition.md, "Touching objects
  // cut by the models").
  bool split_touching_objects = true;
  double split_side_step_m = 0.01;
  double split_min_side_part_evidence = 0.0;
  double split_min_side_shape_evidence = 0.0;
  double split_max_whole_evidence = 0.0;
  // Below 0: in clutter an object's own model often has evidence a little below 0, the best
  // rival winning a few features; -2 cut no real mOSD object (whose objects no model knows),
  // -3 and -4 cut a real cylinder; -inf cut real objects and single rendered ones.
  double split_min_part_evidence = -2.0;
  double split_evidence_gain = 2.302585092994046;  // ln 10, as the merge's tolerance
  // Each part keeps at least this many octree cells and points.
  int split_min_part_cells = 10;
  int split_min_part_points = 300;
  int split_screened_cuts = 2;  // all cuts analysed in full found the same objects (seed 3)
  // The lower part of a stack cut has its top hidden by the upper (ObjectSegment::carries_object):
  // its top layer's five features are not used (held out, stacked objects found 746 -> 776 of
  // 847 with the height below; docs/recognition.md, "Hidden tops").
  bool split_lower_top_hidden = true;
  // The upper part must rise at least this far above the cut: a whole object stands there, not
  // a slab of the lower object's top (the shortest model, the bowl, is 6.5 cm). 5 and 6 cm found
  // the most on seed 3 and all of mOSD, 6 cm one more on seed 5; 5 cm keeps a margin below the
  // bowl (docs/recognition.md, "Hidden tops").
  double split_min_upper_part_height_m = 0.05;

  // False, with a message naming the field and the rule, when a value is out of range.
  bool IsValid(std::string* error) const;
};

struct StageTiming {
  std::string stage;  // contexts, octree, segmentation, occlusion, observation, ...
  double ms = 0.0;    // wall time
};

// One segmented object of the frame.
struct RecognizedObject {
  int id = 0;  // k of segments_image and SceneObservation::objects[k - 1]
  int context_index = 0;  // into RecognitionResult::front_end
  int segment_index = 0;  // into front_end[context_index].segments
  SegmentOcclusion occlusion;
  // Its distance, the depth noise there and its colour separation.
  ObjectEnvironment environment;
  // Per Feature (index = static_cast<int>(Feature)), each in [0, 1]: FeatureConfidence from
  // occlusion, EnvironmentConfidence from light and range, and their product, which fusion uses.
  std::array<double, kFeatureCount> occlusion_confidence{};
  std::array<double, kFeatureCount> environment_confidence{};
  std::array<double, kFeatureCount> confidence{};
  // The nine geometric numbers, the colour clusters and the SIFT keypoints of its segment.
  CandidateFeatures features;
  // With object models: P(M_k | c = o_i) per feature row k (feature_models.h) and model i, each
  // already scaled toward 0.5 by `confidence`, and the posterior of each model by equation (1)
  // with equiprobable priors. Empty without models.
  FeatureLikelihoods likelihoods;
  std::vector<double> posteriors;
  int best_model = -1;  // index of the highest posterior, -1 without models
};

struct RecognitionResult {
  std::vector<ContextSegments> front_end;
  std::vector<RecognizedObject> objects;
  SceneObservation observation;
  // The frame's light (its illumination also in observation.illumination).
  FrameEnvironment environment;
  // True when X_WC was given; otherwise W is LevelledCameraFrame of the first context (or the
  // camera frame itself when no context was found).
  bool world_known = false;
  // Per pixel of the input, row-major: 0 = not an object, k = object k.
  std::vector<std::uint16_t> segments_image;
  std::vector<StageTiming> timings;
};

// Recognition of one frame: front end (contexts, octree, segmentation), occlusion boundary cells
// and the SceneObservation the search gets. Plain to construct; Recognize keeps no state.
class Recognizer {
 public:
  // Throws InputError when params are invalid. Without `models`, objects are segmented,
  // measured and their occlusion found, but not classified. `target`: the model whose posterior
  // the observation reports (empty: none); it must be in `models`.
  explicit Recognizer(const RecognizerParams& params = {},
                      std::optional<ObjectModelSet> models = std::nullopt,
                      std::string target = "");

  const RecognizerParams& params() const { return params_; }
  const std::optional<ObjectModelSet>& models() const { return models_; }
  const std::string& target() const { return target_; }

  // cloud: organized, in the camera optical frame C. X_WC: the camera in the world when known.
  // intrinsics: the frame's; fitted from the cloud when absent (throws InputError when fewer than
  // 100 points are valid). No table or no object is an empty result, not an error.
  RecognitionResult Recognize(const OrganizedCloud& cloud,
                              const std::optional<RigidTransform>& X_WC,
                              const std::optional<CameraIntrinsics>& intrinsics) const;

  // The objects `ids` of `result` (from Recognize on `cloud` with intrinsics K), all of one
  // context, joined into one and analysed beside the context's other segments as Recognize
  // analyses each: for training on an object alone that the segmentation split, where the
  // pixels' labels say which segments are its parts. segment_index is that of the first part
  // (in the context's segment list), id the smallest of ids.
  // Throws InputError when ids is empty, names no object of result or spans contexts.
  RecognizedObject AnalyseJoined(const OrganizedCloud& cloud, const CameraIntrinsics& K,
                                 const RecognitionResult& result,
                                 const std::vector<int>& ids) const;

 private:
  // Occlusion boundary cells, features and (with models) fusion of segments[s], a segment list
  // on the context and octree of `cs` (its own or one with some segments joined or cut);
  // heights are measured from the context raised by the segment's base height. The time of each
  // of the three is added to `ms` when given.
  struct AnalysisMs {
    double occlusion = 0.0, features = 0.0, fusion = 0.0;
  };
  RecognizedObject Analyse(const OrganizedCloud& cloud, const CameraIntrinsics& K,
                           const FrameEnvironment& environment, const ContextSegments& cs,
                           const std::vector<ObjectSegment>& segments, int s,
                           AnalysisMs* ms = nullptr) const;
  // RecognizerParams::merge_parts_of_one_object on one context's segments and their analyses.
  void MergePartsOfOneObject(const OrganizedCloud& cloud, const CameraIntrinsics& K,
                             const FrameEnvironment& environment, ContextSegments* cs,
                             std::vector<RecognizedObject>* objects) const;

  // RecognizerParams::split_stacked_objects and split_touching_objects on one context's segments
  // and their analyses.
  void CutUnexplainedSegments(const OrganizedCloud& cloud, const CameraIntrinsics& K,
                              const FrameEnvironment& environment, ContextSegments* cs,
                              std::vector<RecognizedObject>* objects) const;

  RecognizerParams params_;
  std::optional<ObjectModelSet> models_;
  std::string target_;
  int target_model_ = -1;
};

}  // namespace cogrec::recognition
