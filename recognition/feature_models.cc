#include "recognition/feature_models.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "core/input_error.h"

namespace cogrec::recognition {
namespace {

using Json = nlohmann::json;

constexpr const char* kFormat = "cogrec_object_models";
// 3: SIFT vote rates; 2: colour exemplar views; 1: one set of colour references.
constexpr int kVersion = 3;
constexpr int kHueIndex = 0;
constexpr int kOrientationIndex = 3;

double Floored(double likelihood) { return std::clamp(likelihood, kLikelihoodFloor, 1.0); }

// a - b wrapped to [-period / 2, period / 2].
double WrappedDifference(double a, double b, double period) {
  return std::remainder(a - b, period);
}

double ClusterSquaredDistance(const ColourCluster& measured, const ColourCluster& reference,
                              const std::array<double, ColourCluster::kCount>& sigmas) {
  const std::array<double, ColourCluster::kCount> m = measured.AsArray();
  const std::array<double, ColourCluster::kCount> r = reference.AsArray();
  const bool achromatic = measured.achromatic && reference.achromatic;
  double d2 = 0.0;
  for (int k = 0; k < ColourCluster::kCount; ++k) {
    double difference = m[k] - r[k];
    if (k == kHueIndex || k == kOrientationIndex) {
      if (achromatic) continue;
      difference =
          WrappedDifference(m[k], r[k], k == kHueIndex ? 2.0 * std::numbers::pi : std::numbers::pi);
    }
    d2 += difference * difference / (sigmas[k] * sigmas[k]);
  }
  return d2;
}

// Lowe's test across objects needs a rival bank: with fewer than two, SIFT says nothing.
bool TwoBanksOrMore(const ObjectModelSet& models) {
  return std::count_if(models.objects.begin(), models.objects.end(),
                       [](const ObjectModel& o) { return o.sift.bank.rows() > 0; }) >= 2;
}

cv::Mat AsCvMat(const SiftDescriptors& descriptors) {
  // cv::Mat does not write through a const pointer; the descriptors are only read.
  return cv::Mat(static_cast<int>(descriptors.rows()), 128, CV_32F,
                 const_cast<float*>(descriptors.data()));
}

// Strict JSON reading: every error names the file and the key path.
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& where, const std::string& rule) const {
    throw InputError(path_ + ": " + where + ": " + rule);
  }
  void Keys(const Json& j, const std::string& where,
            std::initializer_list<const char*> keys) const {
    if (!j.is_object()) Fail(where, "must be a mapping");
    for (const auto& item : j.items()) {
      const std::string& key = item.key();
      if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; })) {
        Fail(where + "." + key, "unknown key");
      }
    }
    for (const char* key : keys) {
      if (!j.contains(key)) Fail(where + "." + key, "missing");
    }
  }
  double Number(const Json& j, const std::string& where) const {
    if (!j.is_number()) Fail(where, "must be a number");
    return j.get<double>();
  }
  std::vector<double> Numbers(const Json& j, const std::string& where, std::size_t size) const {
    if (!j.is_array() || j.size() != size) {
      Fail(where, "must be a list of " + std::to_string(size) + " numbers");
    }
    std::vector<double> values;
    for (std::size_t i = 0; i < size; ++i) {
      values.push_back(Number(j[i], where + "[" + std::to_string(i) + "]"));
    }
    return values;
  }

 private:
  std::string path_;
};

}  // namespace

double GaussianModel::Likelihood(double x) const {
  const double z = (x - mean) / sigma;
  return Floored(std::exp(-0.5 * z * z));
}

double ColourModel::ViewLikelihood(const std::vector<ColourCluster>& references,
                                   const std::vector<ColourCluster>& measured) const {
  double weighted = 0.0, weights = 0.0;
  for (const ColourCluster& reference : references) {
    double best = 0.0;
    for (const ColourCluster& m : measured) {
      if (m.achromatic != reference.achromatic) continue;
      best = std::max(best, std::exp(-0.5 * ClusterSquaredDistance(m, reference, sigmas)));
    }
    weighted += reference.pixel_fraction * best;
    weights += reference.pixel_fraction;
  }
  return weights > 0.0 ? weighted / weights : 0.0;
}

