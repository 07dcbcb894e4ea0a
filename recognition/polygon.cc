#include "recognition/polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace cogrec::recognition {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  // Lower chain left to right, then upper chain right to left; a turn that is not to the left
  // drops the middle point.
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0.0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

Rectangle2d MinAreaRectangle(const std::vector<Eigen::Vector2d>& hull) {
  Rectangle2d best;
  if (hull.empty()) return best;
  best.center = hull.front();
  double best_area = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
    if (edge.norm() == 0.0) continue;
    const Eigen::Vector2d u = edge.normalized();
    const Eigen::Vector2d v(-u.y(), u.x());
    // Extents along the edge and across it, from the edge's first corner.
    double u_lo = 0.0, u_hi = 0.0, v_lo = 0.0, v_hi = 0.0;
    for (const Eigen::Vector2d& p : hull) {
      const double a = u.dot(p - hull[i]), b = v.dot(p - hull[i]);
      u_lo = std::min(u_lo, a), u_hi = std::max(u_hi, a);
      v_lo = std::min(v_lo, b), v_hi = std::max(v_hi, b);
    }
    const double a = u_hi - u_lo, b = v_hi - v_lo;
    if (a * b < best_area) {
      best_area = a * b;
      best.axis = u;
      best.along_m = a;
      best.across_m = b;
      best.center = hull[i] + 0.5 * (u_lo + u_hi) * u + 0.5 * (v_lo + v_hi) * v;
    }
  }
  return best;
}

std::vector<Eigen::Vector2d> ClipConvex(std::vector<Eigen::Vector2d> polygon,
                                        const std::vector<Eigen::Vector2d>& clip) {
  for (std::size_t i = 0; i < clip.size() && !polygon.empty(); ++i) {
    const Eigen::Vector2d a = clip[i], edge = clip[(i + 1) % clip.size()] - a;
    auto left = [&](const Eigen::Vector2d& p) {
      return edge.x() * (p - a).y() - edge.y() * (p - a).x();
    };
    std::vector<Eigen::Vector2d> inside;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const Eigen::Vector2d& p = polygon[k];
      const Eigen::Vector2d& q = polygon[(k + 1) % polygon.size()];
      const double lp = left(p), lq = left(q);
      if (lp >= 0.0) inside.push_back(p);
      if ((lp >= 0.0) != (lq >= 0.0)) inside.push_back(p + lp / (lp - lq) * (q - p));
    }
    polygon = std::move(inside);
  }
  return polygon;
}

double PolygonArea(const std::vector<Eigen::Vector2d>& polygon) {
  double twice = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d& p = polygon[k];
    const Eigen::Vector2d& q = polygon[(k + 1) % polygon.size()];
    twice += p.x() * q.y() - p.y() * q.x();
  }
  return 0.5 * std::abs(twice);
}

}  // namespace cogrec::recognition
