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
  for (int c = 0; c < space.cell_count(); ++c) {
    const Eigen::Vector3d p_W = space.CellCenter(c);
    const Eigen::Vector3d p_C = X_CW * p_W;
    if (!(p_C.z() > 0.0) || std::abs(p_C.x()) > tan_h * p_C.z() ||
        std::abs(p_C.y()) > tan_v * p_C.z()) {
      continue;
    }
    const double distance = p_C.norm();
    if (distance < camera.min_range_m || distance > camera.max_range_m) continue;
    if (occlusion != nullptr && occlusion->IsOccluded(c, camera_W)) continue;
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
  s0_.assign(static_cast<std::size_t>(space.column_count()) * (nz + 1), 0.0);
  s1_.assign(s0_.size(), 0.0);
  column_active_.assign(space.column_count(), 0);
  for (int j = 0; j < space.column_count(); ++j) {
    double* s0 = &s0_[j * (nz + 1)];
    double* s1 = &s1_[j * (nz + 1)];
    for (int k = 0; k < nz; ++k) {
      const double p = space.p(j * nz + k);
      s0[k + 1] = s0[k] + p;
      s1[k + 1] = s1[k] + k * p;
    }
    column_active_[j] = s0[nz] > 0.0;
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

void UtilityEvaluator::Evaluate(const ActionSpace::Cell& cell,
                                std::vector<double>* utilities) const {
  const int configurations = configuration_count();
  utilities->assign(configurations, 0.0);
  const double tan_h = std::tan(0.5 * camera_.fov_h_rad), tan_v = std::tan(0.5 * camera_.fov_v_rad);
  const Eigen::Vector3d n_C[4] = {{1.0, 0.0, tan_h}, {-1.0, 0.0, tan_h}, {0.0, 1.0, tan_v},
                                  {0.0, -1.0, tan_v}};
  const int nz = space_.cells_per_column();
  const double h = space_.cell_size_m();
  // Each configuration's side planes as bounds on the cell index k of a column: the plane
  // n . (q - apex) >= 0 with q = (x, y, base + (k + 0.5) h). Configurations whose frustum misses
  // Ω's bounds are dropped.
  const BasePose2d base{cell.xy_W.x(), cell.xy_W.y(), cell.heading_rad};
  const Eigen::Vector3d lo = space_.min_W(), hi = space_.max_W();
  std::vector<PlaneBound> lower, upper;
  std::vector<int> lower_count, upper_count, kept;
  for (int q = 0; q < configurations; ++q) {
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
    kept.push_back(q);
    int nl = 0, nu = 0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d& n = normals[i];
      // n.x (x - ax) + n.y (y - ay) + n.z (z0 + k h - az) >= 0, z0 = 0.5 h (base added per column).
      const double b = n.z() * h;
      const double c = -n.x() * apex.x() - n.y() * apex.y() + n.z() * (0.5 * h - apex.z());
      if (std::abs(b) < 1e-12) {
        // A vertical plane holds for all k or none: a lower bound of -/+ "infinity".
        lower.push_back({-n.x() * 1e12, -n.y() * 1e12, -c * 1e12});
        ++nl;
        continue;
      }
      // The column's base adds -base / h to every bound (base_shift below).
      const PlaneBound bound{-n.x() / b, -n.y() / b, -c / b};
      if (b > 0.0) {
        lower.push_back(bound);
        ++nl;
      } else {
        upper.push_back(bound);
        ++nu;
      }
    }
    lower_count.push_back(nl);
    upper_count.push_back(nu);
  }
  if (kept.empty()) return;

  const Eigen::Vector3d& c = cell.camera_W;
  const double r_min2 = camera_.min_range_m * camera_.min_range_m;
  const double r_max2 = camera_.max_range_m * camera_.max_range_m;
  const double inv_h = 1.0 / h;
  const auto& columns = space_.columns();
  const int frusta = static_cast<int>(kept.size());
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
    const double* s0 = &s0_[j * (nz + 1)];
    const double* s1 = &s1_[j * (nz + 1)];
    const double base_shift = -col.base_z_m * inv_h;
    const double x = col.xy_W.x(), y = col.xy_W.y();
    const PlaneBound* lp = lower.data();
    const PlaneBound* up = upper.data();
    for (int f = 0; f < frusta; ++f) {
      double lo_k = k_lo, hi_k = k_hi;
      for (int i = 0; i < lower_count[f]; ++i, ++lp) {
        lo_k = std::max(lo_k, lp->gx * x + lp->gy * y + lp->g0 + base_shift);
      }
      for (int i = 0; i < upper_count[f]; ++i, ++up) {
        hi_k = std::min(hi_k, up->gx * x + up->gy * y + up->g0 + base_shift);
      }
      if (lo_k > hi_k) continue;
      const double ka_real = FastCeil(lo_k), kb_real = FastFloor(hi_k);
      if (ka_real > kb_real) continue;
      const int ka = static_cast<int>(ka_real), kb = static_cast<int>(kb_real) + 1;
      (*utilities)[kept[f]] += d_bottom * (s0[kb] - s0[ka]) + slope * (s1[kb] - s1[ka]);
    }
  }
}

}  // namespace cogrec::search
