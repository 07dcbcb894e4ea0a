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
  if (max_colour_views < 1) {
    *error = "max_colour_views: must be at least 1";
    return false;
  }
  if (!(min_colour_view_gain > 0.0)) {
    *error = "min_colour_view_gain: must be positive";
    return false;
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

  // Colour: exemplar views picked greedily, each time the view that most raises the sum over
  // all training views of their best exemplar's likelihood (the first is the medoid), until
  // max_colour_views or until no view raises it by min_colour_view_gain.
  std::vector<double> covered(samples.size(), 0.0);
  for (int picked = 0; picked < params.max_colour_views; ++picked) {
    double best_gain = picked == 0 ? -1.0 : params.min_colour_view_gain;
    const CandidateFeatures* best = nullptr;
    for (const CandidateFeatures& candidate : samples) {
      if (candidate.colour.empty()) continue;
      double gain = 0.0;
      for (std::size_t v = 0; v < samples.size(); ++v) {
        if (samples[v].colour.empty()) continue;
        gain += std::max(0.0, model.colour.ViewLikelihood(candidate.colour, samples[v].colour) -
                                  covered[v]);
      }
      if (gain > best_gain) {
        best_gain = gain;
        best = &candidate;
      }
    }
    if (best == nullptr) break;
    model.colour.views.push_back(best->colour);
    for (std::size_t v = 0; v < samples.size(); ++v) {
      if (samples[v].colour.empty()) continue;
      covered[v] =
          std::max(covered[v], model.colour.ViewLikelihood(best->colour, samples[v].colour));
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
