#include "search/utility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <utility>

namespace cogrec::search {
namespace {

// The edge of a tile of Ω's columns for the bounds of EvaluateBest [cells]. Small tiles bound
// tighter; large ones cost less to bound.
constexpr int kTileColumns = 8;

}  // namespace

std::vector<double> DetectionProbabilities(const SearchSpace& space, const OcclusionMap* occlusion,
                                           const DetectionModel& detection, int algorithm,
                                           double light, const CameraModel& camera,
                                           const RigidTransform& X_WC) {
  std::vector<double> d(space.cell_count(), 0.0);
  const RigidTransform X_CW = X_WC.inverse();
  const Eigen::Vector3d camera_W = X_WC.translation();
  const double tan_h = std::tan(0.5 * camera.fov_h_rad), tan_v = std::tan(0.5 * camera.fov_v_rad);
  // The occlusion of a column's cells, found together the first time one of them is in view.
  std::vector<char> hidden;
  int hidden_column = -1;
  for (int c = 0; c < space.cell_count(); ++c) {
    const Eigen::Vector3d p_W = space.CellCenter(c);
    const Eigen::Vector3d p_C = X_CW * p_W;
    if (!(p_C.z() > 0.0) || std::abs(p_C.x()) > tan_h * p_C.z() ||
        std::abs(p_C.y()) > tan_v * p_C.z()) {
      continue;
    }
    const double distance = p_C.norm();
    if (distance < camera.min_range_m || distance > camera.max_range_m) continue;
    if (occlusion != nullptr) {
      const int column = c / space.cells_per_column();
      if (column != hidden_column) {
        occlusion->HiddenCells(column, camera_W, &hidden);
        hidden_column = column;
      }
      if (hidden[c % space.cells_per_column()]) continue;
    }
    d[c] = detection.Rate(algorithm, distance, std::max(0.0, ViewingAngleRad(camera_W, p_W)),
                          light);
  }
  return d;
}

double UtilityReference(const SearchSpace& space, const OcclusionMap* occlusion,
                        const DetectionModel& detection, int algorithm, double light,
                        const CameraModel& camera, const RigidTransform& X_WC) {
  const std::vector<double> d =
      DetectionProbabilities(space, occlusion, detection, algorithm, light, camera, X_WC);
  double u = 0.0;
  for (int c = 0; c < space.cell_count(); ++c) u += space.p(c) * d[c];
  return u;
}

UtilityEvaluator::UtilityEvaluator(const SearchSpace& space, const OcclusionMap* occlusion,
                                   const DetectionModel& detection, int algorithm, double light,
                                   const CameraModel& camera, const std::vector<double>& pans_rad,
                                   const std::vector<double>& tilts_rad)
    : space_(space), occlusion_(occlusion), camera_(camera), pans_(pans_rad), tilts_(tilts_rad) {
  const int nz = space.cells_per_column();
  sums_.assign(static_cast<std::size_t>(space.column_count()) * 2 * (nz + 1), 0.0);
  column_active_.assign(space.column_count(), 0);
  for (int j = 0; j < space.column_count(); ++j) {
    double* s = &sums_[2 * j * (nz + 1)];
    for (int k = 0; k < nz; ++k) {
      const double p = space.p(j * nz + k);
      s[2 * (k + 1)] = s[2 * k] + p;
      s[2 * (k + 1) + 1] = s[2 * k + 1] + k * p;
    }
    column_active_[j] = s[2 * nz] > 0.0;
  }
  // Tiles of the active columns, world-aligned squares of kTileColumns cells.
  tile_of_.assign(space.column_count(), -1);
  const double tile_m = kTileColumns * space.cell_size_m();
  std::map<std::pair<long long, long long>, int> tile_index;
  for (int j = 0; j < space.column_count(); ++j) {
    if (!column_active_[j]) continue;
    const SearchSpace::Column& col = space.columns()[j];
    const std::pair<long long, long long> key{
        static_cast<long long>(std::floor(col.xy_W.x() / tile_m)),
        static_cast<long long>(std::floor(col.xy_W.y() / tile_m))};
    const double shift = -col.base_z_m / space.cell_size_m();
    auto [it, added] = tile_index.emplace(key, static_cast<int>(tiles_.size()));
    if (added) {
      Tile tile;
      tile.x_min = tile.x_max = col.xy_W.x();
      tile.y_min = tile.y_max = col.xy_W.y();
      tile.shift_min = tile.shift_max = shift;
      tile.mass.assign(nz + 1, 0.0);
      tiles_.push_back(std::move(tile));
    }
    Tile& tile = tiles_[it->second];
    tile_of_[j] = it->second;
    tile.x_min = std::min(tile.x_min, col.xy_W.x()), tile.x_max = std::max(tile.x_max, col.xy_W.x());
    tile.y_min = std::min(tile.y_min, col.xy_W.y()), tile.y_max = std::max(tile.y_max, col.xy_W.y());
    tile.shift_min = std::min(tile.shift_min, shift), tile.shift_max = std::max(tile.shift_max, shift);
    const double* col_sums = &sums_[2 * j * (nz + 1)];
    for (int k = 0; k <= nz; ++k) tile.mass[k] += col_sums[2 * k];
  }
  d_distances_ = static_cast<int>(std::ceil(camera.max_range_m / d_distance_step_)) + 2;
  d_sines_ = static_cast<int>(std::ceil(1.0 / d_sine_step_)) + 1;
  d_table_.resize(static_cast<std::size_t>(d_distances_) * d_sines_);
  for (int i = 0; i < d_distances_; ++i) {
    for (int j = 0; j < d_sines_; ++j) {
      d_table_[i * d_sines_ + j] = static_cast<float>(detection.Rate(
          algorithm, i * d_distance_step_, std::asin(std::min(1.0, j * d_sine_step_)), light));
    }
  }
}

double UtilityEvaluator::Lookup(double distance_m, double below_m) const {
  const int i = std::min(d_distances_ - 1, static_cast<int>(distance_m * d_per_distance_ + 0.5));
  const int j =
      std::clamp(static_cast<int>(below_m * d_per_sine_ / distance_m + 0.5), 0, d_sines_ - 1);
  return d_table_[i * d_sines_ + j];
}

namespace {

// ceil and floor without libm calls (the build targets baseline x86-64, without SSE4.1 rounding).
inline double FastCeil(double x) {
  const double t = static_cast<double>(static_cast<long long>(x));
  return t + (t < x ? 1.0 : 0.0);
}
inline double FastFloor(double x) {
  const double t = static_cast<double>(static_cast<long long>(x));
  return t - (t > x ? 1.0 : 0.0);
}

// p d summed over cells [ka, kb) of a column from its interleaved prefix sums `s` (of p and k p),
// d linear in k from d_bottom with `slope`.
inline double IntervalSum(const double* s, double d_bottom, double slope, int ka, int kb) {
  return d_bottom * (s[2 * kb] - s[2 * ka]) + slope * (s[2 * kb + 1] - s[2 * ka + 1]);
}

}  // namespace

std::vector<UtilityEvaluator::FrustumGroup> UtilityEvaluator::Frusta(
    const ActionSpace::Cell& cell) const {
  const double tan_h = std::tan(0.5 * camera_.fov_h_rad), tan_v = std::tan(0.5 * camera_.fov_v_rad);
  const Eigen::Vector3d n_C[4] = {{1.0, 0.0, tan_h}, {-1.0, 0.0, tan_h}, {0.0, 1.0, tan_v},
                                  {0.0, -1.0, tan_v}};
  const double h = space_.cell_size_m();
  // Each configuration's side planes as bounds on the cell index k of a column: the plane
  // n . (q - apex) >= 0 with q = (x, y, base + (k + 0.5) h). Configurations whose frustum misses
  // Ω's bounds are dropped. Groups are indexed by their count of lower bounds.
  const BasePose2d base{cell.xy_W.x(), cell.xy_W.y(), cell.heading_rad};
  const Eigen::Vector3d lo = space_.min_W(), hi = space_.max_W();
  // The largest |x|, |y| and |base shift| over Ω, for each plane's rounding slack.
  const double x_abs = std::max(std::abs(lo.x()), std::abs(hi.x()));
  const double y_abs = std::max(std::abs(lo.y()), std::abs(hi.y()));
  const double shift_abs = (std::abs(lo.z()) + std::abs(hi.z())) / h;
  std::vector<FrustumGroup> groups(5);
  for (int l = 0; l <= 4; ++l) groups[l].lower_planes = l;
  for (int q = 0; q < configuration_count(); ++q) {
    const RigidTransform X_WC = CameraPoseInWorld(camera_, base, pan_rad(q), tilt_rad(q));
    const Eigen::Vector3d apex = X_WC.translation();
    bool possible = true;
    Eigen::Vector3d normals[4];
    for (int i = 0; i < 4 && possible; ++i) {
      normals[i] = X_WC.linear() * n_C[i];
      // Rejected when every corner of Ω's bounds lies outside this plane.
      bool any_inside = false;
      for (int corner = 0; corner < 8 && !any_inside; ++corner) {
        const Eigen::Vector3d p((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                                (corner & 4) ? hi.z() : lo.z());
        any_inside = normals[i].dot(p - apex) >= 0.0;
      }
      possible = any_inside;
    }
    if (!possible) continue;
    double lower[4][3], upper[4][3];
    int nl = 0, nu = 0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d& n = normals[i];
      // n.x (x - ax) + n.y (y - ay) + n.z (z0 + k h - az) >= 0, z0 = 0.5 h (base added per column).
      const double b = n.z() * h;
      const double c = -n.x() * apex.x() - n.y() * apex.y() + n.z() * (0.5 * h - apex.z());
      if (std::abs(b) < 1e-12) {
        // A vertical plane holds for all k or none: a lower bound of -/+ "infinity".
        lower[nl][0] = -n.x() * 1e12, lower[nl][1] = -n.y() * 1e12, lower[nl][2] = -c * 1e12;
        ++nl;
        continue;
      }
      // The column's base adds -base / h to every bound (base_shift in Evaluate).
      double* bound = b > 0.0 ? lower[nl++] : upper[nu++];
      bound[0] = -n.x() / b, bound[1] = -n.y() / b, bound[2] = -c / b;
    }
    FrustumGroup& group = groups[nl];
    group.configuration.push_back(q);
    for (int i = 0; i < 4; ++i) {
      const double* bound = i < nl ? lower[i] : upper[i - nl];
      group.gx[i].push_back(bound[0]);
      group.gy[i].push_back(bound[1]);
      group.g0[i].push_back(bound[2]);
      group.slack[i].push_back(
          1e-12 * (std::abs(bound[0]) * x_abs + std::abs(bound[1]) * y_abs + std::abs(bound[2]) +
                   shift_abs) +
          1e-9);
    }
  }
  std::erase_if(groups, [](const FrustumGroup& g) { return g.configuration.empty(); });
  return groups;
}

void UtilityEvaluator::ViewColumns(const ActionSpace::Cell& cell, ColumnViews* views) const {
  // Emptied, with room for every column so that no push_back reallocates.
  const std::size_t n = space_.column_count();
  for (std::vector<double>* v : {&views->k_lo, &views->k_hi, &views->x, &views->y, &views->shift,
                                 &views->d_bottom, &views->slope, &views->whole}) {
    v->clear();
    v->reserve(n);
  }
  for (std::vector<int>* v : {&views->column, &views->tile, &views->whole_ka, &views->whole_kb}) {
    v->clear();
    v->reserve(n);
  }
  views->tile_k_lo.assign(tiles_.size(), std::numeric_limits<double>::infinity());
  views->tile_k_hi.assign(tiles_.size(), -std::numeric_limits<double>::infinity());
  views->tile_d_max.assign(tiles_.size(), -1.0);
  views->tile_whole.assign(tiles_.size(), 0.0);

  const int nz = space_.cells_per_column();
  const double h = space_.cell_size_m();
  const Eigen::Vector3d& c = cell.camera_W;
  const double r_min2 = camera_.min_range_m * camera_.min_range_m;
  const double r_max2 = camera_.max_range_m * camera_.max_range_m;
  const double inv_h = 1.0 / h;
  const auto& columns = space_.columns();
  for (int j = 0; j < space_.column_count(); ++j) {
    if (!column_active_[j]) continue;
    const SearchSpace::Column& col = columns[j];
    const double dx = col.xy_W.x() - c.x(), dy = col.xy_W.y() - c.y();
    const double r2 = dx * dx + dy * dy;
    if (r2 > r_max2) continue;
    const int t = tile_of_[j];
    // Cell index k has centre z = base + (k + 0.5) h; z0 is cell 0's height above the camera.
    const double z0 = col.base_z_m + 0.5 * h - c.z();
    const double zb = z0, zt = z0 + (nz - 1) * h;
    double k_lo = 0.0, k_hi = nz - 1.0;
    // The whole column within the maximum range with 1e-6 m^2 to spare gives these bounds below
    // exactly (the spare is 1e8 times their rounding); the square root is left out then.
    if (r2 + std::max(zb * zb, zt * zt) > r_max2 - 1e-6) {
      const double vertical_max = std::sqrt(r_max2 - r2);
      k_lo = std::max(0.0, (-vertical_max - z0) * inv_h);
      k_hi = std::min(nz - 1.0, (vertical_max - z0) * inv_h);
    }
    if (r2 < r_min2) k_hi = std::min(k_hi, (-std::sqrt(r_min2 - r2) - z0) * inv_h);
    // Occlusion only raises k_lo.
    if (k_lo > k_hi) continue;
    if (occlusion_ != nullptr) {
      const double clear = occlusion_->ClearHeight(j, c);
      if (clear > -std::numeric_limits<double>::infinity()) {
        if (!(clear < std::numeric_limits<double>::infinity())) continue;
        // Visible cells: centre strictly above the clear height.
        k_lo = std::max(k_lo, FastFloor((clear - c.z() - z0) * inv_h) + 1.0);
      }
    }
    if (k_lo > k_hi) continue;
    // d at the column's bottom and top cells, linear in between.
    const double db_dist = std::sqrt(r2 + zb * zb), dt_dist = std::sqrt(r2 + zt * zt);
    const double d_bottom = Lookup(db_dist, -zb);
    const double d_top = Lookup(dt_dist, -zt);
    const double slope = nz > 1 ? (d_top - d_bottom) / (nz - 1) : 0.0;
    const double* s = &sums_[2 * j * (nz + 1)];
    // Most configurations see the whole interval the range and occlusion leave: its sum once.
    const int whole_ka = static_cast<int>(FastCeil(k_lo));
    const int whole_kb = static_cast<int>(FastFloor(k_hi)) + 1;
    const double whole =
        whole_ka < whole_kb ? IntervalSum(s, d_bottom, slope, whole_ka, whole_kb) : 0.0;
    views->column.push_back(j);
    views->k_lo.push_back(k_lo);
    views->k_hi.push_back(k_hi);
    views->x.push_back(col.xy_W.x());
    views->y.push_back(col.xy_W.y());
    views->shift.push_back(-col.base_z_m * inv_h);
    views->d_bottom.push_back(d_bottom);
    views->slope.push_back(slope);
    views->whole.push_back(whole);
    views->whole_ka.push_back(whole_ka);
    views->whole_kb.push_back(whole_kb);
    views->tile.push_back(t);
    views->tile_whole[t] += whole;
    views->tile_k_lo[t] = std::min(views->tile_k_lo[t], k_lo);
    views->tile_k_hi[t] = std::max(views->tile_k_hi[t], k_hi);
    // p d over the column is at most p times the larger of d's ends.
    views->tile_d_max[t] = std::max({views->tile_d_max[t], d_bottom, d_top});
  }
}

template <int kLowerPlanes>
double UtilityEvaluator::Sum(const ColumnViews& views, const FrustumGroup& group, int f,
                             const TileCut* cuts) const {
  const int nz = space_.cells_per_column();
  double gx[4], gy[4], g0[4];
  for (int i = 0; i < 4; ++i) {
    gx[i] = group.gx[i][f], gy[i] = group.gy[i][f], g0[i] = group.g0[i][f];
  }
  double u = 0.0;
  const int n = static_cast<int>(views.column.size());
  for (int v = 0; v < n; ++v) {
    // Skipping a missed tile's columns adds nothing they would have added; a held tile's columns
    // add what the planes leave of them, their whole sums.
    const TileCut cut = cuts[views.tile[v]];
    if (cut == TileCut::kMissed) continue;
    if (cut == TileCut::kHeld) {
      u += views.whole[v];
      continue;
    }
    const double x = views.x[v], y = views.y[v], base_shift = views.shift[v];
    double lo = views.k_lo[v], hi = views.k_hi[v];
    for (int i = 0; i < kLowerPlanes; ++i) {
      lo = std::max(lo, gx[i] * x + gy[i] * y + g0[i] + base_shift);
    }
    for (int i = kLowerPlanes; i < 4; ++i) {
      hi = std::min(hi, gx[i] * x + gy[i] * y + g0[i] + base_shift);
    }
    if (lo > hi) continue;
    const double ka_real = FastCeil(lo), kb_real = FastFloor(hi);
    if (ka_real > kb_real) continue;
    const int ka = static_cast<int>(ka_real), kb = static_cast<int>(kb_real) + 1;
    if (ka == views.whole_ka[v] && kb == views.whole_kb[v]) {
      u += views.whole[v];
      continue;
    }
    u += IntervalSum(&sums_[2 * views.column[v] * (nz + 1)], views.d_bottom[v], views.slope[v],
                     ka, kb);
  }
  return u;
}

double UtilityEvaluator::Sum(const ColumnViews& views, const FrustumGroup& group, int f,
                             const TileCut* cuts) const {
  switch (group.lower_planes) {
    case 0: return Sum<0>(views, group, f, cuts);
    case 1: return Sum<1>(views, group, f, cuts);
    case 2: return Sum<2>(views, group, f, cuts);
    case 3: return Sum<3>(views, group, f, cuts);
    default: return Sum<4>(views, group, f, cuts);
  }
}

void UtilityEvaluator::TileBounds(const ColumnViews& views, const std::vector<FrustumGroup>& groups,
                                  std::vector<double>* bounds, std::vector<TileCut>* cuts) const {
  const int tiles = static_cast<int>(tiles_.size());
  bounds->assign(configuration_count(), 0.0);
  cuts->assign(static_cast<std::size_t>(configuration_count()) * tiles, TileCut::kMissed);
  for (int t = 0; t < tiles; ++t) {
    const double d_max = views.tile_d_max[t];
    if (!(d_max >= 0.0)) continue;
    const Tile& tile = tiles_[t];
    const double k_lo = views.tile_k_lo[t], k_hi = views.tile_k_hi[t];
    for (const FrustumGroup& group : groups) {
      const int n = static_cast<int>(group.configuration.size());
      for (int f = 0; f < n; ++f) {
        // Each plane's loosest value over the tile's box (a lower bound at the corner where it
        // is least, an upper bound where it is largest) and its tightest, widened by the
        // rounding slack: every seen column's interval lies within [lo, hi], and when no plane
        // binds within the tile, each column keeps its own.
        double lo = k_lo, hi = k_hi;
        bool held = true;
        for (int i = 0; i < 4; ++i) {
          const double gx = group.gx[i][f], gy = group.gy[i][f], g0 = group.g0[i][f];
          const double slack = group.slack[i][f];
          const double least = gx * (gx > 0.0 ? tile.x_min : tile.x_max) +
                               gy * (gy > 0.0 ? tile.y_min : tile.y_max) + g0;
          const double most = gx * (gx > 0.0 ? tile.x_max : tile.x_min) +
                              gy * (gy > 0.0 ? tile.y_max : tile.y_min) + g0;
          if (i < group.lower_planes) {
            lo = std::max(lo, least + tile.shift_min - slack);
            held = held && most + tile.shift_max + slack <= k_lo;
          } else {
            hi = std::min(hi, most + tile.shift_max + slack);
            held = held && least + tile.shift_min - slack >= k_hi;
          }
        }
        const int q = group.configuration[f];
        TileCut& cut = (*cuts)[static_cast<std::size_t>(q) * tiles + t];
        if (held) {
          cut = TileCut::kHeld;
          (*bounds)[q] += views.tile_whole[t];
          continue;
        }
        if (lo > hi) continue;
        // lo >= 0 and hi <= nz - 1 here (the seen columns' own intervals bound them).
        const int ka = static_cast<int>(FastCeil(lo)), kb = static_cast<int>(FastFloor(hi)) + 1;
        if (ka >= kb) continue;
        cut = TileCut::kCrossed;
        // p d over the cells in [ka, kb) of the tile's columns, and at most what they show.
        (*bounds)[q] += std::min(d_max * (tile.mass[kb] - tile.mass[ka]), views.tile_whole[t]);
      }
    }
  }
}

const UtilityEvaluator::Viewed& UtilityEvaluator::ViewAndBound(
    const ActionSpace::Cell& cell, const std::vector<FrustumGroup>& groups) const {
  // Reused from call to call (one set a thread), so that a call does not allocate them again.
  thread_local Viewed viewed;
  ViewColumns(cell, &viewed.views);
  TileBounds(viewed.views, groups, &viewed.bounds, &viewed.cuts);
  return viewed;
}

void UtilityEvaluator::Evaluate(const ActionSpace::Cell& cell,
                                std::vector<double>* utilities) const {
  utilities->assign(configuration_count(), 0.0);
  const std::vector<FrustumGroup> groups = Frusta(cell);
  if (groups.empty()) return;
  const Viewed& viewed = ViewAndBound(cell, groups);
  const std::vector<TileCut>& cuts = viewed.cuts;
  for (const FrustumGroup& group : groups) {
    for (int f = 0; f < static_cast<int>(group.configuration.size()); ++f) {
      const int q = group.configuration[f];
      (*utilities)[q] =
          Sum(viewed.views, group, f, &cuts[static_cast<std::size_t>(q) * tiles_.size()]);
    }
  }
}

UtilityEvaluator::Best UtilityEvaluator::EvaluateBest(const ActionSpace::Cell& cell,
                                                      double floor) const {
  Best best;
  const std::vector<FrustumGroup> groups = Frusta(cell);
  if (groups.empty()) {
    // Every configuration misses Ω: all u are 0, the first is Evaluate's largest.
    if (floor <= 0.0) best.configuration = 0;
    return best;
  }
  const Viewed& viewed = ViewAndBound(cell, groups);
  const ColumnViews& views = viewed.views;
  const std::vector<double>& bounds = viewed.bounds;
  const std::vector<TileCut>& cuts = viewed.cuts;
  // Where each configuration is in the groups.
  std::vector<std::pair<int, int>> where(configuration_count(), {-1, -1});
  for (int g = 0; g < static_cast<int>(groups.size()); ++g) {
    for (int f = 0; f < static_cast<int>(groups[g].configuration.size()); ++f) {
      where[groups[g].configuration[f]] = {g, f};
    }
  }
  // The bound, widened for the rounding of both sums (relative and absolute).
  auto reach = [&](int q) { return bounds[q] * (1.0 + 1e-9) + 1e-12; };
  std::vector<int> order(configuration_count());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return bounds[a] > bounds[b]; });
  double best_u = -std::numeric_limits<double>::infinity();
  for (int q : order) {
    // A configuration that cannot reach the best so far cannot tie it either.
    if (reach(q) < floor || reach(q) < best_u) break;
    // Configurations whose frustum misses Ω's bounds are in no group: u = 0.
    const double u =
        where[q].first < 0
            ? 0.0
            : Sum(views, groups[where[q].first], where[q].second,
                  &cuts[static_cast<std::size_t>(q) * tiles_.size()]);
    if (u > best_u || (u == best_u && q < best.configuration)) {
      best_u = u;
      best.configuration = q;
    }
  }
  if (best.configuration < 0 || best_u < floor) return Best{};
  best.utility = best_u;
  return best;
}

}  // namespace cogrec::search
