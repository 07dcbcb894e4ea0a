#include "recognition/polygon.h"

#include <cmath>
#include <utility>

namespace cogrec::recognition {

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
