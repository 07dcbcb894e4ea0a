#pragma once

#include <vector>

#include <Eigen/Core>

#include "search/action_space.h"
#include "search/camera_model.h"
#include "search/detection_model.h"
#include "search/occlusion.h"
#include "search/search_space.h"

namespace cogrec::search {

// d(c, s) for every cell of Ω for one camera pose (paper section 3.2): 0 outside the field of
// view or range, or when a box of `occlusion` hides the cell (none when `occlusion` is null);
// otherwise the detection model's rate at the cell's distance and viewing angle under `light`.
std::vector<double> DetectionProbabilities(const SearchSpace& space, const OcclusionMap* occlusion,
                                           const DetectionModel& detection, int algorithm,
                                           double light, const CameraModel& camera,
                                           const RigidTransform& X_WC);

// u(s) = sum p(c) d(c, s), cell by cell: the reference for UtilityEvaluator.
double UtilityReference(const SearchSpace& space, const OcclusionMap* occlusion,
                        const DetectionModel& detection, int algorithm, double light,
                        const CameraModel& camera, const RigidTransform& X_WC);

// Fast u(s) for every head configuration of a standing cell. Per column of Ω it finds, for each
// head configuration, the interval of cell heights inside the field of view and range and above
// the column's occlusion clear height, and sums p(c) d(c) over it with prefix sums, d taken
// linear in height between the column's bottom and top cells. Occlusion, range and d use the
// standing cell's optical centre at pan 0 / tilt 0; the field of view uses each configuration's
// exact optical centre. Cells above the camera within the minimum range are not counted.
class UtilityEvaluator {
 public:
  // `occlusion` null ignores occlusion (the occlusion_blind ablation). All references must
  // outlive the evaluator; it reads p at construction.
  UtilityEvaluator(const SearchSpace& space, const OcclusionMap* occlusion,
                   const DetectionModel& detection, int algorithm, double light,
                   const CameraModel& camera, const std::vector<double>& pans_rad,
                   const std::vector<double>& tilts_rad);

  int configuration_count() const { return static_cast<int>(pans_.size() * tilts_.size()); }
  double pan_rad(int configuration) const { return pans_[configuration / tilts_.size()]; }
  double tilt_rad(int configuration) const { return tilts_[configuration % tilts_.size()]; }

  // u for each configuration (pan-major) from `cell`, into utilities (resized).
  void Evaluate(const ActionSpace::Cell& cell, std::vector<double>* utilities) const;

 private:
  // The side planes of the kept configurations (those whose frustum meets Ω's bounds) that share
  // one split into lower and upper bounds on k, as arrays over the configurations so that the
  // compiler evaluates one plane for several configurations at once. A plane
  // n . (q - apex) >= 0 bounds the cell index k of a column at (x, y) by
  // k >= or <= gx x + gy y + g0 (the column's base shift added).
  struct FrustumGroup {
    int lower_planes = 0;            // planes [0, lower_planes) are lower bounds, the rest upper
    std::vector<int> configuration;  // the configurations of the group
    std::vector<double> gx[4], gy[4], g0[4];  // [plane][index in the group]
  };
  std::vector<FrustumGroup> Frusta(const ActionSpace::Cell& cell) const;
  double Lookup(double distance_m, double sin_angle) const;

  const SearchSpace& space_;
  const OcclusionMap* occlusion_;
  const CameraModel& camera_;
  std::vector<double> pans_, tilts_;
  // Per column: prefix sums of p and of k * p over the column's cells, interleaved
  // (s0[0], s1[0], s0[1], s1[1], ...; cells_per_column + 1 pairs each) so that an interval's two
  // sums come from one cache line.
  std::vector<double> sums_;
  std::vector<char> column_active_;
  // d over distance and sine of the viewing angle, nearest lookup.
  std::vector<float> d_table_;
  int d_distances_ = 0, d_sines_ = 0;
  double d_distance_step_ = 0.01, d_sine_step_ = 0.02;
};

}  // namespace cogrec::search
