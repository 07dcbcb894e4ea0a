#include "recognition/recognizer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

#include "core/input_error.h"
#include "recognition/colour_features.h"
#include "recognition/feature_models.h"
#include "recognition/fusion.h"
#include "recognition/geometric_features.h"
#include "recognition/occlusion_boundary.h"
#include "recognition/scene_builder.h"
#include "recognition/sift_features.h"

namespace cogrec::recognition {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Stage order of RecognitionResult::timings.
enum Stage { kContexts, kOctree, kSegmentation, kOcclusion, kFeatures, kFusion, kObservation };

// `segments` with the ones at indices `parts` replaced by their union, which comes last, as the
// segmentation would have made it.
std::vector<ObjectSegment> WithPartsJoined(const std::vector<ObjectSegment>& segments,
                                           const std::set<int>& parts) {
  std::vector<ObjectSegment> out;
  std::optional<ObjectSegment> whole;
  for (int s = 0; s < static_cast<int>(segments.size()); ++s) {
    if (!parts.count(s)) {
      out.push_back(segments[s]);
    } else {
      whole = whole ? JoinSegments(*whole, segments[s]) : segments[s];
    }
  }
  out.push_back(*whole);
  return out;
}

// Evidence (equation (1)'s log ratio) of an analysed segment for `model`; -infinity when the
// evidence is undefined (floored likelihoods keep it finite otherwise).
double EvidenceFor(int model, const RecognizedObject& object) {
  const double e = EvidenceLogRatio(model, object.likelihoods);
  return std::isnan(e) ? -std::numeric_limits<double>::infinity() : e;
}

// EvidenceFor its best model; -infinity when it has none.
double BestEvidence(const RecognizedObject& object) {
  if (object.best_model < 0) return -std::numeric_limits<double>::infinity();
  return EvidenceFor(object.best_model, object);
}

// The segment made of `cells` of the octree: their pixels (sorted) and the points' mean.
ObjectSegment SegmentOfCells(const Octree& octree, const OrganizedCloud& cloud,
                             std::vector<int> cells) {
  ObjectSegment part;
  std::sort(cells.begin(), cells.end());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int c : cells) {
    for (int i : octree.CellPixels(c)) {
      part.pixels.push_back(i);
      sum += cloud.p_C[i].cast<double>();
    }
  }
  std::sort(part.pixels.begin(), part.pixels.end());
  part.cells = std::move(cells);
  part.point_count = static_cast<int>(part.pixels.size());
  if (part.point_count > 0) part.centroid_C = sum / part.point_count;
  return part;
}

// `summary` of an object that carries another (ObjectSegment::carries_object): its top layer is
// hidden whole, by the object standing on it, whatever the image's occlusion boundary says.
OcclusionSummary WithTopLayerHidden(OcclusionSummary summary) {
  summary.layer_fraction[static_cast<int>(Layer::kTop)] = 1.0;
  return summary;
}

// Whether geometric feature k (Feature order, the order of GeometricFeatures::AsArray) is one
// that a hidden top layer leaves unmeasured: FeatureConfidence's rule, asked once.
bool OfTheTop(int k) {
  static const std::array<bool, kGeometricFeatureCount> of_the_top = [] {
    std::array<bool, kGeometricFeatureCount> of{};
    const OcclusionSummary hidden = WithTopLayerHidden({});
    for (int f = 0; f < kGeometricFeatureCount; ++f) {
      of[f] = FeatureConfidence(static_cast<Feature>(f), hidden) == 0.0;
    }
    return of;
  }();
  return of_the_top[k];
}

