#pragma once

#include <string>

namespace cogrec::recognition {

// The Kinect v1 as the recognizer models it, one copy for every stage that asks what the sensor
// can resolve (recognition may not include sim/, whose KinectParams hold the same constants for
// the test bench: a change to the device model is made in both).
// RGB: the camera's auto-exposure scales the scene's linear radiance by a gain g so that the mean
// lands near a target level; a pixel at linear level m in [0, 1] then has noise
// sigma^2 = shot^2 m + (read g)^2 and is gamma-encoded to 8 bits.
// Depth: axial noise sigma_z = a + b (z - c)^2 (Nguyen et al. 2012), and the disparity the device
// reports in 1 / disparity_subpixels pixel, so that depth comes in steps of
// z^2 / (disparity_subpixels f b).
struct SensorModelParams {
  double rgb_gamma = 2.2;         // 8-bit code = 255 m^(1 / gamma)
  double rgb_shot_noise = 0.012;  // linear units at level 1
  double rgb_read_noise = 0.004;  // linear units at gain 1
  double axial_noise_a_m = 0.0012;
  double axial_noise_b = 0.0019;  // [1/m]
  double axial_noise_c_m = 0.4;
  double depth_focal_px = 580.0;      // IR camera focal length [px]
  double baseline_m = 0.075;          // projector to IR camera [m]
  double disparity_subpixels = 8.0;   // disparity resolution [1/px]

  // Axial depth noise sigma_z at range z [m].
  double AxialNoiseM(double z_m) const;
  // Depth quantisation step at range z [m]: one disparity subpixel.
  double DepthStepM(double z_m) const;
  bool IsValid(std::string* error) const;
};

}  // namespace cogrec::recognition
