#include "recognition/floor_obstacles.h"

#include <cmath>
#include <map>
#include <utility>

namespace cogrec::recognition {

std::vector<Eigen::Vector2d> FindFloorObstacles(const OrganizedCloud& cloud,
                                                const RigidTransform& X_WC,
                                                const FloorObstacleParams& params) {
  const Eigen::Matrix3f R = X_WC.linear().cast<float>();
  const Eigen::Vector3f t = X_WC.translation().cast<float>();
  const double cell = params.cell_size_m;
  std::map<std::pair<long, long>, int> counts;
  for (int i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    const Eigen::Vector3f p_W = R * cloud.p_C[i] + t;
    if (p_W.z() < params.min_height_m || p_W.z() > params.max_height_m) continue;
    ++counts[{std::lround(std::floor(p_W.x() / cell)), std::lround(std::floor(p_W.y() / cell))}];
  }
  std::vector<Eigen::Vector2d> cells;
  for (const auto& [key, count] : counts) {
    if (count >= params.min_points_per_cell) {
      cells.emplace_back((key.first + 0.5) * cell, (key.second + 0.5) * cell);
    }
  }
  return cells;
}

}  // namespace cogrec::recognition