// The strongest evidence any model has from the nine geometric numbers alone (the log of
// equation (1)'s ratio over those rows, without occlusion or environment confidence); without
// the top layer's when `top_hidden`.
double GeometricEvidence(const ObjectModelSet& models, const GeometricFeatures& features,
                         bool top_hidden = false) {
  const std::array<double, GeometricFeatures::kCount> x = features.AsArray();
  const std::size_t n = models.objects.size();
  std::vector<std::array<double, GeometricFeatures::kCount>> log_l(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < GeometricFeatures::kCount; ++k) {
      log_l[i][k] = std::log(models.objects[i].geometric[k].Likelihood(x[k]));
    }
  }
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    double e = 0.0;
    for (int k = 0; k < GeometricFeatures::kCount; ++k) {
      if (top_hidden && OfTheTop(k)) continue;
      double rival = -std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < n; ++j) {
        if (j != i) rival = std::max(rival, log_l[j][k]);
      }
      e += log_l[i][k] - rival;
    }
    best = std::max(best, e);
  }
  return best;
}

// `context` raised by `height_m` along its normal: heights above it are heights above the cut.
Context Raised(const Context& context, double height_m) {
  Context raised = context;
  raised.origin_C += height_m * context.normal_C;
  raised.offset_m -= height_m;
  return raised;
}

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
  if (!adaptive.IsValid(&inner)) {
    if (error != nullptr) *error = "adaptive." + inner;
    return false;
  }
  if (!(merge_evidence_tolerance >= 0.0)) {
    if (error != nullptr) *error = "merge_evidence_tolerance: must be at least 0";
    return false;
  }
  if (std::isnan(merge_min_union_evidence)) {
    if (error != nullptr) *error = "merge_min_union_evidence: must be a number";
    return false;
  }
  if (!std::isfinite(split_min_part_evidence)) {
    if (error != nullptr) *error = "split_min_part_evidence: must be finite";
    return false;
  }
  if (!(split_evidence_gain >= 0.0 && std::isfinite(split_evidence_gain))) {
    if (error != nullptr) *error = "split_evidence_gain: must be at least 0";
    return false;
  }
  if (!(split_side_step_m > 0.0 && std::isfinite(split_side_step_m))) {
    if (error != nullptr) *error = "split_side_step_m: must be a positive length";
    return false;
  }
  if (!std::isfinite(split_min_side_part_evidence)) {
    if (error != nullptr) *error = "split_min_side_part_evidence: must be finite";
    return false;
  }
  if (std::isnan(split_min_side_shape_evidence)) {
    if (error != nullptr) *error = "split_min_side_shape_evidence: must be a number";
    return false;
  }
  if (!(split_min_upper_part_height_m >= 0.0 && std::isfinite(split_min_upper_part_height_m))) {
    if (error != nullptr) *error = "split_min_upper_part_height_m: must be a length of at least 0";
    return false;
  }
  if (std::isnan(split_max_whole_evidence)) {
    if (error != nullptr) *error = "split_max_whole_evidence: must be a number";
    return false;
  }
  if (split_min_part_cells < 1 || split_min_part_points < 1 || split_screened_cuts < 1) {
    if (error != nullptr) {
      *error = split_min_part_cells < 1    ? "split_min_part_cells: must be at least 1"
               : split_min_part_points < 1 ? "split_min_part_points: must be at least 1"
                                           : "split_screened_cuts: must be at least 1";
    }
    return false;
  }
  return true;
}

Recognizer::Recognizer(const RecognizerParams& params, std::optional<ObjectModelSet> models,
                       std::string target)
    : params_(params), models_(std::move(models)), target_(std::move(target)) {
  std::string error;
  if (!params_.IsValid(&error)) throw InputError("RecognizerParams: " + error);
  if (models_ && !models_->IsValid(&error)) throw InputError("object models: " + error);
  if (models_ && models_->objects.size() < 2) {
    throw InputError("object models: fusion needs at least two objects to compare");
  }
  if (!target_.empty()) {
    if (!models_) throw InputError("target '" + target_ + "' given without object models");
    const std::vector<std::string> names = models_->names();
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == target_) target_model_ = static_cast<int>(i);
    }
    if (target_model_ < 0) {
      std::string list;
      for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
      throw InputError("target '" + target_ + "' has no object model (models: " + list + ")");
    }
  }
}

