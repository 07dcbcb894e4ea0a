// KinectParams::IsValid: each rule, its message naming the field and the rule, the defaults valid.
#include "sim/kinect_params.h"

#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

namespace cogrec::sim {
namespace {

// The IsValid message for the defaults changed by `change`, or "" when they stay valid.
std::string ErrorOf(const std::function<void(KinectParams*)>& change) {
  KinectParams params;
  change(&params);
  std::string error;
  return params.IsValid(&error) ? "" : error;
}

TEST(KinectParamsTest, DefaultsAndNearModeAreValid) {
  EXPECT_EQ(ErrorOf([](KinectParams*) {}), "");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->near_mode = true; }), "");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->ideal = true; }), "");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->disparity_noise_px = 0.05; }), "");
}

TEST(KinectParamsTest, EachRuleNamesItsField) {
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->width = 0; }),
            "width: must be a positive whole number, got 0");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->height = -480; }),
            "height: must be a positive whole number, got -480");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->depth_focal_px = 0.0; }),
            "depth_focal_px: must be a positive number, got 0");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->max_range_m = 0.4; }),
            "max_range_m: must be greater than min_range_m (0.45), got 0.4");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->near_min_range_m = 3.5; }),
            "near_max_range_m: must be greater than near_min_range_m (3.5), got 3");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->disparity_offset = 2048.0; }),
            "disparity_offset: must be in (0, 2047], got 2048");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->axial_noise_b = -1.0; }),
            "axial_noise_b: must be zero or positive, got -1");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->disparity_noise_correlation_px = 0.0; }),
            "disparity_noise_correlation_px: must be in (0, 10], got 0");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->max_incidence_deg = 95.0; }),
            "max_incidence_deg: must be in (0, 90], got 95");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->rgb_target_level = 0.0; }),
            "rgb_target_level: must be in (0, 1], got 0");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->rgb_max_gain = 0.5; }),
            "rgb_max_gain: must be at least 1, got 0.5");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->rgb_gamma = -2.2; }),
            "rgb_gamma: must be a positive number, got -2.2");
}

TEST(KinectParamsTest, NotANumberBreaksEveryRule) {
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->baseline_m = NAN; }),
            "baseline_m: must be a positive number, got nan");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->lateral_noise_a_px = NAN; }),
            "lateral_noise_a_px: must be zero or positive, got nan");
  EXPECT_EQ(ErrorOf([](KinectParams* p) { p->max_incidence_deg = NAN; }),
            "max_incidence_deg: must be in (0, 90], got nan");
}

}  // namespace
}  // namespace cogrec::sim
