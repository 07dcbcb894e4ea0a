#pragma once

#include <cstdint>
#include <vector>

#include "core/camera_intrinsics.h"
#include "core/pose.h"
#include "core/rgbd_frame.h"
#include "sim/kinect_params.h"
#include "sim/renderer.h"

namespace cogrec::sim {

// The Kinect v1's sensor effects, applied on the CPU to ideal rendered images: range limits,
// projector shadows, axial and lateral noise, 1/8-pixel disparity quantisation, registration of
// depth into the RGB camera, and RGB exposure and noise. Every random draw comes from a counter
// hashed with the frame seed: the same seed gives the same frame.
class KinectModel {
 public:
  // Throws InputError naming the field when params break KinectParams::IsValid.
  explicit KinectModel(const KinectParams& params);

  const KinectParams& params() const { return params_; }
  CameraIntrinsics depth_intrinsics() const;
  CameraIntrinsics rgb_intrinsics() const;
  // The IR projector's frame P in the depth optical frame D: baseline_m along +x.
  RigidTransform X_DP() const;

  // Depth step between neighbouring disparity levels at range z [m].
  double QuantisationStepM(double z_m) const;
  // Axial noise sigma [m] at range z and incidence angle theta [rad] (Nguyen et al. 2012).
  double AxialNoiseM(double z_m, double theta_rad) const;
  // Raw 11-bit disparity for range z (kNoDisparity outside the representable range), and back.
  std::uint16_t RawDisparityFromDepth(double z_m) const;
  double DepthFromRawDisparity(std::uint16_t raw) const;

  // Each stage below runs on row bands in up to max_threads threads (0: one per core); the
  // result does not depend on the number.

  // From the ideal depth-camera view and the projector's ideal depth map (same size and focal
  // length), makes the raw disparity image and the metric depth on the depth grid (NaN = none).
  void MakeDepth(const RenderImages& depth_view, const RenderImages& projector_view,
                 std::uint64_t seed, std::vector<std::uint16_t>* raw_disparity,
                 std::vector<float>* depth_m, int max_threads = 0) const;
  // MakeDepth in two passes, for a caller that renders the projector's view while the first
  // runs: the readings as if the projector lit everything (source: the depth-view pixel each
  // reading comes from, after lateral jitter), then the pixels in the projector's shadow removed.
  void MakeUnshadowedDepth(const RenderImages& depth_view, std::uint64_t seed,
                           std::vector<std::uint16_t>* raw_disparity, std::vector<float>* depth_m,
                           std::vector<std::uint32_t>* source, int max_threads = 0) const;
  void ApplyProjectorShadow(const RenderImages& depth_view, const RenderImages& projector_view,
                            const std::vector<std::uint32_t>& source,
                            std::vector<std::uint16_t>* raw_disparity,
                            std::vector<float>* depth_m, int max_threads = 0) const;

  // Reprojects metric depth from the depth camera into the RGB camera (X_CD: depth frame in the
  // RGB frame), keeping the nearest surface per RGB pixel; NaN where no depth pixel lands.
  void RegisterDepth(const std::vector<float>& depth_m, const RigidTransform& X_CD,
                     std::vector<float>* registered_m, int max_threads = 0) const;

  // Auto-exposure, shot and read noise, gamma: linear radiance to 8-bit RGB.
  void MakeRgb(const RenderImages& rgb_view, std::uint64_t seed, std::vector<std::uint8_t>* rgb,
               int max_threads = 0) const;

 private:
  KinectParams params_;
  std::vector<float> gaussian_table_;  // standard normal samples, indexed by hashed counters
  std::vector<std::uint8_t> gamma_encode_;  // 8-bit value per level of linear exposed signal
};

}  // namespace cogrec::sim