RecognizedObject Recognizer::Analyse(const OrganizedCloud& cloud, const CameraIntrinsics& K,
                                     const FrameEnvironment& environment,
                                     const ContextSegments& cs,
                                     const std::vector<ObjectSegment>& segments, int s,
                                     AnalysisMs* ms) const {
  AnalysisMs local;
  if (ms == nullptr) ms = &local;
  RecognizedObject object;
  object.segment_index = s;
  const ObjectSegment& segment = segments[s];
  const Octree& octree = cs.octree;
  // An object standing on another is measured from the other's top.
  std::optional<Context> raised;
  if (segment.base_height_m > 0.0) raised = Raised(cs.context, segment.base_height_m);
  const Context& context = raised ? *raised : cs.context;
  auto start = Clock::now();
  object.occlusion = FindOcclusionBoundary(cloud, K, context, octree, segment, segments,
                                           params_.occlusion);
  // An object that carries another has its top hidden: what its top layer shows is the other's
  // foot, so the features of the top count for nothing.
  const OcclusionSummary summary = segment.carries_object
                                       ? WithTopLayerHidden(object.occlusion.summary)
                                       : object.occlusion.summary;
  for (int f = 0; f < kFeatureCount; ++f) {
    object.occlusion_confidence[f] = FeatureConfidence(static_cast<Feature>(f), summary);
  }
  ms->occlusion += MsSince(start);

  start = Clock::now();
  object.features.geometric = ComputeGeometricFeatures(octree, segment, context);
  object.features.colour = ComputeColourFeatures(cloud, segment);
  object.features.sift = ComputeSiftFeatures(cloud, segment);
  // The environment the features were measured in, and how far to trust them there.
  object.environment = MeasureObjectEnvironment(cloud, segment, environment,
                                                params_.front_end.sensor, params_.adaptive);
  object.environment_confidence = EnvironmentConfidence(
      environment, object.environment, octree.params().cell_size_m, params_.adaptive);
  for (int f = 0; f < kFeatureCount; ++f) {
    object.confidence[f] = object.occlusion_confidence[f] * object.environment_confidence[f];
  }
  ms->features += MsSince(start);

  // Fusion (equation 1): each feature's likelihoods pulled toward 0.5 by how much occlusion,
  // light and range affect it, equiprobable priors over the models.
  start = Clock::now();
  if (models_) {
    const std::size_t n = models_->objects.size();
    const std::vector<double> priors(n, 1.0 / static_cast<double>(n));
    object.likelihoods = Likelihoods(*models_, object.features);
    for (int k = 0; k < kFeatureRowCount; ++k) {
      for (double& l : object.likelihoods.per_feature[k]) {
        l = ScaleTowardHalf(l, object.confidence[k]);
      }
    }
    object.posteriors = Posteriors(object.likelihoods, priors);
    object.best_model = static_cast<int>(
        std::max_element(object.posteriors.begin(), object.posteriors.end()) -
        object.posteriors.begin());
  }
  ms->fusion += MsSince(start);
  return object;
}

