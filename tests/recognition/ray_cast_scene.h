#pragma once

// Organized clouds ray-cast from boxes on a table top (z = 0 in W), for recognition tests that
// need exact geometry without the renderer.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "core/camera_intrinsics.h"
#include "core/pose.h"
#include "recognition/cloud_io.h"
#include "recognition/front_end.h"

namespace cogrec::recognition::testing {

// The scenes' W has the table top at z = 0, not the floor: front-end parameters that keep planes
// that low as contexts (ContextParams::min_height_m assumes W's z = 0 is the floor).
inline FrontEndParams TableAtZeroFrontEnd() {
  FrontEndParams params;
  params.contexts.min_height_m = 0.0;
  return params;
}

// A box given by its corners lo_B, hi_B in its own frame B, placed at X_WB.
struct RayCastBox {
  RigidTransform X_WB = RigidTransform::Identity();
  Eigen::Vector3d lo_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi_B = Eigen::Vector3d::Zero();
  std::array<std::uint8_t, 3> rgb{128, 128, 128};
};

// An axis-aligned box between the world points lo_W and hi_W.
inline RayCastBox AxisBox(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W,
                          std::array<std::uint8_t, 3> rgb = {128, 128, 128}) {
  return {RigidTransform::Identity(), lo_W, hi_W, rgb};
}

// A box standing on the table: its foot centred at center_xy_W, size (width along yaw, depth,
// height) [m].
inline RayCastBox StandingBox(const Eigen::Vector2d& center_xy_W, const Eigen::Vector3d& size,
                              double yaw_rad) {
  RayCastBox box;
  box.X_WB.translation() = Eigen::Vector3d(center_xy_W.x(), center_xy_W.y(), 0.0);
  box.X_WB.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.lo_B = Eigen::Vector3d(-size.x() / 2, -size.y() / 2, 0.0);
  box.hi_B = Eigen::Vector3d(size.x() / 2, size.y() / 2, size.z());
  return box;
}

struct SyntheticScene {
  OrganizedCloud cloud;
  std::vector<int> labels;  // 0 nothing, 1 table, 2 + k box k
  RigidTransform X_WC;
};

// The camera at eye_W looks at target_W (default intrinsics); the table top spans
// |x|, |y| < table_half_m. Pixels that hit nothing keep background_rgb and no reading.
inline SyntheticScene RayCast(const std::vector<RayCastBox>& boxes, const Eigen::Vector3d& eye_W,
                              const Eigen::Vector3d& target_W, double table_half_m,
                              std::uint8_t background_rgb = 128) {
  const CameraIntrinsics K;
  SyntheticScene scene;
  const Eigen::Vector3d z_C = (target_W - eye_W).normalized();
  const Eigen::Vector3d x_C = z_C.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y_C = z_C.cross(x_C);
  scene.X_WC = RigidTransform::Identity();
  scene.X_WC.linear() << x_C, y_C, z_C;
  scene.X_WC.translation() = eye_W;
  const RigidTransform X_CW = scene.X_WC.inverse();
  scene.cloud.width = K.width;
  scene.cloud.height = K.height;
  scene.cloud.p_C.assign(K.width * K.height, Eigen::Vector3f::Constant(std::nanf("")));
  scene.cloud.rgb.assign(3 * K.width * K.height, background_rgb);
  scene.labels.assign(K.width * K.height, 0);
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d ray_W = scene.X_WC.linear() * K.Unproject(u, v, 1.0);
      double best_t = std::numeric_limits<double>::infinity();
      int label = 0;
      std::array<std::uint8_t, 3> rgb{128, 128, 128};
      const double t_table = -eye_W.z() / ray_W.z();
      const Eigen::Vector3d on_table = eye_W + t_table * ray_W;
      if (t_table > 0 && std::abs(on_table.x()) < table_half_m &&
          std::abs(on_table.y()) < table_half_m) {
        best_t = t_table, label = 1;
      }
      for (std::size_t k = 0; k < boxes.size(); ++k) {
        // The ray in the box's frame, clipped to its slabs.
        const Eigen::Matrix3d R_BW = boxes[k].X_WB.linear().transpose();
        const Eigen::Vector3d eye_B = R_BW * (eye_W - boxes[k].X_WB.translation());
        const Eigen::Vector3d ray_B = R_BW * ray_W;
        double t_in = 0.0, t_out = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a) {
          const double t0 = (boxes[k].lo_B[a] - eye_B[a]) / ray_B[a];
          const double t1 = (boxes[k].hi_B[a] - eye_B[a]) / ray_B[a];
          t_in = std::max(t_in, std::min(t0, t1));
          t_out = std::min(t_out, std::max(t0, t1));
        }
        if (t_in <= t_out && t_in < best_t) {
          best_t = t_in, label = 2 + static_cast<int>(k), rgb = boxes[k].rgb;
        }
      }
      if (label == 0) continue;
      const int i = v * K.width + u;
      scene.cloud.p_C[i] = (X_CW * (eye_W + best_t * ray_W)).cast<float>();
      std::copy(rgb.begin(), rgb.end(), scene.cloud.rgb.begin() + 3 * i);
      scene.labels[i] = label;
    }
  }
  return scene;
}

}  // namespace cogrec::recognition::testing
