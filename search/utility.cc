#include "search/utility.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cogrec::search {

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

double UtilityEvaluator::Lookup(double distance_m, double sin_angle) const {
  const int i = std::min(d_distances_ - 1, static_cast<int>(distance_m / d_distance_step_ + 0.5));
  const int j = std::clamp(static_cast<int>(sin_angle / d_sine_step_ + 0.5), 0, d_sines_ - 1);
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
    }
  }
  std::erase_if(groups, [](const FrustumGroup& g) { return g.configuration.empty(); });
  return groups;
}

void UtilityEvaluator::Evaluate(const ActionSpace::Cell& cell,
                                std::vector<double>* utilities) const {
  utilities->assign(configuration_count(), 0.0);
  const std::vector<FrustumGroup> groups = Frusta(cell);
  if (groups.empty()) return;
  std::size_t largest = 0;
  for (const FrustumGroup& g : groups) largest = std::max(largest, g.configuration.size());
  // Per configuration of a group: its interval of k in the current column.
  std::vector<double> lo_k(largest), hi_k(largest);

  const int nz = space_.cells_per_column();
  const double h = space_.cell_size_m();
  const Eigen::Vector3d& c = cell.camera_W;
  const double r_min2 = camera_.min_range_m * camera_.min_range_m;
  const double r_max2 = camera_.max_range_m * camera_.max_range_m;
  const double inv_h = 1.0 / h;
  const auto& columns = space_.columns();
  double* u = utilities->data();
  for (int j = 0; j < space_.column_count(); ++j) {
    if (!column_active_[j]) continue;
    const SearchSpace::Column& col = columns[j];
    const double dx = col.xy_W.x() - c.x(), dy = col.xy_W.y() - c.y();
    const double r2 = dx * dx + dy * dy;
    if (r2 > r_max2) continue;
    // Cell index k has centre z = base + (k + 0.5) h; z0 is cell 0's height above the camera.
    const double z0 = col.base_z_m + 0.5 * h - c.z();
    const double vertical_max = std::sqrt(r_max2 - r2);
    double k_lo = std::max(0.0, (-vertical_max - z0) * inv_h);
    double k_hi = std::min(nz - 1.0, (vertical_max - z0) * inv_h);
    if (r2 < r_min2) k_hi = std::min(k_hi, (-std::sqrt(r_min2 - r2) - z0) * inv_h);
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
    const double zb = z0, zt = z0 + (nz - 1) * h;
    const double db_dist = std::sqrt(r2 + zb * zb), dt_dist = std::sqrt(r2 + zt * zt);
    const double d_bottom = Lookup(db_dist, -zb / db_dist);
    const double d_top = Lookup(dt_dist, -zt / dt_dist);
    const double slope = nz > 1 ? (d_top - d_bottom) / (nz - 1) : 0.0;
    const double* s = &sums_[2 * j * (nz + 1)];
    const double base_shift = -col.base_z_m * inv_h;
    const double x = col.xy_W.x(), y = col.xy_W.y();
    auto interval_sum = [&](int ka, int kb) {
      return d_bottom * (s[2 * kb] - s[2 * ka]) + slope * (s[2 * kb + 1] - s[2 * ka + 1]);
    };
    // Most configurations see the whole interval the range and occlusion leave: its sum once.
    const int whole_ka = static_cast<int>(FastCeil(k_lo));
    const int whole_kb = static_cast<int>(FastFloor(k_hi)) + 1;
    const double whole = whole_ka < whole_kb ? interval_sum(whole_ka, whole_kb) : 0.0;
    for (const FrustumGroup& group : groups) {
      const int n = static_cast<int>(group.configuration.size());
      double* lo = lo_k.data();
      double* hi = hi_k.data();
      for (int f = 0; f < n; ++f) lo[f] = k_lo, hi[f] = k_hi;
      // One plane for all the group's configurations at a time (the loops vectorise).
      for (int i = 0; i < 4; ++i) {
        const double* gx = group.gx[i].data();
        const double* gy = group.gy[i].data();
        const double* g0 = group.g0[i].data();
        if (i < group.lower_planes) {
          for (int f = 0; f < n; ++f) lo[f] = std::max(lo[f], gx[f] * x + gy[f] * y + g0[f] + base_shift);
        } else {
          for (int f = 0; f < n; ++f) hi[f] = std::min(hi[f], gx[f] * x + gy[f] * y + g0[f] + base_shift);
        }
      }
      for (int f = 0; f < n; ++f) {
        if (lo[f] > hi[f]) continue;
        const double ka_real = FastCeil(lo[f]), kb_real = FastFloor(hi[f]);
        if (ka_real > kb_real) continue;
        const int ka = static_cast<int>(ka_real), kb = static_cast<int>(kb_real) + 1;
        u[group.configuration[f]] += ka == whole_ka && kb == whole_kb ? whole : interval_sum(ka, kb);
      }
    }
  }
}

}  // namespace cogrec::search
