#include "search/occlusion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/input_error.h"

namespace cogrec::search {
namespace {

// Float rounding errs towards hidden at grazing rays: 1 mm over the top, a hair of azimuth.
constexpr double kMarginM = 0.001;
constexpr double kSpanMargin = 1e-4;

// A monotonic stand-in for the angle in [0, pi] of (x, y), y >= 0, with no trigonometry: 0 along
// +x, 1 along +y, 2 along -x.
inline double PseudoAngle(double x, double y) {
  const double norm = std::abs(x) + y;
  return norm <= 0.0 ? 0.0 : 1.0 - x / norm;
}

// The unit direction with pseudo-angle `a` in the frame whose x axis is (1, 0).
inline Eigen::Vector2d FromPseudoAngle(double a) {
  const Eigen::Vector2d d = a <= 1.0 ? Eigen::Vector2d(1.0 - a, a) : Eigen::Vector2d(1.0 - a, 2.0 - a);
  return d.normalized();
}

// Clear-over height at one point of the line of sight: a cell at column distance r below it is
// hidden when the ray at horizontal distance rho is at or below `top`.
inline double ClearAt(double top, double camera_z, double r, double rho) {
  return (top * r - camera_z * rho) / (r - rho);
}

// Whether the line of sight from a cell at height z, at horizontal distance r from the camera,
// passes between a box's bottom and top where it enters and leaves the box's footprint.
inline bool SightMeetsBox(double bottom_z, double top_z, double z, double camera_z, double enter,
                          double exit, double r) {
  const double h_in = z + (camera_z - z) * enter / r;
  const double h_out = z + (camera_z - z) * exit / r;
  return std::min(h_in, h_out) <= top_z && std::max(h_in, h_out) >= bottom_z;
}

// RayFootprintInterval with the box's axes (ax, ay) already known.
bool RayFootprintInterval(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                          const Eigen::Vector2d& ax, const Eigen::Vector2d& ay, const Box3d& box,
                          double* enter_m, double* exit_m) {
  const Eigen::Vector2d o = origin - box.center_W.head<2>();
  const double a[2] = {ax.dot(o), ay.dot(o)};
  const double d[2] = {ax.dot(dir), ay.dot(dir)};
  const double half[2] = {0.5 * box.size_m[0], 0.5 * box.size_m[1]};
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  if (!ClipToSlabs(a, d, half, 2, &t0, &t1)) return false;
  *enter_m = t0;
  *exit_m = t1;
  return true;
}

}  // namespace

OcclusionMap::OcclusionMap(const SearchSpace& space, std::vector<Box3d> occluders,
                           const OcclusionParams& params, const OcclusionMap* reuse)
    : space_(&space), occluders_(std::move(occluders)), sectors_(params.azimuth_sectors) {
  if (sectors_ < 1) throw InputError("occlusion.azimuth_sectors: must be at least 1");
  column_begin_.reserve(space.column_count() + 1);
  entries_.reserve(static_cast<std::size_t>(space.column_count()) * occluders_.size());
  samples_.reserve(entries_.capacity() * 2 * (sectors_ + 1));
  std::vector<Eigen::Vector2d> axis_x, axis_y;
  for (const Box3d& box : occluders_) {
    axis_x.emplace_back(std::cos(box.yaw_rad), std::sin(box.yaw_rad));
    axis_y.emplace_back(-std::sin(box.yaw_rad), std::cos(box.yaw_rad));
  }
  // The earlier map's index of each box, or -1: after a look most registered boxes and every
  // table are the same, and their ranges (most of the map's cost) need not be computed again.
  std::vector<int> reused(occluders_.size(), -1);
  if (reuse != nullptr && SameColumns(*reuse)) {
    auto same = [](const Box3d& a, const Box3d& b) {
      return a.center_W == b.center_W && a.size_m == b.size_m && a.yaw_rad == b.yaw_rad;
    };
    for (std::size_t b = 0; b < occluders_.size(); ++b) {
      for (std::size_t old = 0; old < reuse->occluders_.size(); ++old) {
        if (same(occluders_[b], reuse->occluders_[old])) reused[b] = static_cast<int>(old);
      }
    }
  }
  const int stride = 2 * (sectors_ + 1);
  for (int j = 0; j < space.column_count(); ++j) {
    column_begin_.push_back(static_cast<int>(entries_.size()));
    for (int b = 0; b < static_cast<int>(occluders_.size()); ++b) {
      if (reused[b] < 0) {
        AddEntry(space.columns()[j], b, axis_x[b], axis_y[b]);
        continue;
      }
      for (int i = reuse->column_begin_[j]; i < reuse->column_begin_[j + 1]; ++i) {
        if (reuse->entries_[i].box != reused[b]) continue;
        Entry e = reuse->entries_[i];
        e.box = b;
        e.samples = static_cast<int>(samples_.size());
        const auto first = reuse->samples_.begin() + reuse->entries_[i].samples;
        samples_.insert(samples_.end(), first, first + stride);
        entries_.push_back(e);
      }
    }
  }
  column_begin_.push_back(static_cast<int>(entries_.size()));
}

bool OcclusionMap::SameColumns(const OcclusionMap& other) const {
  if (other.sectors_ != sectors_ || other.space_ == nullptr ||
      other.space_->column_count() != space_->column_count() ||
      other.space_->cell_size_m() != space_->cell_size_m() ||
      other.space_->cells_per_column() != space_->cells_per_column()) {
    return false;
  }
  for (int j = 0; j < space_->column_count(); ++j) {
    const SearchSpace::Column &a = space_->columns()[j], &b = other.space_->columns()[j];
    if (a.xy_W != b.xy_W || a.base_z_m != b.base_z_m) return false;
  }
  return true;
}

void OcclusionMap::AddEntry(const SearchSpace::Column& column, int b, const Eigen::Vector2d& ax,
                            const Eigen::Vector2d& ay) {
  const Box3d& box = occluders_[b];
  // A box under or around the column cannot hide cells above it from a camera above them.
  const Eigen::Vector2d to_center = box.center_W.head<2>() - column.xy_W;
  if (std::abs(ax.dot(to_center)) <= 0.5 * box.size_m.x() &&
      std::abs(ay.dot(to_center)) <= 0.5 * box.size_m.y()) {
    return;
  }
  // Silhouette corners as seen from the column: the extreme azimuths about the box centre.
  const Eigen::Vector2d mid = to_center.normalized();
  double lo = 0.0, hi = 0.0;
  Eigen::Vector2d d_lo = mid, d_hi = mid;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d corner = to_center + 0.5 * box.size_m.x() * ((i & 1) ? ax : -ax) +
                                   0.5 * box.size_m.y() * ((i & 2) ? ay : -ay);
    const double angle = std::atan2(mid.x() * corner.y() - mid.y() * corner.x(),
                                    mid.dot(corner));
    if (angle < lo) lo = angle, d_lo = corner.normalized();
    if (angle > hi) hi = angle, d_hi = corner.normalized();
  }
  Entry e;
  e.box = b;
  e.d0_x = static_cast<float>(d_lo.x());
  e.d0_y = static_cast<float>(d_lo.y());
  e.span = static_cast<float>(
      PseudoAngle(d_lo.dot(d_hi), d_lo.x() * d_hi.y() - d_lo.y() * d_hi.x()));
  e.bottom_z = static_cast<float>(box.BottomZ());
  e.top_z = static_cast<float>(box.TopZ() + kMarginM);
  e.samples = static_cast<int>(samples_.size());
  for (int k = 0; k <= sectors_; ++k) {
    const Eigen::Vector2d local = FromPseudoAngle(e.span * k / sectors_);
    const Eigen::Vector2d dir(d_lo.x() * local.x() - d_lo.y() * local.y(),
                              d_lo.y() * local.x() + d_lo.x() * local.y());
    double enter = 0.0, exit = 0.0;
    if (!RayFootprintInterval(column.xy_W, dir, ax, ay, box, &enter, &exit)) {
      // Grazing a corner at the range's edge: an empty interval at the corner's distance.
      enter = exit = to_center.norm();
    }
    samples_.push_back(static_cast<float>(enter));
    samples_.push_back(static_cast<float>(exit));
  }
  entries_.push_back(e);
}

