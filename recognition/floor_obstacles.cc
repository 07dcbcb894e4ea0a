#include "recognition/floor_obstacles.h"

#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "core/input_error.h"

namespace cogrec::recognition {

bool FloorObstacleParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& field, const std::string& rule, double value) {
    std::ostringstream message;
    message << field << ": " << rule << ", got " << value;
    if (error != nullptr) *error = message.str();
    return false;
  };
  if (!(min_height_m >= 0.0)) return fail("min_height_m", "must be 0 or more", min_height_m);
  if (!(max_height_m > min_height_m)) {
    return fail("max_height_m", "must be greater than min_height_m", max_height_m);
  }
  if (!(cell_size_m > 0.0 && std::isfinite(cell_size_m))) {
    return fail("cell_size_m", "must be a positive number of metres", cell_size_m);
  }
  if (min_points_per_cell < 1) {
    return fail("min_points_per_cell", "must be at least 1", min_points_per_cell);
  }
  return true;
}

std::vector<Eigen::Vector2d> FindFloorObstacles(const OrganizedCloud& cloud,
                                                const RigidTransform& X_WC,
                                                const FloorObstacleParams& params) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("FloorObstacleParams." + error);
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