void Recognizer::MergePartsOfOneObject(const OrganizedCloud& cloud, const CameraIntrinsics& K,
                                       const FrameEnvironment& environment, ContextSegments* cs,
                                       std::vector<RecognizedObject>* objects) const {
  std::set<std::pair<int, int>> rejected;  // by segment id, smaller first
  for (bool merged = true; merged;) {
    merged = false;
    std::vector<ObjectSegment>& segments = cs->segments;
    for (std::size_t a = 0; a < objects->size() && !merged; ++a) {
      const RecognizedObject& occluded = (*objects)[a];
      for (const OcclusionBoundaryCell& obc : occluded.occlusion.cells) {
        const auto b_it = std::find_if(segments.begin(), segments.end(), [&](const auto& seg) {
          return seg.id == obc.occluder_segment_id;
        });
        if (obc.occluder_segment_id == 0 || b_it == segments.end()) continue;
        const std::size_t b = static_cast<std::size_t>(b_it - segments.begin());
        const RecognizedObject& occluder = (*objects)[b];
        const int model = occluded.best_model;
        const std::pair<int, int> pair = std::minmax(segments[a].id, segments[b].id);
        if (model < 0 || occluder.best_model != model || rejected.count(pair)) continue;
        // The union in the list in place of the parts.
        std::vector<ObjectSegment> joined =
            WithPartsJoined(segments, {static_cast<int>(a), static_cast<int>(b)});
        const RecognizedObject trial =
            Analyse(cloud, K, environment, *cs, joined, static_cast<int>(joined.size()) - 1);
        // The union must explain the pixels about as well as the better part alone: compared by
        // the evidence, since posteriors near 1 round to 1 for parts and union alike.
        auto evidence = [model](const RecognizedObject& o) { return EvidenceFor(model, o); };
        const double stronger = std::max(evidence(occluded), evidence(occluder));
        if (trial.best_model != model ||
            evidence(trial) < stronger - params_.merge_evidence_tolerance ||
            evidence(trial) < params_.merge_min_union_evidence) {
          rejected.insert(pair);
          continue;
        }
        // Accepted: renumber by decreasing point count, as the segmentation numbers them, and
        // analyse every segment of the context again (occluder ids changed).
        NumberByPointCount(&joined);
        segments = std::move(joined);
        objects->clear();
        for (std::size_t k = 0; k < segments.size(); ++k) {
          objects->push_back(Analyse(cloud, K, environment, *cs, segments, static_cast<int>(k)));
        }
        rejected.clear();
        merged = true;
        break;
      }
    }
  }
}

namespace {

// A cut of one segment into two parts, by their cells and points (their pixels are gathered only
// for the cuts analysed in full), with the weaker part's geometric evidence.
struct CutTrial {
  double screen = 0.0;
  ObjectSegment first, second;
  bool side = false;  // a side cut (upright), else a stack cut
};

// The split_screened_cuts best of `trials` by their screen (the first of equals kept first).
std::vector<CutTrial> BestScreened(std::vector<CutTrial> trials, const RecognizerParams& params) {
  std::stable_sort(trials.begin(), trials.end(),
                   [](const CutTrial& a, const CutTrial& b) { return a.screen > b.screen; });
  if (static_cast<int>(trials.size()) > params.split_screened_cuts) {
    trials.resize(params.split_screened_cuts);
  }
  return trials;
}

// Builds and screens cuts of one segment of a context.
class CutScreen {
 public:
  CutScreen(const ContextSegments& cs, const ObjectModelSet& models,
            const RecognizerParams& params)
      : cs_(cs), models_(models), params_(params) {}

  // The trial with `first` and `second` as parts, standing at the given heights; nullopt when a
  // part is too small or its shape's evidence is below `floor`.
  std::optional<CutTrial> Trial(std::vector<int> first, double first_base, bool first_carries,
                                std::vector<int> second, double second_base, bool second_carries,
                                double floor = -std::numeric_limits<double>::infinity()) const {
    const int min_cells = params_.split_min_part_cells;
    if (static_cast<int>(first.size()) < min_cells ||
        static_cast<int>(second.size()) < min_cells) {
      return std::nullopt;
    }
    CutTrial trial;
    trial.first = CellsOnly(std::move(first), first_base, first_carries);
    trial.second = CellsOnly(std::move(second), second_base, second_carries);
    if (trial.first.point_count < params_.split_min_part_points ||
        trial.second.point_count < params_.split_min_part_points) {
      return std::nullopt;
    }
    const double first_evidence = ShapeEvidence(trial.first);
    if (first_evidence < floor) return std::nullopt;
    trial.screen = std::min(first_evidence, ShapeEvidence(trial.second));
    if (trial.screen < floor) return std::nullopt;
    return trial;
  }

