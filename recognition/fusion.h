#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/scene_observation.h"

namespace cogrec::recognition {

// Bayesian fusion of feature likelihoods (paper section 2.3, equation (1)).

// Per-feature positive likelihoods of one candidate c.
struct FeatureLikelihoods {
  // The catalogue objects o_i, in a fixed order.
  std::vector<std::string> objects;
  // per_feature[k][i] = P(M_k | c = o_i), in [0, 1]; each row has objects.size() entries.
  std::vector<std::vector<double>> per_feature;
};

// P(c = o_i | M^c) by equation (1):
//   P = 1 / (1 + neg (1 - prior_i) / (pos prior_i)),
//   pos = prod_k P(M_k | c = o_i),  neg = prod_k max_{j != i} P(M_k | c = o_j),
// the features taken as independent. When pos prior_i is 0 the result is 0 (or prior_i when neg
// (1 - prior_i) is 0 too). Throws InputError when i is out of range, fewer than two objects are
// given (the negative likelihood needs a rival), a row has the wrong length, a likelihood is
// outside [0, 1], or prior_i is outside [0, 1].
double Posterior(int i, const FeatureLikelihoods& likelihoods, double prior_i);

// The evidence of equation (1) for object i as a log ratio, log(pos / neg): the posterior is
// 1 / (1 + exp(-(evidence + logit(prior_i)))), so that two candidates with the same prior compare
// by their evidence even where both posteriors round to 1 in double. +inf when neg is 0 and pos
// is not, -inf when pos is 0 (NaN when both are). Throws as Posterior does.
double EvidenceLogRatio(int i, const FeatureLikelihoods& likelihoods);

// Posterior(i, likelihoods, priors[i]) for every object. Throws as Posterior does, or when
// priors.size() differs from the number of objects.
std::vector<double> Posteriors(const FeatureLikelihoods& likelihoods,
                               const std::vector<double>& priors);

// 0.5 + confidence (likelihood - 0.5): confidence 1 leaves a likelihood unchanged, 0 makes it
// uninformative (0.5). Used by occlusion handling and adaptive confidence (paper section 2.4).
// Throws InputError when confidence is outside [0, 1].
double ScaleTowardHalf(double likelihood, double confidence);

struct CandidateTrackerParams {
  // A candidate may be the same physical object as a tracked one when their boxes share at least
  // this much of the smaller box's volume (boxes fitted to what one view sees of an object: two
  // views from opposite sides share little of them)...
  double min_overlap = 0.2;
  // ... and the larger box's volume is at most this many times the smaller's: a fragment of an
  // object and the whole object are not the same candidate.
  double max_volume_ratio = 2.5;
  // A candidate that holds at least this share of the volume of each of two or more tracks' boxes
  // merges them (the target glued into a neighbour's segment, say).
  double merge_min_overlap = 0.5;
  // Carried priors are clamped to [min_prior, 1 - min_prior] so that no look can lock a
  // candidate's belief at 0 or 1.
  double min_prior = 1e-4;

  bool IsValid(std::string* error) const;
};

// One physical candidate followed across looks.
struct TrackedCandidate {
  int id = 0;             // 1, 2, ... in order of first sighting
  ObservedObject object;  // as its latest look saw it: the box the next look is matched against
  std::vector<double> posteriors;  // P(c = o_i | M^c) after the latest look
  int looks = 0;                   // how many looks saw it
};

// The volume two objects' boxes share [m^3] (upright boxes: footprints turned by yaw_rad, from
// center_W.z() - height_m / 2 to center_W.z() + height_m / 2).
double BoxOverlapM3(const ObservedObject& a, const ObservedObject& b);

// Carries each physical candidate's posterior over to the next look as its prior (paper section
// 2.3: "for following iterations, we carry out priori information from each previous
// iteration"). A new candidate starts from the equiprobable prior P(c = o_i) = 1 / N over the N
// catalogue objects, so that P(c != o_i) = (N - 1) / N. So does a candidate whose box does not
// match a track's (a fragment's posterior is not the whole object's prior, nor the reverse), and
// one that merges several tracks, whose evidence was about other segments than this one.
class CandidateTracker {
 public:
  // Throws InputError when fewer than two objects are given or params are invalid.
  explicit CandidateTracker(std::vector<std::string> objects,
                            const CandidateTrackerParams& params = {});

  // One look: the candidates' boxes (W, metres) and their likelihoods (objects in the tracker's
  // order). A candidate that merges tracks (merge_min_overlap) starts a new track; the others are
  // matched one to one to tracks whose boxes overlap theirs by min_overlap and are of a
  // comparable volume (max_volume_ratio), the pairs with the highest intersection over union
  // first (of a track split into several candidates, the piece most like it keeps it); the rest
  // start new tracks. Returns the track id of each candidate; the tracks' posteriors are updated. Throws
  // InputError when the sizes disagree, a box is not positive in every dimension or a likelihood
  // set names other objects.
  std::vector<int> Update(const std::vector<ObservedObject>& candidates,
                          const std::vector<FeatureLikelihoods>& likelihoods);

  const std::vector<std::string>& objects() const { return objects_; }
  const std::vector<TrackedCandidate>& tracks() const { return tracks_; }
  // The track with this id; aborts when there is none.
  const TrackedCandidate& track(int id) const;
  double initial_prior() const { return 1.0 / static_cast<double>(objects_.size()); }

 private:
  void CheckInput(const std::vector<ObservedObject>& candidates,
                  const std::vector<FeatureLikelihoods>& likelihoods) const;
  // The index into tracks_ of each candidate's match, -1 for none.
  std::vector<int> MatchTracks(const std::vector<ObservedObject>& candidates) const;

  std::vector<std::string> objects_;
  CandidateTrackerParams params_;
  std::vector<TrackedCandidate> tracks_;
};

}  // namespace cogrec::recognition
