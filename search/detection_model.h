#pragma once

#include <string>
#include <vector>

namespace cogrec::search {

// d(c, s) for a cell in view and not occluded (paper section 3.2): the detection rate of a
// recognition algorithm as a table over distance to the camera [m], viewing angle (line of sight
// below the horizontal) [rad] and illumination (0 dark .. 1 well lit), looked up trilinearly or at
// the nearest bin centre. Queries outside the bins clamp to the outermost ones.
// File format: docs/search.md, "Detection table"; the shipped table is
// search/detection_model_provisional.yaml.
class DetectionModel {
 public:
  enum class Interpolation { kTrilinear, kNearest };

  struct Table {
    std::string algorithm;
    // rate[(i_distance * angles + i_angle) * lights + i_light], each in [0, 1].
    std::vector<double> rate;
  };

  DetectionModel() = default;
  // Aborts when the bins are not strictly increasing or a table has the wrong size.
  DetectionModel(std::vector<double> distance_bins_m, std::vector<double> angle_bins_rad,
                 std::vector<double> light_bins, Interpolation interpolation,
                 std::vector<Table> tables, bool calibrated);

  // A model that detects everything in view with `rate` (for tests and ablations).
  static DetectionModel Constant(const std::string& algorithm, double rate);

  bool calibrated() const { return calibrated_; }
  std::vector<std::string> Algorithms() const;
  // Index of `algorithm` for Rate(); throws InputError listing the valid names when unknown.
  int AlgorithmIndex(const std::string& algorithm) const;

  double Rate(int algorithm, double distance_m, double viewing_angle_rad, double light) const;

  const std::vector<double>& distance_bins_m() const { return distance_m_; }
  const std::vector<double>& angle_bins_rad() const { return angle_rad_; }
  const std::vector<double>& light_bins() const { return light_; }

 private:
  std::vector<double> distance_m_, angle_rad_, light_;
  Interpolation interpolation_ = Interpolation::kTrilinear;
  std::vector<Table> tables_;
  bool calibrated_ = false;
};

// Loads a detection table (YAML). Throws InputError of one line, "file: key.path: rule", for a
// missing or unreadable file, unknown keys, bins that are not strictly increasing, a rate outside
// [0, 1] or a table whose shape does not match the bins.
DetectionModel LoadDetectionModel(const std::string& path);

}  // namespace cogrec::search