 private:
  ObjectSegment CellsOnly(std::vector<int> cells, double base_height_m, bool carries) const {
    ObjectSegment part;
    part.carries_object = carries;
    for (int c : cells) part.point_count += cs_.octree.cell(c).point_count;
    part.cells = std::move(cells);
    part.base_height_m = base_height_m;
    return part;
  }
  double ShapeEvidence(const ObjectSegment& part) const {
    const Context context = Raised(cs_.context, part.base_height_m);
    return GeometricEvidence(models_, ComputeGeometricFeatures(cs_.octree, part, context),
                             part.carries_object);
  }

  const ContextSegments& cs_;
  const ObjectModelSet& models_;
  const RecognizerParams& params_;
};

// Stack cuts: across the segment at each model's body height above what it stands on; the part
// below first.
std::vector<CutTrial> StackCuts(const ContextSegments& cs, const ObjectSegment& segment,
                                const ObjectModelSet& models, const CutScreen& screen,
                                const RecognizerParams& params) {
  // Where a lower object's top may be: each model's body height, once within half a cell.
  const double cell = cs.octree.params().cell_size_m;
  std::vector<double> cuts;
  for (const ObjectModel& model : models.objects) cuts.push_back(model.geometric[0].mean);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end(),
                         [cell](double a, double b) { return b - a < 0.5 * cell; }),
             cuts.end());
  const double base = segment.base_height_m;
  std::vector<double> heights;
  for (int c : segment.cells) {
    heights.push_back(cs.context.HeightOf(cs.octree.cell(c).mean_C.cast<double>()) - base);
  }
  std::vector<CutTrial> trials;
  const double top = heights.empty() ? 0.0 : *std::max_element(heights.begin(), heights.end());
  for (double height : cuts) {
    // What stands on the lower part is a whole object, its top in view: not a thin slab.
    if (top - height < params.split_min_upper_part_height_m) continue;
    std::vector<int> lower, upper;
    for (std::size_t i = 0; i < heights.size(); ++i) {
      (heights[i] < height ? lower : upper).push_back(segment.cells[i]);
    }
    // The upper part stands on the lower and hides its top.
    if (auto trial = screen.Trial(std::move(lower), base, params.split_lower_top_hidden,
                                  std::move(upper), base + height, segment.carries_object)) {
      trials.push_back(std::move(*trial));
    }
  }
  return BestScreened(std::move(trials), params);
}

// Side cuts: upright planes across the long axis of the segment's footprint (two objects side
// by side), split_side_step_m apart; both parts stand where the segment stands.
std::vector<CutTrial> SideCuts(const ContextSegments& cs, const ObjectSegment& segment,
                               const CutScreen& screen, const RecognizerParams& params) {
  const std::size_t n = segment.cells.size();
  if (n < 2) return {};
  std::vector<Eigen::Vector2d> xy;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int c : segment.cells) {
    xy.push_back(cs.context.ToPlaneFrame(cs.octree.cell(c).mean_C.cast<double>()).head<2>());
    mean += xy.back();
  }
  mean /= static_cast<double>(n);
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : xy) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
  const Eigen::Vector2d axis = solver.eigenvectors().col(1);  // the largest eigenvalue's
  std::vector<double> along(n);
  for (std::size_t i = 0; i < n; ++i) along[i] = axis.dot(xy[i] - mean);
  const auto [lo, hi] = std::minmax_element(along.begin(), along.end());
  const double step = params.split_side_step_m;
  std::vector<CutTrial> trials;
  for (double at = *lo + step; at < *hi; at += step) {
    std::vector<int> first, second;
    for (std::size_t i = 0; i < n; ++i) {
      (along[i] < at ? first : second).push_back(segment.cells[i]);
    }
    if (auto trial = screen.Trial(std::move(first), segment.base_height_m, segment.carries_object,
                                  std::move(second), segment.base_height_m, segment.carries_object,
                                  params.split_min_side_shape_evidence)) {
      trial->side = true;
      trials.push_back(std::move(*trial));
    }
  }
  return BestScreened(std::move(trials), params);
}

}  // namespace