double ColourModel::Likelihood(const std::vector<ColourCluster>& measured) const {
  bool any = false;
  double best = 0.0;
  for (const std::vector<ColourCluster>& references : views) {
    if (references.empty()) continue;
    any = true;
    best = std::max(best, ViewLikelihood(references, measured));
  }
  if (!any || measured.empty()) return 0.5;
  return Floored(best);
}

std::vector<std::string> ObjectModelSet::names() const {
  std::vector<std::string> result;
  for (const ObjectModel& o : objects) result.push_back(o.name);
  return result;
}

const ObjectModel* ObjectModelSet::Find(const std::string& name) const {
  for (const ObjectModel& o : objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

bool ObjectModelSet::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  std::set<std::string> seen;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const ObjectModel& o = objects[i];
    const std::string where = "objects[" + std::to_string(i) + "]";
    if (o.name.empty()) return fail(where + ".name: must not be empty");
    if (!seen.insert(o.name).second) return fail(where + ".name: '" + o.name + "' repeats");
    for (int k = 0; k < GeometricFeatures::kCount; ++k) {
      if (!(o.geometric[k].sigma > 0.0)) {
        return fail(where + ".geometric." + GeometricFeatures::kNames[k] +
                    ".sigma: must be positive");
      }
    }
    for (double sigma : o.colour.sigmas) {
      if (!(sigma > 0.0)) return fail(where + ".colour.sigmas: must be positive");
    }
    if (!(o.sift.ratio > 0.0 && o.sift.ratio <= 1.0)) {
      return fail(where + ".sift.ratio: must be in (0, 1]");
    }
    const std::vector<double>& rates = o.sift.vote_rates;
    if (!rates.empty()) {
      if (rates.size() != objects.size() + 1) {
        return fail(where + ".sift.vote_rates: must hold " + std::to_string(objects.size() + 1) +
                    " numbers (one per object, then none), got " + std::to_string(rates.size()));
      }
      double sum = 0.0;
      for (double rate : rates) {
        if (!(rate > 0.0 && rate <= 1.0)) {
          return fail(where + ".sift.vote_rates: each must be in (0, 1]");
        }
        sum += rate;
      }
      if (std::abs(sum - 1.0) > 1e-6) {
        return fail(where + ".sift.vote_rates: must sum to 1, got " + std::to_string(sum));
      }
    }
  }
  return true;
}

FeatureLikelihoods Likelihoods(const ObjectModelSet& models, const CandidateFeatures& measured) {
  std::string error;
  if (!models.IsValid(&error)) throw InputError("ObjectModelSet: " + error);
  FeatureLikelihoods result;
  result.objects = models.names();
  result.per_feature.assign(kFeatureRowCount, std::vector<double>(models.objects.size()));
  const std::array<double, GeometricFeatures::kCount> geometric = measured.geometric.AsArray();
  for (std::size_t i = 0; i < models.objects.size(); ++i) {
    const ObjectModel& o = models.objects[i];
    for (int k = 0; k < GeometricFeatures::kCount; ++k) {
      result.per_feature[k][i] = o.geometric[k].Likelihood(geometric[k]);
    }
    result.per_feature[kColourFeatureRow][i] = o.colour.Likelihood(measured.colour);
  }
  result.per_feature[kSiftFeatureRow] = SiftLikelihoods(models, measured.sift);
  return result;
}

