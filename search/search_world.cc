#include "search/search_world.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cogrec::search {

Eigen::Vector3d Box3d::ToBoxFrame(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d d = p_W - center_W;
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()};
}

bool Box3d::Contains(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p_B = ToBoxFrame(p_W);
  return std::abs(p_B.x()) <= 0.5 * size_m.x() && std::abs(p_B.y()) <= 0.5 * size_m.y() &&
         std::abs(p_B.z()) <= 0.5 * size_m.z();
}

bool Box3d::FootprintContains(const Eigen::Vector2d& p_xy_W) const {
  const Eigen::Vector3d p_B = ToBoxFrame({p_xy_W.x(), p_xy_W.y(), center_W.z()});
  return std::abs(p_B.x()) <= 0.5 * size_m.x() && std::abs(p_B.y()) <= 0.5 * size_m.y();
}

bool ClipToSlabs(const double* a, const double* d, const double* half, int dims, double* t0,
                 double* t1) {
  for (int k = 0; k < dims; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (std::abs(a[k]) > half[k]) return false;
      continue;
    }
    const double inv = 1.0 / d[k];
    double ta = (-half[k] - a[k]) * inv;
    double tb = (half[k] - a[k]) * inv;
    if (ta > tb) std::swap(ta, tb);
    *t0 = std::max(*t0, ta);
    *t1 = std::min(*t1, tb);
    if (*t0 > *t1) return false;
  }
  return true;
}

bool SegmentHitsBox(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, const Box3d& box) {
  const Eigen::Vector3d a = box.ToBoxFrame(a_W);
  const Eigen::Vector3d d = box.ToBoxFrame(b_W) - a;
  const Eigen::Vector3d half = 0.5 * box.size_m;
  double t0 = 0.0, t1 = 1.0;
  if (!ClipToSlabs(a.data(), d.data(), half.data(), 3, &t0, &t1)) return false;
  // The end points themselves (the cell and the camera) do not count as hits.
  return t1 > 1e-9 && t0 < 1.0 - 1e-9;
}

bool RayFootprintInterval(const Eigen::Vector2d& origin_xy_W, const Eigen::Vector2d& direction_xy,
                          const Box3d& box, double* enter_m, double* exit_m) {
  const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  const Eigen::Vector2d o = origin_xy_W - box.center_W.head<2>();
  const double a[2] = {c * o.x() + s * o.y(), -s * o.x() + c * o.y()};
  const double d[2] = {c * direction_xy.x() + s * direction_xy.y(),
                       -s * direction_xy.x() + c * direction_xy.y()};
  const double half[2] = {0.5 * box.size_m[0], 0.5 * box.size_m[1]};
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  if (!ClipToSlabs(a, d, half, 2, &t0, &t1)) return false;
  *enter_m = t0;
  *exit_m = t1;
  return true;
}

Box3d TableLayout::AsBox() const {
  Box3d box;
  box.center_W = {center_xy_W.x(), center_xy_W.y(), 0.5 * top_height_m};
  box.size_m = {size_xy_m.x(), size_xy_m.y(), top_height_m};
  box.yaw_rad = yaw_rad;
  return box;
}

const TableLayout* SearchWorld::FindTable(int id) const {
  for (const auto& table : tables) {
    if (table.id == id) return &table;
  }
  return nullptr;
}

SearchWorld PaperRoom() {
  SearchWorld world;
  world.tables.push_back(TableLayout{});
  return world;
}

}  // namespace cogrec::search
