#include "sim/kinect_params.h"

#include <functional>
#include <sstream>
#include <utility>
#include <vector>

#include "core/yaml_reader.h"

namespace cogrec::sim {
namespace {

std::string Format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// One field's rule: a test of its value and the rule as the message states it.
struct Rule {
  const char* field;
  double value;
  std::function<bool(double)> holds;
  std::string rule;
};

Rule Positive(const char* field, double value) {
  return {field, value, [](double v) { return v > 0.0; }, "must be a positive number"};
}

Rule NonNegative(const char* field, double value) {
  return {field, value, [](double v) { return v >= 0.0; }, "must be zero or positive"};
}

// In (min, max].
Rule InRange(const char* field, double value, double min, double max) {
  return {field, value, [min, max](double v) { return v > min && v <= max; },
          "must be in (" + Format(min) + ", " + Format(max) + "]"};
}

// Above the field `min_field`, whose value is `min`.
Rule Above(const char* field, double value, const char* min_field, double min) {
  return {field, value, [min](double v) { return v > min; },
          std::string("must be greater than ") + min_field + " (" + Format(min) + ")"};
}

}  // namespace

bool KinectParams::IsValid(std::string* error) const {
  const std::vector<Rule> rules = {
      {"width", double(width), [](double v) { return v > 0.0; }, "must be a positive whole number"},
      {"height", double(height), [](double v) { return v > 0.0; },
       "must be a positive whole number"},
      Positive("frame_rate_hz", frame_rate_hz),
      Positive("depth_focal_px", depth_focal_px),
      Positive("rgb_focal_px", rgb_focal_px),
      Positive("min_range_m", min_range_m),
      Positive("max_range_m", max_range_m),
      Above("max_range_m", max_range_m, "min_range_m", min_range_m),
      Positive("near_min_range_m", near_min_range_m),
      Positive("near_max_range_m", near_max_range_m),
      Above("near_max_range_m", near_max_range_m, "near_min_range_m", near_min_range_m),
      Positive("baseline_m", baseline_m),
      Positive("disparity_subpixels", disparity_subpixels),
      // The raw disparity is an 11-bit number.
      InRange("disparity_offset", disparity_offset, 0.0, 2047.0),
      NonNegative("axial_noise_a_m", axial_noise_a_m),
      NonNegative("axial_noise_b", axial_noise_b),
      NonNegative("axial_noise_c_m", axial_noise_c_m),
      NonNegative("axial_noise_grazing", axial_noise_grazing),
      NonNegative("disparity_noise_px", disparity_noise_px),
      InRange("disparity_noise_correlation_px", disparity_noise_correlation_px, 0.0, 10.0),
      NonNegative("lateral_noise_a_px", lateral_noise_a_px),
      NonNegative("lateral_noise_b_px", lateral_noise_b_px),
      InRange("max_incidence_deg", max_incidence_deg, 0.0, 90.0),
      {"shadow_fill_px", double(shadow_fill_px), [](double v) { return v >= 0.0 && v <= 16.0; },
       "must be 0 to 16 pixels"},
      InRange("rgb_target_level", rgb_target_level, 0.0, 1.0),
      {"rgb_max_gain", rgb_max_gain, [](double v) { return v >= 1.0; }, "must be at least 1"},
      NonNegative("rgb_shot_noise", rgb_shot_noise),
      NonNegative("rgb_read_noise", rgb_read_noise),
      Positive("rgb_gamma", rgb_gamma),
  };
  for (const Rule& rule : rules) {
    // NaN fails every rule.
    if (!rule.holds(rule.value)) {
      *error = std::string(rule.field) + ": " + rule.rule + ", got " + Format(rule.value);
      return false;
    }
  }
  return true;
}

void KinectParams::ApplyMosdFittedProfile() {
  disparity_noise_px = 0.05;
  disparity_noise_correlation_px = 1.2;
  lateral_noise_a_px = 0.0;
  lateral_noise_b_px = 0.0;
  shadow_fill_px = 3;
  registration_gap_fill = true;
}

void ReadKinectParams(const YamlReader& reader, KinectParams* params) {
  KinectParams& p = *params;
  // First, so that the keys beside it override what it sets.
  if (reader.Choice("profile", {"default", "mosd_fitted"}, "default") == "mosd_fitted") {
    p.ApplyMosdFittedProfile();
  }
  p.width = reader.Integer("width", p.width);
  p.height = reader.Integer("height", p.height);
  p.frame_rate_hz = reader.Number("frame_rate_hz", p.frame_rate_hz);
  p.depth_focal_px = reader.Number("depth_focal_px", p.depth_focal_px);
  p.rgb_focal_px = reader.Number("rgb_focal_px", p.rgb_focal_px);

  p.near_mode = reader.Bool("near_mode", p.near_mode);
  p.min_range_m = reader.Number("min_range_m", p.min_range_m);
  p.max_range_m = reader.Number("max_range_m", p.max_range_m);
  p.near_min_range_m = reader.Number("near_min_range_m", p.near_min_range_m);
  p.near_max_range_m = reader.Number("near_max_range_m", p.near_max_range_m);

  p.baseline_m = reader.Number("baseline_m", p.baseline_m);
  p.disparity_subpixels = reader.Number("disparity_subpixels", p.disparity_subpixels);
  p.disparity_offset = reader.Number("disparity_offset", p.disparity_offset);

  p.axial_noise_a_m = reader.Number("axial_noise_a_m", p.axial_noise_a_m);
  p.axial_noise_b = reader.Number("axial_noise_b", p.axial_noise_b);
  p.axial_noise_c_m = reader.Number("axial_noise_c_m", p.axial_noise_c_m);
  p.axial_noise_grazing = reader.Number("axial_noise_grazing", p.axial_noise_grazing);
  p.disparity_noise_px = reader.Number("disparity_noise_px", p.disparity_noise_px);
  p.disparity_noise_correlation_px =
      reader.Number("disparity_noise_correlation_px", p.disparity_noise_correlation_px);
  p.lateral_noise_a_px = reader.Number("lateral_noise_a_px", p.lateral_noise_a_px);
  p.lateral_noise_b_px = reader.Number("lateral_noise_b_px", p.lateral_noise_b_px);
  p.max_incidence_deg = reader.Number("max_incidence_deg", p.max_incidence_deg);
  p.shadow_fill_px = reader.Integer("shadow_fill_px", p.shadow_fill_px);
  p.registration_gap_fill = reader.Bool("registration_gap_fill", p.registration_gap_fill);

  p.rgb_target_level = reader.Number("rgb_target_level", p.rgb_target_level);
  p.rgb_max_gain = reader.Number("rgb_max_gain", p.rgb_max_gain);
  p.rgb_shot_noise = reader.Number("rgb_shot_noise", p.rgb_shot_noise);
  p.rgb_read_noise = reader.Number("rgb_read_noise", p.rgb_read_noise);
  p.rgb_gamma = reader.Number("rgb_gamma", p.rgb_gamma);

  p.ideal = reader.Bool("ideal", p.ideal);
  // Before the rules, so that a misspelt key is reported as unknown first.
  reader.Finish();

  std::string error;
  if (!p.IsValid(&error)) {
    // IsValid names the field as the key is spelt: report it under that key.
    const std::size_t colon = error.find(": ");
    reader.Fail(error.substr(0, colon), error.substr(colon + 2));
  }
}

}  // namespace cogrec::sim
