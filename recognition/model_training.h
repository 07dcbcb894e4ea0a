#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "recognition/feature_models.h"

namespace cogrec::recognition {

struct ModelTrainingParams {
  // Floors on the learned sigma of each geometric number, in its own units (order of
  // GeometricFeatures::AsArray()), so that an object seen alike from every training view does
  // not get an impossibly sharp model: lengths 4 mm, about the Kinect's depth noise at 1.7 m and
  // under one 5 mm octree cell. Half the former floors (8 mm ...); chosen on views that no test
  // scores (seeds 3 and 4, 1.0 / 1.2 / 1.5 m, 7 and 9 azimuths), where 0.3, 0.4, 0.5, 0.625 and
  // 1 times the former floors gave 83, 84, 85, 82, 81 of 88 views at posterior >= 0.9.
  std::array<double, GeometricFeatures::kCount> min_geometric_sigma = {
      0.004, 0.00075, 0.025, 0.004, 0.004, 0.004, 0.004, 0.0001, 0.025};
  // Colour exemplar views kept per object (see FitObjectModel), and what a further exemplar must
  // add to the summed likelihood of the training views: half a view explained anew (set before
  // any measurement, not tuned).
  int max_colour_views = 4;
  double min_colour_view_gain = 0.5;
  // Descriptors kept in an object's SIFT bank, taken evenly over the training views.
  int max_sift_descriptors = 400;

  bool IsValid(std::string* error) const;
};

// Learns one object's likelihood models from the features measured on its training views
// (`cogrec train` renders them): a Gaussian per geometric number (sample mean, sample sigma
// floored), colour exemplars (the clusters of up to max_colour_views training views, chosen
// greedily so that every training view is explained by one of them; the first is the medoid),
// and a SIFT bank of descriptors taken evenly from every view. Deterministic.
// Throws InputError when `samples` is empty or params are invalid.
ObjectModel FitObjectModel(const std::string& name, std::span<const CandidateFeatures> samples,
                           const ModelTrainingParams& params = {});

// Measures every model's sift.vote_rates (see SiftModel): each training view's descriptors vote
// as SiftLikelihoods() makes them, against the other objects' banks and against the object's own
// bank without the rows taken from views of the same pose (the same base position under the other
// lights), so that a view never matches itself. One pseudo-vote per outcome. samples[i] and
// poses[i] are object i's training features (as given to FitObjectModel(), whose banks the set
// must hold) and each view's pose id. Deterministic.
void FitSiftVoteRates(std::span<const std::vector<CandidateFeatures>> samples,
                      std::span<const std::vector<int>> poses, const ModelTrainingParams& params,
                      ObjectModelSet* models);

}  // namespace cogrec::recognition