bool OcclusionMap::Interval(const Entry& e, double vx, double vy, double* enter_m,
                            double* exit_m) const {
  const double x = e.d0_x * vx + e.d0_y * vy;
  const double y = e.d0_x * vy - e.d0_y * vx;
  if (y < 0.0) return false;
  const double a = PseudoAngle(x, y);
  if (a > e.span + kSpanMargin) return false;
  const double t = e.span > 0.0f ? a / e.span * sectors_ : 0.0;
  const int i = std::min(static_cast<int>(t), sectors_ - 1);
  // The sector's nearest entry and farthest exit: errs towards hidden at the silhouette's edges.
  const float* s = &samples_[e.samples + 2 * i];
  *enter_m = std::min(s[0], s[2]);
  *exit_m = std::max(s[1], s[3]);
  return true;
}

bool OcclusionMap::IsOccluded(int cell, const Eigen::Vector3d& camera_W) const {
  const int column = cell / space_->cells_per_column();
  const Eigen::Vector3d p = space_->CellCenter(cell);
  const double vx = camera_W.x() - p.x(), vy = camera_W.y() - p.y();
  const double r = std::sqrt(vx * vx + vy * vy);
  for (int i = column_begin_[column]; i < column_begin_[column + 1]; ++i) {
    const Entry& e = entries_[i];
    double enter = 0.0, exit = 0.0;
    if (!Interval(e, vx, vy, &enter, &exit) || r <= enter) continue;
    if (SightMeetsBox(e.bottom_z, e.top_z, p.z(), camera_W.z(), enter, std::min(exit, r), r)) {
      return true;
    }
  }
  return false;
}

