#include "errand/target_in_view.h"

#include <cstdio>
#include <map>

#include "core/input_error.h"

namespace cogrec::errand {
namespace {

// Pixels per instance label within each segment (segment 0: not an object).
using SegmentLabels = std::map<int, std::map<int, int>>;

SegmentLabels CountSegmentLabels(const std::vector<std::uint16_t>& labels,
                                 const std::vector<std::uint16_t>& segments) {
  COGREC_CHECK(labels.size() == segments.size(),
               "EvaluateTargetInView: labels and segments_image differ in size");
  SegmentLabels counts;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (segments[i] != 0) ++counts[segments[i]][labels[i]];
  }
  return counts;
}

SegmentTruth TruthOf(int segment, const std::map<int, int>& counts, int visible_px,
                     const LabelNames& names, const recognition::RecognitionResult& recognition) {
  SegmentTruth truth;
  truth.id = segment;
  if (segment >= 1 && segment <= static_cast<int>(recognition.observation.objects.size())) {
    const ObservedObject& o = recognition.observation.objects[segment - 1];
    truth.best_match = o.best_match;
    truth.best_posterior = o.best_posterior;
    truth.target_posterior = o.target_posterior;
    truth.candidate = o.candidate;
  }
  int target_px = 0, other_px = 0;
  for (const auto& [label, px] : counts) {
    truth.pixels += px;
    if (label != 0 && label == names.target_label) {
      target_px = px;
    } else if (label != 0 && px > other_px) {
      other_px = px;
      truth.other_label = label;
    }
  }
  truth.share_of_target = visible_px > 0 ? static_cast<double>(target_px) / visible_px : 0.0;
  truth.target_fraction = static_cast<double>(target_px) / truth.pixels;
  truth.other_fraction = static_cast<double>(other_px) / truth.pixels;
  if (truth.other_label > 0 && truth.other_label < static_cast<int>(names.names.size())) {
    truth.other_name = names.names[truth.other_label];
  }
  return truth;
}

nlohmann::json SegmentJson(const std::optional<SegmentTruth>& s) {
  if (!s) return nullptr;
  return {{"id", s->id},
          {"best_match", s->best_match},
          {"best_posterior", s->best_posterior},
          {"target_posterior", s->target_posterior},
          {"candidate", s->candidate},
          {"pixels", s->pixels},
          {"share_of_target", s->share_of_target},
          {"target_fraction", s->target_fraction},
          {"other_object", s->other_label > 0 ? nlohmann::json(s->other_name) : nullptr},
          {"other_fraction", s->other_fraction}};
}

}  // namespace

double TargetInView::fraction_in_view() const {
  return unoccluded_px > 0 ? static_cast<double>(visible_px) / unoccluded_px : 0.0;
}

TargetInView EvaluateTargetInView(const std::vector<std::uint16_t>& labels, int unoccluded_px,
                                  const LabelNames& names,
                                  const recognition::RecognitionResult& recognition,
                                  int candidate_object) {
  TargetInView truth;
  truth.unoccluded_px = unoccluded_px;
  if (names.target_label > 0) {
    for (std::uint16_t label : labels) truth.visible_px += label == names.target_label;
  }
  const SegmentLabels counts = CountSegmentLabels(labels, recognition.segments_image);
  int holding = 0, most = 0;
  for (const auto& [segment, by_label] : counts) {
    const auto it = by_label.find(names.target_label);
    if (names.target_label > 0 && it != by_label.end() && it->second > most) {
      most = it->second;
      holding = segment;
    }
  }
  if (holding > 0) {
    truth.holding = TruthOf(holding, counts.at(holding), truth.visible_px, names, recognition);
  }
  if (counts.count(candidate_object) > 0) {
    truth.candidate = TruthOf(candidate_object, counts.at(candidate_object), truth.visible_px,
                              names, recognition);
  }
  return truth;
}

nlohmann::json ToJson(const TargetInView& truth) {
  return {{"target_pixels", truth.visible_px},
          {"target_unoccluded_pixels", truth.unoccluded_px},
          {"target_in_view", truth.fraction_in_view()},
          {"holding_segment", SegmentJson(truth.holding)},
          {"candidate_segment", SegmentJson(truth.candidate)}};
}

std::string Describe(const TargetInView& truth, const std::string& target) {
  char line[512];
  if (truth.visible_px == 0) {
    std::snprintf(line, sizeof(line), "%s not in view (%d px when unoccluded)", target.c_str(),
                  truth.unoccluded_px);
    return line;
  }
  std::snprintf(line, sizeof(line), "%s in view: %d px, %.0f %% of its unoccluded %d px",
                target.c_str(), truth.visible_px, 100.0 * truth.fraction_in_view(),
                truth.unoccluded_px);
  std::string text = line;
  if (!truth.holding) return text + "; in no segment";
  const SegmentTruth& s = *truth.holding;
  std::snprintf(line, sizeof(line),
                "; most (%.0f %%) in segment %d (best match %s %.3f, target %.3f%s): %.0f %% of "
                "the segment is %s",
                100.0 * s.share_of_target, s.id, s.best_match.c_str(), s.best_posterior,
                s.target_posterior, s.candidate ? ", candidate" : "", 100.0 * s.target_fraction,
                target.c_str());
  text += line;
  if (s.other_label > 0 && s.other_fraction >= 0.1) {
    std::snprintf(line, sizeof(line), ", glued into %s: %.0f %% of the segment", 
                  s.other_name.c_str(), 100.0 * s.other_fraction);
    text += line;
  }
  return text;
}

}  // namespace cogrec::errand