void Recognizer::CutUnexplainedSegments(const OrganizedCloud& cloud, const CameraIntrinsics& K,
                                        const FrameEnvironment& environment, ContextSegments* cs,
                                        std::vector<RecognizedObject>* objects) const {
  const CutScreen screen(*cs, *models_, params_);
  for (bool cut = true; cut;) {
    cut = false;
    std::vector<ObjectSegment>& segments = cs->segments;
    for (std::size_t s = 0; s < segments.size() && !cut; ++s) {
      const double whole = BestEvidence((*objects)[s]);
      if (!(whole < params_.split_max_whole_evidence)) continue;
      // Every cut screened by the parts' shapes alone (cheap); the best few of each kind
      // analysed in full.
      std::vector<CutTrial> trials;
      if (params_.split_stacked_objects) {
        trials = StackCuts(*cs, segments[s], *models_, screen, params_);
      }
      if (params_.split_touching_objects) {
        for (CutTrial& trial : SideCuts(*cs, segments[s], screen, params_)) {
          trials.push_back(std::move(trial));
        }
      }
      double best = -std::numeric_limits<double>::infinity();
      std::vector<ObjectSegment> best_segments;
      // A screened part (cells, base and what it carries) with its pixels gathered.
      const auto whole_part = [&](ObjectSegment part, int id) {
        ObjectSegment whole = SegmentOfCells(cs->octree, cloud, std::move(part.cells));
        whole.id = id;
        whole.base_height_m = part.base_height_m;
        whole.carries_object = part.carries_object;
        return whole;
      };
      for (CutTrial& trial : trials) {
        const double part_floor = trial.side ? params_.split_min_side_part_evidence
                                             : params_.split_min_part_evidence;
        // The parts in the list in place of the whole: the first at s, the second last.
        std::vector<ObjectSegment> parts = segments;
        parts[s] = whole_part(std::move(trial.first), segments[s].id);
        parts.push_back(whole_part(std::move(trial.second), static_cast<int>(segments.size()) + 1));
        // The weaker part decides: the first is analysed first, the second only if it passes.
        const auto passes = [&](double evidence) {
          return evidence >= part_floor &&
                 evidence >= whole + params_.split_evidence_gain && evidence > best;
        };
        const double first =
            BestEvidence(Analyse(cloud, K, environment, *cs, parts, static_cast<int>(s)));
        if (!passes(first)) continue;
        const double second = BestEvidence(
            Analyse(cloud, K, environment, *cs, parts, static_cast<int>(parts.size()) - 1));
        if (!passes(second)) continue;
        best = std::min(first, second);
        best_segments = std::move(parts);
      }
      if (best_segments.empty()) continue;
      // Accepted: renumber by decreasing point count and analyse the context's segments again
      // (occluder ids changed).
      NumberByPointCount(&best_segments);
      segments = std::move(best_segments);
      objects->clear();
      for (std::size_t k = 0; k < segments.size(); ++k) {
        objects->push_back(Analyse(cloud, K, environment, *cs, segments,
                                   static_cast<int>(k)));
      }
      cut = true;
    }
  }
}

RecognizedObject Recognizer::AnalyseJoined(const OrganizedCloud& cloud, const CameraIntrinsics& K,
                                           const RecognitionResult& result,
                                           const std::vector<int>& ids) const {
  if (ids.empty()) throw InputError("AnalyseJoined: no object ids given");
  int context = -1;
  std::set<int> parts;  // segment indices in the context
  for (int id : ids) {
    if (id < 1 || id > static_cast<int>(result.objects.size())) {
      throw InputError("AnalyseJoined: object id " + std::to_string(id) + " is not in the result");
    }
    const RecognizedObject& object = result.objects[id - 1];
    if (context >= 0 && object.context_index != context) {
      throw InputError("AnalyseJoined: objects of different contexts cannot be one object");
    }
    context = object.context_index;
    parts.insert(object.segment_index);
  }
  const ContextSegments& cs = result.front_end[context];
  const std::vector<ObjectSegment> segments = WithPartsJoined(cs.segments, parts);
  RecognizedObject object = Analyse(cloud, K, result.environment, cs, segments,
                                    static_cast<int>(segments.size()) - 1);
  object.id = *std::min_element(ids.begin(), ids.end());
  object.context_index = context;
  object.segment_index = *parts.begin();
  return object;
}

