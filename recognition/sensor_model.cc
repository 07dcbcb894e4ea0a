#include "recognition/sensor_model.h"

namespace cogrec::recognition {
namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

}  // namespace

double SensorModelParams::AxialNoiseM(double z_m) const {
  const double dz = z_m - axial_noise_c_m;
  return axial_noise_a_m + axial_noise_b * dz * dz;
}

double SensorModelParams::DepthStepM(double z_m) const {
  return z_m * z_m / (disparity_subpixels * depth_focal_px * baseline_m);
}

bool SensorModelParams::IsValid(std::string* error) const {
  if (!(rgb_gamma >= 1.0 && rgb_gamma <= 4.0)) return Fail(error, "rgb_gamma: must be in [1, 4]");
  if (!(rgb_shot_noise >= 0.0)) return Fail(error, "rgb_shot_noise: must be >= 0");
  if (!(rgb_read_noise > 0.0)) return Fail(error, "rgb_read_noise: must be positive");
  if (!(axial_noise_a_m > 0.0)) return Fail(error, "axial_noise_a_m: must be positive (m)");
  if (!(axial_noise_b >= 0.0)) return Fail(error, "axial_noise_b: must be >= 0 (1/m)");
  if (!(axial_noise_c_m >= 0.0)) return Fail(error, "axial_noise_c_m: must be >= 0 (m)");
  if (!(depth_focal_px > 0.0)) return Fail(error, "depth_focal_px: must be positive (px)");
  if (!(baseline_m > 0.0)) return Fail(error, "baseline_m: must be positive (m)");
  if (!(disparity_subpixels > 0.0)) return Fail(error, "disparity_subpixels: must be positive");
  return true;
}

}  // namespace cogrec::recognition
