#pragma once

#include <string>

#include "core/camera_intrinsics.h"

namespace cogrec {
class YamlReader;
}

namespace cogrec::sim {

// Every constant of the simulated Kinect v1. Defaults follow the device; `kinect:` in a world file
// overrides any of them (see docs/kinect_model.md).
// A new field needs its key in ReadKinectParams, its line in the world writer (sim/world_writer.cc,
// which a study's trials read their worlds back through) and in
// WorldConfigTest.KinectProfileAndEveryKinectFieldWrittenBack.
struct KinectParams {
  int width = 640;
  int height = 480;
  double frame_rate_hz = 30.0;
  // Depth (IR) camera and RGB camera focal lengths [px].
  double depth_focal_px = 580.0;
  double rgb_focal_px = 525.0;
  // Working range [m] (kKinectMinRangeM: what the device reads, not its 0.8 m specification);
  // near mode is 0.4 to 3.0.
  bool near_mode = false;
  double min_range_m = kKinectMinRangeM;
  double max_range_m = kKinectMaxRangeM;
  double near_min_range_m = 0.4;
  double near_max_range_m = 3.0;
  // Projector to IR camera baseline along the depth frame's +x [m].
  double baseline_m = 0.075;
  // Disparity quantisation [1/px]: the device reports disparity in 1/8 pixel.
  double disparity_subpixels = 8.0;
  // Raw 11-bit disparity: raw = disparity_offset - subpixels * f * b / z.
  double disparity_offset = 1090.0;
  // Axial noise sigma_z = a + b (z - c)^2 [m] (Nguyen, Izadi, Lovell 2012), plus the grazing term
  // g / sqrt(z) * theta^2 / (pi/2 - theta)^2.
  double axial_noise_a_m = 0.0012;
  double axial_noise_b = 0.0019;
  double axial_noise_c_m = 0.4;
  double axial_noise_grazing = 0.0001;
  // Correlated depth noise (issue 16), off at 0: noise added to the disparity field before
  // quantisation, as the device's block matching makes it, in place of the per-pixel axial noise
  // above. Its sigma in disparity pixels (one pixel is disparity_subpixels raw levels), and the
  // sigma of the Gaussian kernel that correlates it across neighbouring pixels [px].
  double disparity_noise_px = 0.0;
  double disparity_noise_correlation_px = 1.0;
  // Lateral noise sigma_L = a + b * theta / (pi/2 - theta) [px], visible at depth edges.
  double lateral_noise_a_px = 0.8;
  double lateral_noise_b_px = 0.035;
  // Angles beyond this from the surface normal give no reading [deg].
  double max_incidence_deg = 84.0;
  // Projector shadow fill (issue 16), off at 0: the surface on a shadow's far (left) side keeps
  // its reading this many pixels into the shadow, as the device's block matching carries it [px].
  int shadow_fill_px = 0;
  // Registration gap fill (issue 16), off by default in the sim: a registered pixel that no depth
  // sample landed on, between two readings of one surface, takes the nearer of them
  // (FillRegistrationGaps, core/depth_registration.h), as the device's registered stream has no
  // such gaps. On the robot, a live device's registration fills them; a replay follows its
  // registration file's fill_gaps (hw/kinect_registration.h).
  bool registration_gap_fill = false;
  // RGB sensor: auto-exposure aims at this mean level (0..1) up to max_gain; shot noise grows with
  // signal, read noise with gain.
  double rgb_target_level = 0.45;
  double rgb_max_gain = 2.0;
  double rgb_shot_noise = 0.012;
  double rgb_read_noise = 0.004;
  double rgb_gamma = 2.2;
  // Turns every sensor effect off: exact depth, no noise, no shadows, no range cut.
  bool ideal = false;

  // The effects fitted to the real Kinect captures of mOSD (docs/kinect_model.md, "The simulated
  // Kinect against the real one"), off by default until the models and the detection table are
  // regenerated with them: correlated disparity noise 0.05 px over 1.2 px in place of the axial
  // and lateral noise, the shadow fill of 3 px and the registration gap fill. A world asks for
  // them with `kinect: {profile: mosd_fitted}`; keys given beside it override.
  void ApplyMosdFittedProfile();

  double MinRangeM() const { return near_mode ? near_min_range_m : min_range_m; }
  double MaxRangeM() const { return near_mode ? near_max_range_m : max_range_m; }

  // Error names the field (as the world file's kinect keys spell it) and the rule it broke:
  // "max_incidence_deg: must be in (0, 90], got 95".
  bool IsValid(std::string* error) const;
};

// Reads `kinect:` overrides into `params` (keys as the members above) and checks them with
// KinectParams::IsValid; unknown keys and broken rules throw InputError naming the file and key.
void ReadKinectParams(const YamlReader& reader, KinectParams* params);

}  // namespace cogrec::sim
