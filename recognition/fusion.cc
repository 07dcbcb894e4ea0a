#include "recognition/fusion.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

#include "core/input_error.h"
#include "recognition/polygon.h"

namespace cogrec::recognition {
namespace {

void CheckLikelihoods(const FeatureLikelihoods& likelihoods) {
  const std::size_t n = likelihoods.objects.size();
  if (n < 2) throw InputError("FeatureLikelihoods.objects: needs at least two objects");
  for (std::size_t k = 0; k < likelihoods.per_feature.size(); ++k) {
    const std::vector<double>& row = likelihoods.per_feature[k];
    if (row.size() != n) {
      throw InputError("FeatureLikelihoods.per_feature[" + std::to_string(k) + "]: must have " +
                       std::to_string(n) + " entries, got " + std::to_string(row.size()));
    }
    for (double l : row) {
      if (!(l >= 0.0 && l <= 1.0)) {
        throw InputError("FeatureLikelihoods.per_feature[" + std::to_string(k) +
                         "]: likelihoods must be in [0, 1], got " + std::to_string(l));
      }
    }
  }
}

// The negative likelihood's factor of one feature row: the largest positive likelihood among the
// objects other than i.
double BestRival(const std::vector<double>& row, int i) {
  double rival = 0.0;
  for (std::size_t j = 0; j < row.size(); ++j) {
    if (static_cast<int>(j) != i) rival = std::max(rival, row[j]);
  }
  return rival;
}

void CheckIndex(int i, const FeatureLikelihoods& likelihoods, const char* caller) {
  if (i < 0 || i >= static_cast<int>(likelihoods.objects.size())) {
    throw InputError(std::string(caller) + ": object index " + std::to_string(i) +
                     " out of range");
  }
}

double PosteriorUnchecked(int i, const FeatureLikelihoods& likelihoods, double prior_i) {
  double pos = 1.0;
  double neg = 1.0;
  for (const std::vector<double>& row : likelihoods.per_feature) {
    pos *= row[i];
    neg *= BestRival(row, i);
  }
  const double numerator = neg * (1.0 - prior_i);
  const double denominator = pos * prior_i;
  if (denominator == 0.0) return numerator == 0.0 ? prior_i : 0.0;
  return 1.0 / (1.0 + numerator / denominator);
}

// The corners of an object's footprint in W, counter-clockwise.
std::vector<Eigen::Vector2d> Footprint(const ObservedObject& o) {
  const Eigen::Vector2d c = o.center_W.head<2>();
  const Eigen::Vector2d hx =
      0.5 * o.width_m * Eigen::Vector2d(std::cos(o.yaw_rad), std::sin(o.yaw_rad));
  const Eigen::Vector2d hy =
      0.5 * o.depth_m * Eigen::Vector2d(-std::sin(o.yaw_rad), std::cos(o.yaw_rad));
  return {c - hx - hy, c + hx - hy, c + hx + hy, c - hx + hy};
}

double VolumeM3(const ObservedObject& o) { return o.width_m * o.depth_m * o.height_m; }

// How a candidate's box stands to a track's.
struct BoxMatch {
  double iou = 0.0;
  double overlap = 0.0;       // shared volume over the smaller box's
  double track_inside = 0.0;  // shared volume over the track's box's
  double volume_ratio = 1.0;  // larger over smaller
};

BoxMatch MatchBoxes(const ObservedObject& candidate, const ObservedObject& track) {
  const double shared = BoxOverlapM3(candidate, track);
  const double vc = VolumeM3(candidate), vt = VolumeM3(track);
  return {shared / (vc + vt - shared), shared / std::min(vc, vt), shared / vt,
          std::max(vc, vt) / std::min(vc, vt)};
}

}  // namespace

double Posterior(int i, const FeatureLikelihoods& likelihoods, double prior_i) {
  CheckLikelihoods(likelihoods);
  CheckIndex(i, likelihoods, "Posterior");
  if (!(prior_i >= 0.0 && prior_i <= 1.0)) {
    throw InputError("Posterior: prior must be in [0, 1], got " + std::to_string(prior_i));
  }
  return PosteriorUnchecked(i, likelihoods, prior_i);
}

double EvidenceLogRatio(int i, const FeatureLikelihoods& likelihoods) {
  CheckLikelihoods(likelihoods);
  CheckIndex(i, likelihoods, "EvidenceLogRatio");
  double sum = 0.0;
  for (const std::vector<double>& row : likelihoods.per_feature) {
    sum += std::log(row[i]) - std::log(BestRival(row, i));
  }
  return sum;
}

std::vector<double> Posteriors(const FeatureLikelihoods& likelihoods,
                               const std::vector<double>& priors) {
  if (priors.size() != likelihoods.objects.size()) {
    throw InputError("Posteriors: " + std::to_string(priors.size()) + " priors for " +
                     std::to_string(likelihoods.objects.size()) + " objects");
  }
  std::vector<double> result(priors.size());
  for (std::size_t i = 0; i < priors.size(); ++i) {
    result[i] = Posterior(static_cast<int>(i), likelihoods, priors[i]);
  }
  return result;
}

double ScaleTowardHalf(double likelihood, double confidence) {
  if (!(confidence >= 0.0 && confidence <= 1.0)) {
    throw InputError("ScaleTowardHalf: confidence must be in [0, 1], got " +
                     std::to_string(confidence));
  }
  return 0.5 + confidence * (likelihood - 0.5);
}

double BoxOverlapM3(const ObservedObject& a, const ObservedObject& b) {
  const double top = std::min(a.center_W.z() + 0.5 * a.height_m, b.center_W.z() + 0.5 * b.height_m);
  const double bottom =
      std::max(a.center_W.z() - 0.5 * a.height_m, b.center_W.z() - 0.5 * b.height_m);
  if (top <= bottom) return 0.0;
  return (top - bottom) * PolygonArea(ClipConvex(Footprint(a), Footprint(b)));
}

bool CandidateTrackerParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(min_overlap > 0.0 && min_overlap <= 1.0)) return fail("min_overlap: must be in (0, 1]");
  if (!(max_volume_ratio >= 1.0)) return fail("max_volume_ratio: must be at least 1");
  if (!(merge_min_overlap > 0.0 && merge_min_overlap <= 1.0)) {
    return fail("merge_min_overlap: must be in (0, 1]");
  }
  if (!(min_prior >= 0.0 && min_prior < 0.5)) return fail("min_prior: must be in [0, 0.5)");
  return true;
}