std::vector<float> NearestInBank(const SiftDescriptors& query, const SiftDescriptors& bank,
                                 std::span<const int> query_groups,
                                 std::span<const int> bank_groups) {
  std::vector<float> nearest(query.rows(), std::numeric_limits<float>::infinity());
  if (query.rows() == 0 || bank.rows() == 0) return nearest;
  COGREC_CHECK((query_groups.empty() && bank_groups.empty()) ||
                   (query_groups.size() == static_cast<std::size_t>(query.rows()) &&
                    bank_groups.size() == static_cast<std::size_t>(bank.rows())),
               "one group per query row and one per bank row, or none");
  cv::BFMatcher matcher(cv::NORM_L2);
  if (query_groups.empty()) {
    std::vector<cv::DMatch> matches;
    matcher.match(AsCvMat(query), AsCvMat(bank), matches);
    for (const cv::DMatch& m : matches) nearest[m.queryIdx] = m.distance;
    return nearest;
  }
  // The k nearest, k one more than the largest group, hold the nearest of another group.
  std::map<int, int> group_sizes;
  for (int g : bank_groups) ++group_sizes[g];
  int k = 0;
  for (const auto& [group, size] : group_sizes) k = std::max(k, size + 1);
  std::vector<std::vector<cv::DMatch>> matches;
  matcher.knnMatch(AsCvMat(query), AsCvMat(bank), matches,
                   std::min(k, static_cast<int>(bank.rows())));
  for (const std::vector<cv::DMatch>& row : matches) {
    for (const cv::DMatch& m : row) {  // nearest first
      if (bank_groups[m.trainIdx] != query_groups[m.queryIdx]) {
        nearest[m.queryIdx] = m.distance;
        break;
      }
    }
  }
  return nearest;
}

std::vector<int> SiftVotes(const ObjectModelSet& models,
                           const std::vector<std::vector<float>>& nearest) {
  const std::size_t n_objects = models.objects.size();
  const std::size_t n_measured = nearest.empty() ? 0 : nearest.front().size();
  std::vector<int> votes(n_measured, -1);
  if (!TwoBanksOrMore(models)) return votes;
  for (std::size_t d = 0; d < n_measured; ++d) {
    std::size_t best = 0;
    float d1 = std::numeric_limits<float>::infinity(), d2 = d1;
    for (std::size_t i = 0; i < n_objects; ++i) {
      if (nearest[i][d] < d1) {
        d2 = d1;
        d1 = nearest[i][d];
        best = i;
      } else if (nearest[i][d] < d2) {
        d2 = nearest[i][d];
      }
    }
    if (d1 < models.objects[best].sift.ratio * d2) votes[d] = static_cast<int>(best);
  }
  return votes;
}

std::vector<int> SiftVoteCounts(std::span<const int> votes,
                                std::span<const Eigen::Vector2f> keypoints_uv,
                                std::size_t n_objects) {
  COGREC_CHECK(votes.size() == keypoints_uv.size(), "one keypoint per vote");
  std::vector<int> counts(n_objects + 1, 0);
  // SIFT gives a keypoint with two strong orientations twice, at the same position: one image
  // structure, one vote.
  std::set<std::tuple<float, float, int>> seen;
  for (std::size_t d = 0; d < votes.size(); ++d) {
    const int outcome = votes[d] < 0 ? static_cast<int>(n_objects) : votes[d];
    if (seen.emplace(keypoints_uv[d].x(), keypoints_uv[d].y(), outcome).second) ++counts[outcome];
  }
  return counts;
}