void OcclusionMap::HiddenCells(int column, const Eigen::Vector3d& camera_W,
                               std::vector<char>* hidden) const {
  const int nz = space_->cells_per_column();
  hidden->assign(nz, 0);
  // IsOccluded's arithmetic, cell by cell within each box: the cells share x, y and r.
  const Eigen::Vector3d p0 = space_->CellCenter(column * nz);
  const double vx = camera_W.x() - p0.x(), vy = camera_W.y() - p0.y();
  const double r = std::sqrt(vx * vx + vy * vy);
  for (int i = column_begin_[column]; i < column_begin_[column + 1]; ++i) {
    const Entry& e = entries_[i];
    double enter = 0.0, exit = 0.0;
    if (!Interval(e, vx, vy, &enter, &exit) || r <= enter) continue;
    exit = std::min(exit, r);
    for (int k = 0; k < nz; ++k) {
      const double z = space_->CellCenter(column * nz + k).z();
      if (SightMeetsBox(e.bottom_z, e.top_z, z, camera_W.z(), enter, exit, r)) (*hidden)[k] = 1;
    }
  }
}

double OcclusionMap::ClearHeight(int column, const Eigen::Vector3d& camera_W) const {
  const Eigen::Vector2d& q = space_->columns()[column].xy_W;
  const double vx = camera_W.x() - q.x(), vy = camera_W.y() - q.y();
  const double r = std::sqrt(vx * vx + vy * vy);
  double clear = -std::numeric_limits<double>::infinity();
  for (int i = column_begin_[column]; i < column_begin_[column + 1]; ++i) {
    const Entry& e = entries_[i];
    double enter = 0.0, exit = 0.0;
    if (!Interval(e, vx, vy, &enter, &exit) || r <= enter) continue;
    clear = std::max(clear, ClearAt(e.top_z, camera_W.z(), r, enter));
    if (exit < r) {
      clear = std::max(clear, ClearAt(e.top_z, camera_W.z(), r, exit));
    } else if (camera_W.z() <= e.top_z) {
      return std::numeric_limits<double>::infinity();
    }
  }
  return clear;
}

bool IsOccludedExact(const Eigen::Vector3d& p_W, const Eigen::Vector3d& camera_W,
                     const std::vector<Box3d>& boxes) {
  for (const Box3d& box : boxes) {
    if (SegmentHitsBox(p_W, camera_W, box)) return true;
  }
  return false;
}

}  // namespace cogrec::search
