#include "recognition/model_training.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"

namespace cogrec::recognition {
namespace {

struct BankPick {
  std::size_t sample = 0;  // training view
  int descriptor = 0;      // row of its descriptors
};

// The descriptors an object's bank keeps: `max_descriptors` picks spread evenly over all views'
// descriptors in order (all of them when there are fewer).
std::vector<BankPick> SiftBankPicks(std::span<const CandidateFeatures> samples,
                                    int max_descriptors) {
  long total = 0;
  for (const CandidateFeatures& sample : samples) total += sample.sift.count();
  const long kept = std::min<long>(total, max_descriptors);
  std::vector<BankPick> picks;
  long seen = 0;
  for (std::size_t v = 0; v < samples.size(); ++v) {
    for (int d = 0; d < samples[v].sift.count(); ++d, ++seen) {
      // Keep descriptor `seen` when it is the next of `kept` evenly spaced picks out of `total`.
      const long row = static_cast<long>(picks.size());
      if (row < kept && row * total / kept == seen) picks.push_back({v, d});
    }
  }
  return picks;
}

}  // namespace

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
  const std::vector<BankPick> picks = SiftBankPicks(samples, params.max_sift_descriptors);
  model.sift.bank.resize(static_cast<Eigen::Index>(picks.size()), 128);
  for (std::size_t r = 0; r < picks.size(); ++r) {
    model.sift.bank.row(static_cast<Eigen::Index>(r)) =
        samples[picks[r].sample].sift.descriptors.row(picks[r].descriptor);
  }
  return model;
}

void FitSiftVoteRates(std::span<const std::vector<CandidateFeatures>> samples,
                      std::span<const std::vector<int>> poses, const ModelTrainingParams& params,
                      ObjectModelSet* models) {
  const std::size_t n_objects = models->objects.size();
  COGREC_CHECK(samples.size() == n_objects && poses.size() == n_objects,
               "samples and poses for every object of the set");
  for (std::size_t i = 0; i < n_objects; ++i) {
    COGREC_CHECK(samples[i].size() == poses[i].size(), "one pose per sample");
    ObjectModel& model = models->objects[i];
    model.sift.vote_rates.clear();
    if (model.sift.bank.rows() == 0) continue;
    // The object's training descriptors, each with its view's pose, and the pose of each bank row.
    int total = 0;
    for (const CandidateFeatures& sample : samples[i]) total += sample.sift.count();
    SiftDescriptors query(total, 128);
    std::vector<int> query_poses;
    for (std::size_t v = 0; v < samples[i].size(); ++v) {
      const SiftDescriptors& d = samples[i][v].sift.descriptors;
      query.middleRows(static_cast<Eigen::Index>(query_poses.size()), d.rows()) = d;
      query_poses.insert(query_poses.end(), d.rows(), poses[i][v]);
    }
    std::vector<int> bank_poses;
    for (const BankPick& pick : SiftBankPicks(samples[i], params.max_sift_descriptors)) {
      bank_poses.push_back(poses[i][pick.sample]);
    }
    std::vector<std::vector<float>> nearest;
    for (std::size_t j = 0; j < n_objects; ++j) {
      nearest.push_back(j == i ? NearestInBank(query, model.sift.bank, query_poses, bank_poses)
                               : NearestInBank(query, models->objects[j].sift.bank));
    }
    // One pseudo-vote per outcome (Laplace's rule), so that no outcome is impossible.
    std::vector<double> counts(n_objects + 1, 1.0);
    const std::vector<int> votes = SiftVotes(*models, nearest);
    std::size_t first = 0;
    for (const CandidateFeatures& sample : samples[i]) {
      const std::size_t n = static_cast<std::size_t>(sample.sift.count());
      const std::vector<int> view_counts = SiftVoteCounts(
          std::span(votes).subspan(first, n), sample.sift.keypoints_uv, n_objects);
      for (std::size_t j = 0; j <= n_objects; ++j) counts[j] += view_counts[j];
      first += n;
    }
    double sum = 0.0;
    for (double count : counts) sum += count;
    for (double count : counts) model.sift.vote_rates.push_back(count / sum);
  }
}

}  // namespace cogrec::recognition
