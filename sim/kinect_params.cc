#include "sim/kinect_params.h"

#include <sstream>

#include "core/yaml_reader.h"

namespace cogrec::sim {
namespace {

std::string Format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

int PositiveInteger(const YamlReader& reader, const std::string& key, int fallback) {
  const int value = reader.Integer(key, fallback);
  if (value <= 0) reader.Fail(key, "must be a positive whole number, got " + std::to_string(value));
  return value;
}

// A number in (min, max].
double InRange(const YamlReader& reader, const std::string& key, double fallback, double min,
               double max) {
  const double value = reader.Number(key, fallback);
  if (!(value > min && value <= max)) {
    reader.Fail(key, "must be in (" + Format(min) + ", " + Format(max) + "], got " + Format(value));
  }
  return value;
}

void RequireLess(const YamlReader& reader, const std::string& min_key, double min,
                 const std::string& max_key, double max) {
  if (!(min < max)) {
    reader.Fail(max_key, "must be greater than " + min_key + " (" + Format(min) + "), got " +
                             Format(max));
  }
}

}  // namespace

void ReadKinectParams(const YamlReader& reader, KinectParams* params) {
  KinectParams& p = *params;
  p.width = PositiveInteger(reader, "width", p.width);
  p.height = PositiveInteger(reader, "height", p.height);
  p.frame_rate_hz = reader.PositiveNumber("frame_rate_hz", p.frame_rate_hz);
  p.depth_focal_px = reader.PositiveNumber("depth_focal_px", p.depth_focal_px);
  p.rgb_focal_px = reader.PositiveNumber("rgb_focal_px", p.rgb_focal_px);

  p.near_mode = reader.Bool("near_mode", p.near_mode);
  p.min_range_m = reader.PositiveNumber("min_range_m", p.min_range_m);
  p.max_range_m = reader.PositiveNumber("max_range_m", p.max_range_m);
  p.near_min_range_m = reader.PositiveNumber("near_min_range_m", p.near_min_range_m);
  p.near_max_range_m = reader.PositiveNumber("near_max_range_m", p.near_max_range_m);

  p.baseline_m = reader.PositiveNumber("baseline_m", p.baseline_m);
  p.disparity_subpixels = reader.PositiveNumber("disparity_subpixels", p.disparity_subpixels);
  // The raw disparity is an 11-bit number.
  p.disparity_offset = InRange(reader, "disparity_offset", p.disparity_offset, 0.0, 2047.0);

  p.axial_noise_a_m = reader.NonNegativeNumber("axial_noise_a_m", p.axial_noise_a_m);
  p.axial_noise_b = reader.NonNegativeNumber("axial_noise_b", p.axial_noise_b);
  p.axial_noise_c_m = reader.NonNegativeNumber("axial_noise_c_m", p.axial_noise_c_m);
  p.axial_noise_grazing = reader.NonNegativeNumber("axial_noise_grazing", p.axial_noise_grazing);
  p.disparity_noise_px = reader.NonNegativeNumber("disparity_noise_px", p.disparity_noise_px);
  p.disparity_noise_correlation_px =
      InRange(reader, "disparity_noise_correlation_px", p.disparity_noise_correlation_px, 0.0, 10.0);
  p.lateral_noise_a_px = reader.NonNegativeNumber("lateral_noise_a_px", p.lateral_noise_a_px);
  p.lateral_noise_b_px = reader.NonNegativeNumber("lateral_noise_b_px", p.lateral_noise_b_px);
  p.max_incidence_deg =
      InRange(reader, "max_incidence_deg", p.max_incidence_deg, 0.0, 90.0);

  p.rgb_target_level = InRange(reader, "rgb_target_level", p.rgb_target_level, 0.0, 1.0);
  p.rgb_max_gain = reader.Number("rgb_max_gain", p.rgb_max_gain);
  if (p.rgb_max_gain < 1.0) {
    reader.Fail("rgb_max_gain", "must be at least 1, got " + Format(p.rgb_max_gain));
  }
  p.rgb_shot_noise = reader.NonNegativeNumber("rgb_shot_noise", p.rgb_shot_noise);
  p.rgb_read_noise = reader.NonNegativeNumber("rgb_read_noise", p.rgb_read_noise);
  p.rgb_gamma = reader.PositiveNumber("rgb_gamma", p.rgb_gamma);

  p.ideal = reader.Bool("ideal", p.ideal);
  reader.Finish();

  // After Finish, so that a misspelt range key is reported as unknown first.
  RequireLess(reader, "min_range_m", p.min_range_m, "max_range_m", p.max_range_m);
  RequireLess(reader, "near_min_range_m", p.near_min_range_m, "near_max_range_m",
              p.near_max_range_m);
}

}  // namespace cogrec::sim
