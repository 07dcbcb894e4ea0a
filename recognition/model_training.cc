#include "recognition/model_training.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"

namespace cogrec::recognition {

bool ModelTrainingParams::IsValid(std::string* error) const {
  for (int k = 0; k < GeometricFeatures::kCount; ++k) {
    if (!(min_geometric_sigma[k] > 0.0)) {
      *error = std::string("min_geometric_sigma.") + GeometricFeatures::kNames[k] +
               ": must be positive";
      return false;
    }
  }
  if (max_sift_descriptors < 2) {
    *error = "max_sift_descriptors: must be at least 2";
    return false;
  }
  return true;
}

ObjectModel FitObjectModel(const std::string& name, std::span<const CandidateFeatures> samples,
                           const ModelTrainingParams& params) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("model training: " + error);
  if (samples.empty()) {
    throw InputError("model training: object '" + name + "' has no training view with a segment");
  }
  ObjectModel model;
  model.name = name;

  // Geometric numbers: mean and floored sample sigma.
  const double n = static_cast<double>(samples.size());
  for (int k = 0; k < GeometricFeatures::kCount; ++k) {
    double sum = 0.0, sum2 = 0.0;
    for (const CandidateFeatures& sample : samples) {
      const double x = sample.geometric.AsArray()[k];
      sum += x;
      sum2 += x * x;
    }
    const double mean = sum / n;
    const double variance = samples.size() > 1 ? std::max(sum2 / n - mean * mean, 0.0) * n / (n - 1)
                                               : 0.0;
    model.geometric[k] = {mean, std::max(std::sqrt(variance), params.min_geometric_sigma[k])};
  }

  // Colour: the medoid view's clusters, scored by how well they explain the other views.
  double best_score = -1.0;
  for (const CandidateFeatures& candidate : samples) {
    if (candidate.colour.empty()) continue;
    ColourModel trial;
    trial.references = candidate.colour;
    double score = 0.0;
    for (const CandidateFeatures& other : samples) score += trial.Likelihood(other.colour);
    if (score > best_score) {
      best_score = score;
      model.colour.references = candidate.colour;
    }
  }

  // SIFT: every view's descriptors, thinned evenly to the bank size.
  int total = 0;
  for (const CandidateFeatures& sample : samples) total += sample.sift.count();
  const int kept = std::min(total, params.max_sift_descriptors);
  model.sift.bank.resize(kept, 128);
  int row = 0, seen = 0;
  for (const CandidateFeatures& sample : samples) {
    for (int d = 0; d < sample.sift.count(); ++d, ++seen) {
      // Keep descriptor `seen` when it is the next of `kept` evenly spaced picks out of `total`.
      if (row < kept && static_cast<long>(row) * total / kept == seen) {
        model.sift.bank.row(row++) = sample.sift.descriptors.row(d);
      }
    }
  }
  model.sift.bank.conservativeResize(row, 128);
  return model;
}

}  // namespace cogrec::recognition
