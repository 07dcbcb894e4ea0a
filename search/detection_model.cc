#include "search/detection_model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "core/input_error.h"
#include "core/yaml_reader.h"

namespace cogrec::search {
namespace {

bool StrictlyIncreasing(const std::vector<double>& v) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (!(v[i] > v[i - 1])) return false;
  }
  return !v.empty();
}

// Lower bin and weight of the upper one for x on bins (clamped at both ends).
void Bracket(const std::vector<double>& bins, double x, int* lower, double* weight) {
  const int n = static_cast<int>(bins.size());
  if (n == 1 || x <= bins.front()) {
    *lower = 0;
    *weight = 0.0;
    return;
  }
  if (x >= bins.back()) {
    *lower = n - 2;
    *weight = 1.0;
    return;
  }
  const int upper = static_cast<int>(std::upper_bound(bins.begin(), bins.end(), x) - bins.begin());
  *lower = upper - 1;
  *weight = (x - bins[*lower]) / (bins[upper] - bins[*lower]);
}

// A list of numbers of any length under `key`.
std::vector<double> NumberList(const YAML::Node& map, const YamlReader& reader,
                               const std::string& key, const std::string& rule) {
  reader.Has(key);
  const YAML::Node node = map[key];
  if (!node) reader.Fail(key, "is required but missing");
  std::vector<double> out;
  if (!node.IsSequence() || node.size() == 0) reader.Fail(key, rule + ", got " + YamlOneLine(node));
  for (const auto& item : node) {
    double value = 0.0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, value) || !std::isfinite(value)) {
      reader.Fail(key, rule + ", got " + YamlOneLine(node));
    }
    out.push_back(value);
  }
  return out;
}

}  // namespace

DetectionModel::DetectionModel(std::vector<double> distance_bins_m,
                               std::vector<double> angle_bins_rad, std::vector<double> light_bins,
                               Interpolation interpolation, std::vector<Table> tables,
                               bool calibrated)
    : distance_m_(std::move(distance_bins_m)),
      angle_rad_(std::move(angle_bins_rad)),
      light_(std::move(light_bins)),
      interpolation_(interpolation),
      tables_(std::move(tables)),
      calibrated_(calibrated) {
  COGREC_CHECK(StrictlyIncreasing(distance_m_) && StrictlyIncreasing(angle_rad_) &&
                   StrictlyIncreasing(light_),
               "DetectionModel: bins must be strictly increasing");
  COGREC_CHECK(!tables_.empty(), "DetectionModel: no algorithm");
  for (const Table& t : tables_) {
    COGREC_CHECK(t.rate.size() == distance_m_.size() * angle_rad_.size() * light_.size(),
                 "DetectionModel: table size does not match the bins");
  }
}

DetectionModel DetectionModel::Constant(const std::string& algorithm, double rate) {
  return DetectionModel({1.0}, {0.0}, {1.0}, Interpolation::kNearest, {{algorithm, {rate}}},
                        false);
}

std::vector<std::string> DetectionModel::Algorithms() const {
  std::vector<std::string> names;
  for (const Table& t : tables_) names.push_back(t.algorithm);
  return names;
}

int DetectionModel::AlgorithmIndex(const std::string& algorithm) const {
  std::string valid;
  for (std::size_t i = 0; i < tables_.size(); ++i) {
    if (tables_[i].algorithm == algorithm) return static_cast<int>(i);
    valid += (valid.empty() ? "" : ", ") + tables_[i].algorithm;
  }
  throw InputError("recognition algorithm '" + algorithm +
                   "' has no detection table (valid: " + valid + ")");
}

double DetectionModel::Rate(int algorithm, double distance_m, double viewing_angle_rad,
                            double light) const {
  const std::vector<double>& rate = tables_[algorithm].rate;
  const int na = static_cast<int>(angle_rad_.size());
  const int nl = static_cast<int>(light_.size());
  int i[3];
  double w[3];
  Bracket(distance_m_, distance_m, &i[0], &w[0]);
  Bracket(angle_rad_, viewing_angle_rad, &i[1], &w[1]);
  Bracket(light_, light, &i[2], &w[2]);
  if (interpolation_ == Interpolation::kNearest) {
    const int id = i[0] + (w[0] >= 0.5 && distance_m_.size() > 1 ? 1 : 0);
    const int ia = i[1] + (w[1] >= 0.5 && na > 1 ? 1 : 0);
    const int il = i[2] + (w[2] >= 0.5 && nl > 1 ? 1 : 0);
    return rate[(id * na + ia) * nl + il];
  }
  const int step[3] = {distance_m_.size() > 1 ? 1 : 0, na > 1 ? 1 : 0, nl > 1 ? 1 : 0};
  double value = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    double weight = 1.0;
    int index[3];
    for (int axis = 0; axis < 3; ++axis) {
      const bool upper = (corner >> axis) & 1;
      weight *= upper ? w[axis] : 1.0 - w[axis];
      index[axis] = i[axis] + (upper ? step[axis] : 0);
    }
    if (weight > 0.0) value += weight * rate[(index[0] * na + index[1]) * nl + index[2]];
  }
  // A probability: the weights' rounding may take corners of rate 1 to 1 + 2e-16.
  return std::clamp(value, 0.0, 1.0);
}

