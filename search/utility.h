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
// EvaluateBest, which the planner uses, finds the best configuration without summing most of
// them: per tile of columns it bounds each configuration's sum from above (the tile's p over the
// loosest interval its planes leave, times its largest d, and at most what the tile shows at
// all), sums configurations in full in order of their bounds until no bound beats the best, and
// leaves a standing cell out when no bound reaches the planner's floor.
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

  // The best configuration of `cell` and its u: the first of the largest of Evaluate's values,
  // bit for bit. Configurations are summed in full only while an upper bound on their u, summed
  // over tiles of Ω's columns, can still beat the best found so far; configuration -1 when no
  // configuration's u can reach `floor` (then utility is unset). `floor` -infinity always gives
  // the best.
  struct Best {
    int configuration = -1;
    double utility = 0.0;
  };
  Best EvaluateBest(const ActionSpace::Cell& cell, double floor) const;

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
    // A bound on the rounding of gx x + gy y + g0 + shift over Ω [cells], for the tile bounds.
    std::vector<double> slack[4];
  };
  std::vector<FrustumGroup> Frusta(const ActionSpace::Cell& cell) const;
  // d at `distance_m` from the camera and `below_m` below it (the sine of the viewing angle is
  // below / distance).
  double Lookup(double distance_m, double below_m) const;

  // What a standing cell sees of each column before the head is placed (range, occlusion and d
  // along the column), for the columns it sees some of, in column order; and per tile, the
  // loosest interval, the largest d and the sum of p d over what its columns show.
  struct ColumnViews {
    std::vector<int> column, tile;
    std::vector<double> k_lo, k_hi, x, y, shift, d_bottom, slope, whole;
    std::vector<int> whole_ka, whole_kb;
    // Per tile; tile_d_max < 0: no column of the tile is seen.
    std::vector<double> tile_k_lo, tile_k_hi, tile_d_max, tile_whole;
  };
  void ViewColumns(const ActionSpace::Cell& cell, ColumnViews* views) const;
  // How a configuration's frustum meets a tile: none of its columns' cells, all they show (each
  // column adds its whole sum), or some.
  enum class TileCut : char { kMissed, kHeld, kCrossed };
  // Upper bounds on u of every configuration from the tiles, into bounds (resized, pan-major),
  // and each configuration's cut of each tile, into cuts (configuration-major).
  void TileBounds(const ColumnViews& views, const std::vector<FrustumGroup>& groups,
                  std::vector<double>* bounds, std::vector<TileCut>* cuts) const;
  // u of configuration `f` of `group` summed over the seen columns, skipping the tiles it misses
  // (`cuts` of this configuration): Evaluate's value.
  template <int kLowerPlanes>
  double Sum(const ColumnViews& views, const FrustumGroup& group, int f,
             const TileCut* cuts) const;
  double Sum(const ColumnViews& views, const FrustumGroup& group, int f,
             const TileCut* cuts) const;
  // The columns' views of `cell` and the tile bounds and cuts of `groups`, in a set of this
  // thread's that the next call overwrites.
  struct Viewed {
    ColumnViews views;
    std::vector<double> bounds;
    std::vector<TileCut> cuts;
  };
  const Viewed& ViewAndBound(const ActionSpace::Cell& cell,
                             const std::vector<FrustumGroup>& groups) const;

  // Squares of kTileColumns x kTileColumns cells of the floor plane (world-aligned) and the
  // active columns in each: their xy bounds, the range of their base shifts and the prefix sums
  // over k of p summed over the tile's columns.
  struct Tile {
    double x_min = 0, x_max = 0, y_min = 0, y_max = 0, shift_min = 0, shift_max = 0;
    std::vector<double> mass;  // cells_per_column + 1
  };
  std::vector<Tile> tiles_;
  std::vector<int> tile_of_;  // per column, -1 for inactive columns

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
  // Steps of 1 cm and 0.02; Lookup multiplies by their inverses instead of dividing (its index
  // can differ from the division's only where the product lies within rounding of a half step).
  double d_distance_step_ = 0.01, d_sine_step_ = 0.02;
  double d_per_distance_ = 100.0, d_per_sine_ = 50.0;
};

}  // namespace cogrec::search