std::vector<double> SiftLikelihoods(const ObjectModelSet& models, const SiftFeatures& measured) {
  const std::size_t n_objects = models.objects.size();
  std::vector<double> result(n_objects, 0.5);
  if (measured.descriptors.rows() == 0 || !TwoBanksOrMore(models)) return result;
  std::vector<std::vector<float>> nearest;
  for (const ObjectModel& o : models.objects) {
    nearest.push_back(NearestInBank(measured.descriptors, o.sift.bank));
  }
  // counts[j]: votes for object j; counts[n_objects]: for none.
  const std::vector<int> counts =
      SiftVoteCounts(SiftVotes(models, nearest), measured.keypoints_uv, n_objects);

  // Which objects the voting descriptors vote for, under the rates given that a descriptor votes;
  // whether a descriptor votes at all, weighed by kSiftVoteOrNoneWeight: how many find a match
  // depends on the view (range, blur, light) as much as on the object.
  int voting = 0;
  for (std::size_t j = 0; j < n_objects; ++j) voting += counts[j];
  std::vector<double> log_likelihood(n_objects, 0.0);
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n_objects; ++i) {
    const std::vector<double>& rates = models.objects[i].sift.vote_rates;
    if (rates.empty()) continue;
    const double log_voting = std::log(1.0 - rates[n_objects]);
    for (std::size_t j = 0; j < n_objects; ++j) {
      if (counts[j] > 0) log_likelihood[i] += counts[j] * (std::log(rates[j]) - log_voting);
    }
    log_likelihood[i] += kSiftVoteOrNoneWeight * (voting * log_voting +
                                                  counts[n_objects] * std::log(rates[n_objects]));
    best = std::max(best, log_likelihood[i]);
  }
  for (std::size_t i = 0; i < n_objects; ++i) {
    if (models.objects[i].sift.vote_rates.empty()) continue;
    result[i] = Floored(std::exp(log_likelihood[i] - best));
  }
  return result;
}

void WriteObjectModels(const ObjectModelSet& models, const std::string& path) {
  std::string error;
  if (!models.IsValid(&error)) throw InputError(path + ": " + error);
  Json objects = Json::array();
  for (const ObjectModel& o : models.objects) {
    Json geometric = Json::object();
    for (int k = 0; k < GeometricFeatures::kCount; ++k) {
      geometric[GeometricFeatures::kNames[k]] = {{"mean", o.geometric[k].mean},
                                                 {"sigma", o.geometric[k].sigma}};
    }
    Json views = Json::array();
    for (const std::vector<ColourCluster>& references : o.colour.views) {
      Json clusters = Json::array();
      for (const ColourCluster& c : references) {
        const std::array<double, ColourCluster::kCount> values = c.AsArray();
        clusters.push_back({{"values", values}, {"achromatic", c.achromatic}});
      }
      views.push_back(clusters);
    }
    Json descriptors = Json::array();
    for (Eigen::Index r = 0; r < o.sift.bank.rows(); ++r) {
      descriptors.push_back(
          std::vector<float>(o.sift.bank.row(r).data(), o.sift.bank.row(r).data() + 128));
    }
    objects.push_back({{"name", o.name},
                       {"geometric", geometric},
                       {"colour", {{"sigmas", o.colour.sigmas}, {"views", views}}},
                       {"sift",
                        {{"ratio", o.sift.ratio},
                         {"vote_rates", o.sift.vote_rates},
                         {"descriptors", descriptors}}}});
  }
  const Json root = {{"format", kFormat}, {"version", kVersion}, {"objects", objects}};
  std::ofstream out(path);
  out << root.dump(1) << '\n';
  if (!out) throw InputError(path + ": cannot be written");
}