DetectionModel LoadDetectionModel(const std::string& path) {
  const YamlReader top = YamlReader::LoadFile(path);
  const YAML::Node root = YAML::LoadFile(path);
  const std::string format = top.String("format");
  if (format != "cogrec_detection_table_v1") {
    top.Fail("format", "must be cogrec_detection_table_v1, got " + format);
  }
  const bool calibrated = top.Bool("calibrated", false);
  top.String("source", "");
  const std::string interpolation =
      top.Choice("interpolation", {"trilinear", "nearest"}, "trilinear");
  const std::vector<double> distance =
      NumberList(root, top, "distance_bins_m", "must be strictly increasing positive metres");
  std::vector<double> angle_deg =
      NumberList(root, top, "angle_bins_deg", "must be strictly increasing degrees in [0, 90]");
  const std::vector<double> light =
      NumberList(root, top, "light_bins", "must be strictly increasing numbers in [0, 1]");
  if (!StrictlyIncreasing(distance) || distance.front() < 0.0) {
    top.Fail("distance_bins_m", "must be strictly increasing positive metres, got " +
                                    YamlOneLine(root["distance_bins_m"]));
  }
  if (!StrictlyIncreasing(angle_deg) || angle_deg.front() < 0.0 || angle_deg.back() > 90.0) {
    top.Fail("angle_bins_deg", "must be strictly increasing degrees in [0, 90], got " +
                                   YamlOneLine(root["angle_bins_deg"]));
  }
  if (!StrictlyIncreasing(light) || light.front() < 0.0 || light.back() > 1.0) {
    top.Fail("light_bins", "must be strictly increasing numbers in [0, 1], got " +
                               YamlOneLine(root["light_bins"]));
  }
  const std::vector<YamlReader> algorithms = top.MapList("algorithms", true);
  if (algorithms.empty()) top.Fail("algorithms", "must list at least one algorithm");
  std::vector<DetectionModel::Table> tables;
  const YAML::Node algorithm_nodes = root["algorithms"];
  for (std::size_t a = 0; a < algorithms.size(); ++a) {
    const YamlReader& reader = algorithms[a];
    DetectionModel::Table table;
    table.algorithm = reader.String("name");
    for (const auto& other : tables) {
      if (other.algorithm == table.algorithm) reader.Fail("name", "duplicate algorithm " + table.algorithm);
    }
    reader.Has("detection_rate");
    const YAML::Node rate = algorithm_nodes[a]["detection_rate"];
    const std::string shape = "must be " + std::to_string(distance.size()) + " (distance) x " +
                              std::to_string(angle_deg.size()) + " (angle) x " +
                              std::to_string(light.size()) + " (light) numbers in [0, 1]";
    if (!rate || !rate.IsSequence() || rate.size() != distance.size()) {
      reader.Fail("detection_rate", shape);
    }
    for (std::size_t i = 0; i < distance.size(); ++i) {
      const YAML::Node row = rate[i];
      if (!row.IsSequence() || row.size() != angle_deg.size()) {
        reader.Fail("detection_rate[" + std::to_string(i) + "]", shape + ", got " + YamlOneLine(row));
      }
      for (std::size_t j = 0; j < angle_deg.size(); ++j) {
        const YAML::Node cell = row[j];
        if (!cell.IsSequence() || cell.size() != light.size()) {
          reader.Fail("detection_rate[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                      shape + ", got " + YamlOneLine(cell));
        }
        for (const auto& item : cell) {
          double value = -1.0;
          if (!item.IsScalar() || !YAML::convert<double>::decode(item, value) ||
              !(value >= 0.0 && value <= 1.0)) {
            reader.Fail("detection_rate[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                        "rates must be numbers in [0, 1], got " + YamlOneLine(cell));
          }
          table.rate.push_back(value);
        }
      }
    }
    reader.Finish();
    tables.push_back(std::move(table));
  }
  top.Finish();
  for (double& a : angle_deg) a *= M_PI / 180.0;
  return DetectionModel(distance, angle_deg, light,
                        interpolation == "nearest" ? DetectionModel::Interpolation::kNearest
                                                   : DetectionModel::Interpolation::kTrilinear,
                        std::move(tables), calibrated);
}

}  // namespace cogrec::search
