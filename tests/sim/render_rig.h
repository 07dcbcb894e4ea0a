#pragma once

// A minimal scene for measuring the renderer and the Kinect model: boxes placed directly in the
// camera's optical frame (the world frame is the depth camera's: x right, y down, z forward).

#include <cmath>
#include <vector>

#include "sim/kinect_model.h"
#include "sim/mesh.h"
#include "sim/renderer.h"

namespace cogrec::sim::testing {

struct BoxInView {
  Eigen::Vector3d center_m;
  Eigen::Vector3d size_m;
  double yaw_about_y_rad = 0.0;  // slant about the camera's vertical axis
};

inline void SetUpRig(Renderer* renderer, const std::vector<BoxInView>& boxes) {
  std::vector<RenderInstance> instances;
  std::uint16_t label = 1;
  for (const BoxInView& box : boxes) {
    const int mesh = renderer->AddMesh(MakeBoxMesh(box.size_m.cast<float>(), {0.7f, 0.7f, 0.7f}));
    RigidTransform X_WO = RigidTransform::Identity();
    X_WO.translation() = box.center_m;
    X_WO.linear() =
        Eigen::AngleAxisd(box.yaw_about_y_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
    instances.push_back({mesh, X_WO, label++});
  }
  renderer->SetInstances(instances);
  LightConfig light;
  light.position_m = {0.0, -0.5, 0.0};
  renderer->SetLights({light}, 0.2);
}

// Renders the depth view from the origin and the projector view from the baseline.
inline void RenderDepthAndProjector(Renderer* renderer, const KinectModel& kinect,
                                    RenderImages* depth, RenderImages* projector) {
  RenderRequest request;
  request.intrinsics = kinect.depth_intrinsics();
  request.color = false;
  request.labels = false;
  renderer->Render(request, depth);
  request.X_WC = kinect.X_DP();
  request.incidence = false;
  renderer->Render(request, projector);
}

// Mean and standard deviation of the finite entries of `values` at the given indices.
inline void MeanAndSigma(const std::vector<float>& values, const std::vector<std::size_t>& at,
                         double* mean, double* sigma, std::size_t* count) {
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i : at) {
    if (!std::isfinite(values[i])) continue;
    sum += values[i];
    sum2 += double(values[i]) * values[i];
    ++n;
  }
  *count = n;
  *mean = n ? sum / n : 0.0;
  *sigma = n > 1 ? std::sqrt(std::max(sum2 / n - *mean * *mean, 0.0)) : 0.0;
}

// Pixel indices of a centred square window of half-size `half` px.
inline std::vector<std::size_t> CentreWindow(int width, int height, int half) {
  std::vector<std::size_t> indices;
  for (int v = height / 2 - half; v < height / 2 + half; ++v) {
    for (int u = width / 2 - half; u < width / 2 + half; ++u) {
      indices.push_back(static_cast<std::size_t>(v) * width + u);
    }
  }
  return indices;
}

}  // namespace cogrec::sim::testing
