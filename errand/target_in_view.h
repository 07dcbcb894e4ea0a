#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "recognition/recognizer.h"

namespace cogrec::errand {

// Ground truth of one look for the run report: how much of the target the frame shows and which
// segment holds it, so that "in view but not confirmed" and "glued into another object" show at a
// glance. The evaluator computes it from the sim's instance labels of that capture, never through
// the backend the loop talks to.

// A segment of the recognizer's output against the instance labels.
struct SegmentTruth {
  int id = 0;  // k of segments_image and of the observation's objects
  std::string best_match;
  double best_posterior = 0.0;
  double target_posterior = 0.0;  // fused, as the search got it
  bool candidate = false;
  int pixels = 0;
  double share_of_target = 0.0;   // of the target's visible pixels, those in this segment
  double target_fraction = 0.0;   // of this segment's pixels, those of the target
  // The object other than the target with the most pixels in the segment (label 0: none).
  int other_label = 0;
  std::string other_name;
  double other_fraction = 0.0;  // of this segment's pixels
};

struct TargetInView {
  int visible_px = 0;     // pixels labelled as the target in the capture
  int unoccluded_px = 0;  // the target's pixels when drawn alone from the same camera
  // The segment that holds most of the target's visible pixels, when any does.
  std::optional<SegmentTruth> holding;
  // The segment of the look's most likely target (ErrandStep::target_object), when there is one.
  std::optional<SegmentTruth> candidate;

  // visible_px / unoccluded_px, 0 when the target is outside the view.
  double fraction_in_view() const;
};

// The evaluator's names of the instance labels: names[k] for label k (names[0] unused).
struct LabelNames {
  std::vector<std::string> names;
  int target_label = 0;  // 0: the target is not in the world
};

// `labels`: the capture's instance labels on the RGB grid, the grid of recognition's
// segments_image (aborts when the sizes differ). `candidate_object`: the step's target_object.
TargetInView EvaluateTargetInView(const std::vector<std::uint16_t>& labels, int unoccluded_px,
                                  const LabelNames& names,
                                  const recognition::RecognitionResult& recognition,
                                  int candidate_object);

nlohmann::json ToJson(const TargetInView& truth);
// One line for report.md, e.g. "yellow_cup in view: 812 px, 64 % of its unoccluded 1270 px;
// most (93 %) in segment 3 (best match cereal_box_a 0.96, target 0.000), glued: 58 % of the
// segment is cereal_box_a".
std::string Describe(const TargetInView& truth, const std::string& target);

}  // namespace cogrec::errand
