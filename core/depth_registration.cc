#include "core/depth_registration.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace cogrec {

void ReprojectDepthRows(const std::vector<float>& depth_m, const CameraIntrinsics& K_depth,
                        const CameraIntrinsics& K_target, const RigidTransform& X_TD,
                        int row_begin, int row_end, float* zbuffer) {
  const int W = K_depth.width;
  // Rays of the depth camera's columns and rows, and the transform, in float.
  std::vector<float> ray_x(W), ray_y(K_depth.height);
  for (int u = 0; u < W; ++u) ray_x[u] = static_cast<float>((u - K_depth.cx) / K_depth.fx);
  for (int v = 0; v < K_depth.height; ++v) {
    ray_y[v] = static_cast<float>((v - K_depth.cy) / K_depth.fy);
  }
  const Eigen::Matrix3f R = X_TD.linear().cast<float>();
  const Eigen::Vector3f t = X_TD.translation().cast<float>();
  const float fx = static_cast<float>(K_target.fx), fy = static_cast<float>(K_target.fy);
  const float cx = static_cast<float>(K_target.cx), cy = static_cast<float>(K_target.cy);
  for (int v = row_begin; v < row_end; ++v) {
    for (int u = 0; u < W; ++u) {
      const float z = depth_m[static_cast<std::size_t>(v) * W + u];
      if (!(z > 0.0f)) continue;
      const float x = ray_x[u] * z, y = ray_y[v] * z;
      const float xc = R(0, 0) * x + R(0, 1) * y + R(0, 2) * z + t.x();
      const float yc = R(1, 0) * x + R(1, 1) * y + R(1, 2) * z + t.y();
      const float zc = R(2, 0) * x + R(2, 1) * y + R(2, 2) * z + t.z();
      if (zc <= 0.0f) continue;
      const float uf = fx * xc / zc + cx, vf = fy * yc / zc + cy;
      const int ur = static_cast<int>(uf + std::copysign(0.5f, uf));
      const int vr = static_cast<int>(vf + std::copysign(0.5f, vf));
      if (ur < 0 || vr < 0 || ur >= K_target.width || vr >= K_target.height) continue;
      float& nearest = zbuffer[static_cast<std::size_t>(vr) * K_target.width + ur];
      nearest = std::min(nearest, zc);
    }
  }
}

void FillRegistrationGaps(int width, int height, std::vector<float>* depth_m) {
  const std::vector<float>& before = *depth_m;
  std::vector<std::pair<std::size_t, float>> fills;
  auto valid = [](float z) { return z > 0.0f; };  // false for NaN too
  // The nearer of a and b when both are readings within the tolerance of each other, else 0.
  auto bridge = [&](float a, float b) {
    if (!valid(a) || !valid(b)) return 0.0f;
    const float nearer = std::min(a, b);
    return std::abs(a - b) <= kRegistrationGapTolerance * nearer ? nearer : 0.0f;
  };
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * width + u;
      if (valid(before[i])) continue;
      float z = 0.0f;
      if (u > 0 && u + 1 < width) z = bridge(before[i - 1], before[i + 1]);
      if (!(z > 0.0f) && v > 0 && v + 1 < height) z = bridge(before[i - width], before[i + width]);
      if (z > 0.0f) fills.emplace_back(i, z);
    }
  }
  for (const auto& [i, z] : fills) (*depth_m)[i] = z;
}

}  // namespace cogrec
