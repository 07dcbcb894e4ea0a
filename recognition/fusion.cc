#include "recognition/fusion.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

#include "core/input_error.h"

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

bool CandidateTrackerParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(match_radius_m > 0.0)) return fail("match_radius_m: must be positive");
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

std::vector<int> CandidateTracker::Update(const std::vector<Eigen::Vector3d>& p_W,
                                          const std::vector<FeatureLikelihoods>& likelihoods) {
  if (p_W.size() != likelihoods.size()) {
    throw InputError("CandidateTracker::Update: " + std::to_string(p_W.size()) + " positions for " +
                     std::to_string(likelihoods.size()) + " likelihood sets");
  }
  for (const FeatureLikelihoods& l : likelihoods) {
    if (l.objects != objects_) {
      throw InputError("CandidateTracker::Update: likelihoods name other objects than the tracker");
    }
    CheckLikelihoods(l);
  }

  // Closest (candidate, track) pairs within the radius are matched first, one to one.
  std::vector<std::tuple<double, int, int>> pairs;
  for (std::size_t c = 0; c < p_W.size(); ++c) {
    for (std::size_t t = 0; t < tracks_.size(); ++t) {
      const double d = (p_W[c] - tracks_[t].p_W).norm();
      if (d <= params_.match_radius_m) {
        pairs.emplace_back(d, static_cast<int>(c), static_cast<int>(t));
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> track_of(p_W.size(), -1);
  std::vector<bool> track_taken(tracks_.size(), false);
  for (const auto& [d, c, t] : pairs) {
    if (track_of[c] >= 0 || track_taken[t]) continue;
    track_of[c] = t;
    track_taken[t] = true;
  }

  std::vector<int> ids(p_W.size());
  for (std::size_t c = 0; c < p_W.size(); ++c) {
    std::vector<double> priors;
    if (track_of[c] < 0) {
      TrackedCandidate& fresh = tracks_.emplace_back();
      fresh.id = static_cast<int>(tracks_.size());
      track_of[c] = static_cast<int>(tracks_.size()) - 1;
      priors.assign(objects_.size(), initial_prior());
    } else {
      for (double p : tracks_[track_of[c]].posteriors) {
        priors.push_back(std::clamp(p, params_.min_prior, 1.0 - params_.min_prior));
      }
    }
    TrackedCandidate& track = tracks_[track_of[c]];
    track.posteriors = Posteriors(likelihoods[c], priors);
    track.p_W = (track.p_W * track.looks + p_W[c]) / (track.looks + 1.0);
    ++track.looks;
    ids[c] = track.id;
  }
  return ids;
}

const TrackedCandidate& CandidateTracker::track(int id) const {
  COGREC_CHECK(id >= 1 && id <= static_cast<int>(tracks_.size()),
               "CandidateTracker::track: no track " + std::to_string(id));
  return tracks_[id - 1];
}

}  // namespace cogrec::recognition