ObjectModelSet ReadObjectModels(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read");
  Json root;
  try {
    root = Json::parse(in);
  } catch (const Json::parse_error& e) {
    throw InputError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  const Reader reader(path);
  reader.Keys(root, "(root)", {"format", "version", "objects"});
  if (root["format"] != kFormat) reader.Fail("format", std::string("must be '") + kFormat + "'");
  if (root["version"] != kVersion) {
    reader.Fail("version", "must be " + std::to_string(kVersion) +
                               " (an older cogrec wrote it: retrain with `cogrec train`)");
  }
  if (!root["objects"].is_array()) reader.Fail("objects", "must be a list");

  ObjectModelSet models;
  for (std::size_t i = 0; i < root["objects"].size(); ++i) {
    const Json& j = root["objects"][i];
    const std::string where = "objects[" + std::to_string(i) + "]";
    reader.Keys(j, where, {"name", "geometric", "colour", "sift"});
    ObjectModel& o = models.objects.emplace_back();
    if (!j["name"].is_string()) reader.Fail(where + ".name", "must be a string");
    o.name = j["name"].get<std::string>();

    const Json& geometric = j["geometric"];
    if (!geometric.is_object()) reader.Fail(where + ".geometric", "must be a mapping");
    if (geometric.size() != GeometricFeatures::kCount) {
      reader.Fail(where + ".geometric",
                  "must hold the " + std::to_string(GeometricFeatures::kCount) + " features");
    }
    for (int k = 0; k < GeometricFeatures::kCount; ++k) {
      const std::string name = GeometricFeatures::kNames[k];
      const std::string at = where + ".geometric." + name;
      if (!geometric.contains(name)) reader.Fail(at, "missing");
      reader.Keys(geometric[name], at, {"mean", "sigma"});
      o.geometric[k].mean = reader.Number(geometric[name]["mean"], at + ".mean");
      o.geometric[k].sigma = reader.Number(geometric[name]["sigma"], at + ".sigma");
    }

    const Json& colour = j["colour"];
    reader.Keys(colour, where + ".colour", {"sigmas", "views"});
    const std::vector<double> sigmas =
        reader.Numbers(colour["sigmas"], where + ".colour.sigmas", ColourCluster::kCount);
    std::copy(sigmas.begin(), sigmas.end(), o.colour.sigmas.begin());
    if (!colour["views"].is_array()) reader.Fail(where + ".colour.views", "must be a list");
    for (std::size_t v = 0; v < colour["views"].size(); ++v) {
      const std::string view_at = where + ".colour.views[" + std::to_string(v) + "]";
      const Json& clusters = colour["views"][v];
      if (!clusters.is_array()) reader.Fail(view_at, "must be a list of clusters");
      std::vector<ColourCluster>& references = o.colour.views.emplace_back();
      for (std::size_t c = 0; c < clusters.size(); ++c) {
        const std::string at = view_at + "[" + std::to_string(c) + "]";
        const Json& cluster = clusters[c];
        reader.Keys(cluster, at, {"values", "achromatic"});
        const std::vector<double> values =
            reader.Numbers(cluster["values"], at + ".values", ColourCluster::kCount);
        if (!cluster["achromatic"].is_boolean()) reader.Fail(at + ".achromatic", "must be a boolean");
        ColourCluster& r = references.emplace_back();
        r.mean_hue_rad = values[0], r.mean_saturation = values[1], r.scale = values[2];
        r.orientation_rad = values[3], r.photometric_ratio = values[4];
        r.pixel_fraction = values[5], r.scattering_index = values[6];
        r.achromatic = cluster["achromatic"].get<bool>();
      }
    }

    const Json& sift = j["sift"];
    reader.Keys(sift, where + ".sift", {"ratio", "vote_rates", "descriptors"});
    o.sift.ratio = reader.Number(sift["ratio"], where + ".sift.ratio");
    if (!sift["vote_rates"].is_array()) {
      reader.Fail(where + ".sift.vote_rates", "must be a list of numbers");
    }
    o.sift.vote_rates = reader.Numbers(sift["vote_rates"], where + ".sift.vote_rates",
                                       sift["vote_rates"].size());
    const Json& descriptors = sift["descriptors"];
    if (!descriptors.is_array()) reader.Fail(where + ".sift.descriptors", "must be a list");
    o.sift.bank.resize(static_cast<Eigen::Index>(descriptors.size()), 128);
    for (std::size_t r = 0; r < descriptors.size(); ++r) {
      const std::vector<double> row = reader.Numbers(
          descriptors[r], where + ".sift.descriptors[" + std::to_string(r) + "]", 128);
      for (int c = 0; c < 128; ++c) {
        o.sift.bank(static_cast<Eigen::Index>(r), c) = static_cast<float>(row[c]);
      }
    }
  }
  std::string error;
  if (!models.IsValid(&error)) throw InputError(path + ": " + error);
  return models;
}

}  // namespace cogrec::recognition