CandidateTracker::CandidateTracker(std::vector<std::string> objects,
                                   const CandidateTrackerParams& params)
    : objects_(std::move(objects)), params_(params) {
  if (objects_.size() < 2) throw InputError("CandidateTracker: needs at least two objects");
  std::string error;
  if (!params.IsValid(&error)) throw InputError("CandidateTrackerParams: " + error);
}

std::vector<int> CandidateTracker::Update(const std::vector<ObservedObject>& candidates,
                                          const std::vector<FeatureLikelihoods>& likelihoods) {
  CheckInput(candidates, likelihoods);
  const std::vector<int> track_of = MatchTracks(candidates);
  std::vector<int> ids(candidates.size());
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    std::vector<double> priors;
    int t = track_of[c];
    if (t < 0) {
      TrackedCandidate& fresh = tracks_.emplace_back();
      fresh.id = static_cast<int>(tracks_.size());
      t = static_cast<int>(tracks_.size()) - 1;
      priors.assign(objects_.size(), initial_prior());
    } else {
      for (double p : tracks_[t].posteriors) {
        priors.push_back(std::clamp(p, params_.min_prior, 1.0 - params_.min_prior));
      }
    }
    TrackedCandidate& track = tracks_[t];
    track.posteriors = Posteriors(likelihoods[c], priors);
    track.object = candidates[c];
    ++track.looks;
    ids[c] = track.id;
  }
  return ids;
}

void CandidateTracker::CheckInput(const std::vector<ObservedObject>& candidates,
                                  const std::vector<FeatureLikelihoods>& likelihoods) const {
  if (candidates.size() != likelihoods.size()) {
    throw InputError("CandidateTracker::Update: " + std::to_string(candidates.size()) +
                     " candidates for " + std::to_string(likelihoods.size()) + " likelihood sets");
  }
  for (const ObservedObject& o : candidates) {
    if (!(o.width_m > 0.0 && o.depth_m > 0.0 && o.height_m > 0.0)) {
      throw InputError("CandidateTracker::Update: object " + std::to_string(o.id) +
                       ": width, depth and height must be positive metres");
    }
  }
  for (const FeatureLikelihoods& l : likelihoods) {
    if (l.objects != objects_) {
      throw InputError("CandidateTracker::Update: likelihoods name other objects than the tracker");
    }
    CheckLikelihoods(l);
  }
}

std::vector<int> CandidateTracker::MatchTracks(
    const std::vector<ObservedObject>& candidates) const {
  // (-iou, candidate, track) of the pairs alike enough, best first, and the tracks each
  // candidate holds.
  std::vector<std::tuple<double, int, int>> pairs;
  std::vector<int> holds(candidates.size(), 0);
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    for (std::size_t t = 0; t < tracks_.size(); ++t) {
      const BoxMatch m = MatchBoxes(candidates[c], tracks_[t].object);
      if (m.track_inside >= params_.merge_min_overlap) ++holds[c];
      if (m.overlap >= params_.min_overlap && m.volume_ratio <= params_.max_volume_ratio) {
        pairs.emplace_back(-m.iou, static_cast<int>(c), static_cast<int>(t));
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> track_of(candidates.size(), -1);
  std::vector<bool> track_taken(tracks_.size(), false);
  for (const auto& [negative_iou, c, t] : pairs) {
    if (holds[c] >= 2 || track_of[c] >= 0 || track_taken[t]) continue;
    track_of[c] = t;
    track_taken[t] = true;
  }
  return track_of;
}

const TrackedCandidate& CandidateTracker::track(int id) const {
  COGREC_CHECK(id >= 1 && id <= static_cast<int>(tracks_.size()),
               "CandidateTracker::track: no track " + std::to_string(id));
  return tracks_[id - 1];
}

}  // namespace cogrec::recognition
