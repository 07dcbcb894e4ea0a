#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "search/search_world.h"

namespace cogrec::search {

struct SearchSpaceParams {
  double cell_size_m = 0.02;  // edge of the cubic cells [m/cell]
  double height_m = 0.4;      // Ω extends this far above each context [m]
};

// Ω (paper section 3.1): the region above the contexts the target is found on, tessellated into
// cubic cells, each holding p(c). Cells are stored column by column: a column is one (x, y) of a
// context with `cells_per_column()` cells stacked from the context's top upwards, so cell
// `column * cells_per_column() + k` is the k-th cell of `column` (centre height
// column_base_z(column) + (k + 0.5) * cell_size).
class SearchSpace {
 public:
  struct Column {
    Eigen::Vector2d xy_W = Eigen::Vector2d::Zero();  // centre
    double base_z_m = 0.0;                           // the context's top
    int table_id = 0;
  };

  SearchSpace() = default;

  // Ω for `target` in `world`, p from the contexts' extents and the target's context weights
  // (uniform within a context). Empty when no context is in the world or no cell fits (the caller
  // turns that into a status). Throws InputError for a non-positive cell size or height or a
  // negative weight.
  static SearchSpace Build(const SearchWorld& world, const TargetPrior& target,
                           const SearchSpaceParams& params);

  bool empty() const { return columns_.empty(); }
  int cell_count() const { return static_cast<int>(p_.size()); }
  int column_count() const { return static_cast<int>(columns_.size()); }
  int cells_per_column() const { return cells_per_column_; }
  double cell_size_m() const { return cell_size_m_; }
  const std::vector<Column>& columns() const { return columns_; }

  Eigen::Vector3d CellCenter(int cell) const;
  // The cell containing p_W, or -1.
  int CellAt(const Eigen::Vector3d& p_W) const;

  const std::vector<double>& p() const { return p_; }
  double p(int cell) const { return p_[cell]; }
  // The belief from the looks alone, before the registry's "not the target" factors f(c) in
  // (0, 1]: p(c) = look_p(c) f(c) / sum. Kept apart so that a box registered again differently
  // gives its cells their probability back (belief_update.h). Not normalised.
  const std::vector<double>& look_p() const { return look_p_; }
  // Sets p, which must have cell_count() entries, be non-negative and sum to 1, and look_p =
  // p / factor, each factor in (0, 1] (aborts otherwise).
  void SetP(std::vector<double> p, const std::vector<double>& factor);
  // The most probable cell.
  int MostLikelyCell() const;
  // Axis-aligned bounds of all cells [m].
  const Eigen::Vector3d& min_W() const { return min_W_; }
  const Eigen::Vector3d& max_W() const { return max_W_; }
  Eigen::Vector3d Center() const { return 0.5 * (min_W_ + max_W_); }

 private:
  double cell_size_m_ = 0.02;
  int cells_per_column_ = 0;
  std::vector<Column> columns_;
  std::vector<double> p_;
  std::vector<double> look_p_;
  Eigen::Vector3d min_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_W_ = Eigen::Vector3d::Zero();
  // Column lookup per table: grid origin, counts, and column index or -1.
  struct TableGrid {
    int table_id = 0;
    Eigen::Vector2d origin_xy_W = Eigen::Vector2d::Zero();
    int nx = 0, ny = 0;
    double base_z_m = 0.0;
    std::vector<int> column_of;
  };
  std::vector<TableGrid> grids_;
};

}  // namespace cogrec::search
