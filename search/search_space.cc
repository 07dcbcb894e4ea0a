#include "search/search_space.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/input_error.h"

namespace cogrec::search {

SearchSpace SearchSpace::Build(const SearchWorld& world, const TargetPrior& target,
                               const SearchSpaceParams& params) {
  if (!(params.cell_size_m > 0.0)) {
    throw InputError("search_space.cell_size_m: must be a positive number of metres");
  }
  if (!(params.height_m > 0.0)) {
    throw InputError("search_space.height_m: must be a positive number of metres");
  }
  SearchSpace space;
  space.cell_size_m_ = params.cell_size_m;
  space.cells_per_column_ = std::max(1, static_cast<int>(std::floor(
                                            params.height_m / params.cell_size_m + 1e-9)));
  const double h = params.cell_size_m;
  std::vector<double> column_weight;
  for (const ContextPrior& context : target.contexts) {
    if (context.weight < 0.0) {
      throw InputError("target " + target.name + ": context weight must be zero or positive");
    }
    const TableLayout* table = world.FindTable(context.table_id);
    if (table == nullptr || context.weight == 0.0) continue;
    const Box3d box = table->AsBox();
    // The table's footprint bounds in W, tessellated on a grid aligned with W.
    const double c = std::abs(std::cos(table->yaw_rad)), s = std::abs(std::sin(table->yaw_rad));
    const Eigen::Vector2d half(0.5 * (c * table->size_xy_m.x() + s * table->size_xy_m.y()),
                               0.5 * (s * table->size_xy_m.x() + c * table->size_xy_m.y()));
    TableGrid grid;
    grid.table_id = table->id;
    grid.origin_xy_W = table->center_xy_W - half;
    grid.nx = static_cast<int>(std::floor(2.0 * half.x() / h + 1e-9));
    grid.ny = static_cast<int>(std::floor(2.0 * half.y() / h + 1e-9));
    grid.base_z_m = table->top_height_m;
    grid.column_of.assign(static_cast<std::size_t>(std::max(0, grid.nx * grid.ny)), -1);
    const int first_column = static_cast<int>(space.columns_.size());
    for (int iy = 0; iy < grid.ny; ++iy) {
      for (int ix = 0; ix < grid.nx; ++ix) {
        const Eigen::Vector2d xy = grid.origin_xy_W + Eigen::Vector2d((ix + 0.5) * h, (iy + 0.5) * h);
        if (!box.FootprintContains(xy)) continue;
        grid.column_of[iy * grid.nx + ix] = static_cast<int>(space.columns_.size());
        space.columns_.push_back({xy, table->top_height_m, table->id});
      }
    }
    const int added = static_cast<int>(space.columns_.size()) - first_column;
    for (int i = 0; i < added; ++i) column_weight.push_back(context.weight / added);
    space.grids_.push_back(std::move(grid));
  }
  if (space.columns_.empty()) return space;
  const int nz = space.cells_per_column_;
  space.p_.assign(space.columns_.size() * nz, 0.0);
  double total = 0.0;
  for (double w : column_weight) total += w;
  space.min_W_ = Eigen::Vector3d::Constant(1e9);
  space.max_W_ = Eigen::Vector3d::Constant(-1e9);
  for (std::size_t j = 0; j < space.columns_.size(); ++j) {
    for (int k = 0; k < nz; ++k) space.p_[j * nz + k] = column_weight[j] / (total * nz);
    const Column& col = space.columns_[j];
    const Eigen::Vector3d lo(col.xy_W.x() - 0.5 * h, col.xy_W.y() - 0.5 * h, col.base_z_m);
    const Eigen::Vector3d hi(col.xy_W.x() + 0.5 * h, col.xy_W.y() + 0.5 * h,
                             col.base_z_m + nz * h);
    space.min_W_ = space.min_W_.cwiseMin(lo);
    space.max_W_ = space.max_W_.cwiseMax(hi);
  }
  space.look_p_ = space.p_;
  return space;
}

Eigen::Vector3d SearchSpace::CellCenter(int cell) const {
  const Column& col = columns_[cell / cells_per_column_];
  const int k = cell % cells_per_column_;
  return {col.xy_W.x(), col.xy_W.y(), col.base_z_m + (k + 0.5) * cell_size_m_};
}

int SearchSpace::CellAt(const Eigen::Vector3d& p_W) const {
  for (const TableGrid& grid : grids_) {
    const int ix = static_cast<int>(std::floor((p_W.x() - grid.origin_xy_W.x()) / cell_size_m_));
    const int iy = static_cast<int>(std::floor((p_W.y() - grid.origin_xy_W.y()) / cell_size_m_));
    const int k = static_cast<int>(std::floor((p_W.z() - grid.base_z_m) / cell_size_m_));
    if (ix < 0 || iy < 0 || ix >= grid.nx || iy >= grid.ny || k < 0 || k >= cells_per_column_) {
      continue;
    }
    const int column = grid.column_of[iy * grid.nx + ix];
    if (column >= 0) return column * cells_per_column_ + k;
  }
  return -1;
}

void SearchSpace::SetP(std::vector<double> p, const std::vector<double>& factor) {
  COGREC_CHECK(p.size() == p_.size() && factor.size() == p_.size(),
               "SearchSpace::SetP: wrong number of cells");
  double sum = 0.0;
  for (std::size_t c = 0; c < p.size(); ++c) {
    COGREC_CHECK(p[c] >= 0.0 && std::isfinite(p[c]), "SearchSpace::SetP: p must be non-negative");
    COGREC_CHECK(factor[c] > 0.0 && factor[c] <= 1.0, "SearchSpace::SetP: factor must be in (0, 1]");
    look_p_[c] = p[c] / factor[c];
    sum += p[c];
  }
  COGREC_CHECK(std::abs(sum - 1.0) < 1e-6, "SearchSpace::SetP: p must sum to 1");
  p_ = std::move(p);
}

int SearchSpace::MostLikelyCell() const {
  return static_cast<int>(std::max_element(p_.begin(), p_.end()) - p_.begin());
}

}  // namespace cogrec::search