RecognitionResult Recognizer::Recognize(const OrganizedCloud& input,
                                        const std::optional<RigidTransform>& X_WC,
                                        const std::optional<CameraIntrinsics>& intrinsics) const {
  // Readings no sensor gives are no reading (copied only where there are any).
  std::optional<OrganizedCloud> cleaned;
  const OrganizedCloud& cloud = PlausibleCloud(input, &cleaned);
  RecognitionResult result;
  result.timings = {{"contexts", 0.0},  {"octree", 0.0}, {"segmentation", 0.0},
                    {"occlusion", 0.0}, {"features", 0.0}, {"fusion", 0.0},
                    {"observation", 0.0}};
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
        SegmentOctree(octree, cloud, K, params_.front_end.segmentation, params_.front_end.sensor);
    result.timings[kSegmentation].ms += MsSince(start);
    result.front_end.push_back({std::move(context), std::move(octree), std::move(segments)});
  }

  // Each segment's occlusion boundary cells, features and posteriors; then parts of one object
  // joined (their time counts as fusion).
  std::vector<std::vector<RecognizedObject>> analysed(result.front_end.size());
  AnalysisMs analysis_ms;
  start = Clock::now();
  result.environment = MeasureFrameEnvironment(cloud, params_.front_end.sensor, params_.adaptive);
  analysis_ms.features += MsSince(start);
  for (std::size_t c = 0; c < result.front_end.size(); ++c) {
    const ContextSegments& cs = result.front_end[c];
    for (std::size_t s = 0; s < cs.segments.size(); ++s) {
      analysed[c].push_back(
          Analyse(cloud, K, result.environment, cs, cs.segments, static_cast<int>(s), &analysis_ms));
    }
    if (models_) {
      start = Clock::now();
      if (params_.merge_parts_of_one_object) {
        MergePartsOfOneObject(cloud, K, result.environment, &result.front_end[c], &analysed[c]);
      }
      if (params_.split_stacked_objects || params_.split_touching_objects) {
        CutUnexplainedSegments(cloud, K, result.environment, &result.front_end[c], &analysed[c]);
      }
      result.timings[kFusion].ms += MsSince(start);
    }
  }
  result.timings[kOcclusion].ms += analysis_ms.occlusion;
  result.timings[kFeatures].ms += analysis_ms.features;
  result.timings[kFusion].ms += analysis_ms.fusion;
  std::vector<std::vector<SegmentOcclusion>> occlusion(result.front_end.size());
  int id = 0;
  for (std::size_t c = 0; c < result.front_end.size(); ++c) {
    for (RecognizedObject& object : analysed[c]) {
      object.id = ++id;
      object.context_index = static_cast<int>(c);
      occlusion[c].push_back(object.occlusion);
      result.objects.push_back(std::move(object));
    }
  }

  start = Clock::now();
  result.world_known = X_WC.has_value();
  RigidTransform X = RigidTransform::Identity();
  if (X_WC) X = *X_WC;
  else if (!result.front_end.empty()) X = LevelledCameraFrame(result.front_end[0].context);
  result.observation = BuildSceneObservation(cloud, result.front_end, occlusion, X, K,
                                             result.environment.illumination);
  for (const RecognizedObject& object : result.objects) {
    if (object.best_model < 0) continue;
    ObservedObject& observed = result.observation.objects[object.id - 1];
    observed.best_match = models_->objects[object.best_model].name;
    observed.best_posterior = object.posteriors[object.best_model];
    if (target_model_ >= 0) observed.target_posterior = object.posteriors[target_model_];
  }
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
