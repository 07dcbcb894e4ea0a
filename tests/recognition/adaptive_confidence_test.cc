// Adaptive confidence (recognition issue 3, item 8): the light measured from image noise through
// the camera's auto-exposure, the depth noise at the object's range, and the confidences they
// give each feature.
#include "recognition/adaptive_confidence.h"

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/input_error.h"

namespace cogrec::recognition {
namespace {

constexpr int kWidth = 640, kHeight = 480;

// A flat scene of linear radiance `radiance` (left half) and radiance / 4 (right half) seen by
// the modelled camera: auto-exposure gain min(target / mean, max_gain), noise sigma^2 = shot^2 m
// + (read g)^2 on the exposed level m, gamma encoding. Returns the cloud and the true gain.
OrganizedCloud NoisyFlatScene(double radiance, unsigned seed, double* gain_out) {
  const SensorModelParams sensor;
  constexpr double kTarget = 0.45, kMaxGain = 2.0;
  const double mean_radiance = 0.5 * (radiance + radiance / 4.0);
  const double gain = std::min(kTarget / mean_radiance, kMaxGain);
  *gain_out = gain;
  OrganizedCloud cloud;
  cloud.width = kWidth;
  cloud.height = kHeight;
  cloud.p_C.assign(kWidth * kHeight, Eigen::Vector3f(0.0f, 0.0f, 1.0f));
  cloud.rgb.resize(3 * kWidth * kHeight);
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int row = 0; row < kHeight; ++row) {
    for (int col = 0; col < kWidth; ++col) {
      const double m = gain * (col < kWidth / 2 ? radiance : radiance / 4.0);
      const double read = sensor.rgb_read_noise * gain;
      const double sigma = std::sqrt(sensor.rgb_shot_noise * sensor.rgb_shot_noise * m +
                                     read * read);
      for (int c = 0; c < 3; ++c) {
        const double signal = std::clamp(m + sigma * normal(rng), 0.0, 1.0);
        cloud.rgb[3 * (row * kWidth + col) + c] = static_cast<std::uint8_t>(
            std::lround(255.0 * std::pow(signal, 1.0 / sensor.rgb_gamma)));
      }
    }
  }
  return cloud;
}

TEST(AdaptiveConfidenceTest, GainComesBackFromTheImageNoise) {
  // Bright (gain below 1), normal and dim (gain at its limit) scenes.
  for (double radiance : {0.8, 0.4, 0.15, 0.05}) {
    double gain = 0.0;
    const OrganizedCloud cloud = NoisyFlatScene(radiance, 1, &gain);
    const FrameEnvironment env = MeasureFrameEnvironment(cloud);
    EXPECT_NEAR(env.gain, gain, 0.12 * gain) << "radiance " << radiance;
    EXPECT_GT(env.noise_pairs, 100000);
  }
}

TEST(AdaptiveConfidenceTest, IlluminationFallsWithTheSceneRadianceThroughAutoExposure) {
  // Auto-exposure holds the mean level at 0.45 for the first two: only the noise differs.
  double previous = 2.0;
  for (double radiance : {0.8, 0.4, 0.1, 0.03}) {
    double gain = 0.0;
    const FrameEnvironment env = MeasureFrameEnvironment(NoisyFlatScene(radiance, 2, &gain));
    EXPECT_LT(env.illumination, previous) << "radiance " << radiance;
    EXPECT_GE(env.illumination, 0.0);
    EXPECT_LE(env.illumination, 1.0);
    previous = env.illumination;
  }
}

TEST(AdaptiveConfidenceTest, AxialNoiseIsNguyensModel) {
  const SensorModelParams sensor;
  EXPECT_NEAR(sensor.AxialNoiseM(0.4), 0.0012, 1e-12);
  EXPECT_NEAR(sensor.AxialNoiseM(2.4), 0.0012 + 0.0019 * 4.0, 1e-12);
}

TEST(AdaptiveConfidenceTest, DepthStepIsOneDisparitySubpixel) {
  const SensorModelParams sensor;
  // z = f b / d: one 1/8 px step of disparity at 1 m and 2 m.
  const double fb = 580.0 * 0.075;
  EXPECT_NEAR(sensor.DepthStepM(1.0), 1.0 - fb / (fb / 1.0 + 0.125), 2e-5);
  EXPECT_NEAR(sensor.DepthStepM(2.0), 2.0 - fb / (fb / 2.0 + 0.125), 2e-4);
}

TEST(AdaptiveConfidenceTest, GeometricConfidenceFallsWithRange) {
  const AdaptiveConfidenceParams params;
  FrameEnvironment frame;
  double previous = 1.0 + 1e-12;
  for (double z : {1.5, 2.0, 2.5, 3.0, 4.0}) {
    ObjectEnvironment object;
    object.distance_m = z;
    object.depth_noise_m = SensorModelParams().AxialNoiseM(z);
    const auto c = EnvironmentConfidence(frame, object, 0.005, params);
    EXPECT_LT(c[static_cast<int>(Feature::kHeight)], previous) << z << " m";
    previous = c[static_cast<int>(Feature::kHeight)];
    for (int f = 0; f < kGeometricFeatureCount; ++f) EXPECT_EQ(c[f], previous);
    // Range alone leaves the photometric features as they were.
    EXPECT_EQ(c[static_cast<int>(Feature::kSift)], 1.0);
    EXPECT_EQ(c[static_cast<int>(Feature::kColour)], 1.0);
  }
  EXPECT_GT(previous, 0.0);
  // At table range (sigma_z about 2 mm, under half a 5 mm cell) geometry keeps its weight.
  ObjectEnvironment near;
  for (double z : {0.6, 0.9, 1.1}) {
    near.depth_noise_m = SensorModelParams().AxialNoiseM(z);
    EXPECT_EQ(EnvironmentConfidence(frame, near, 0.005, params)[0], 1.0) << z << " m";
  }
  // Half confidence where sigma_z exceeds the free zone by geometric_half_noise_cells cells.
  near.depth_noise_m =
      0.005 * (params.geometric_free_noise_cells + params.geometric_half_noise_cells);
  EXPECT_NEAR(EnvironmentConfidence(frame, near, 0.005, params)[0], 0.5, 1e-12);
}

TEST(AdaptiveConfidenceTest, PhotometricConfidenceFallsInTheDarkAndWithColourSeparation) {
  const AdaptiveConfidenceParams params;
  ObjectEnvironment object;
  object.depth_noise_m = SensorModelParams().AxialNoiseM(1.0);
  FrameEnvironment lit, dark;
  lit.illumination = 1.0;
  dark.illumination = 0.5 * (params.dark_illumination + params.full_illumination);
  const auto c_lit = EnvironmentConfidence(lit, object, 0.005, params);
  const auto c_dark = EnvironmentConfidence(dark, object, 0.005, params);
  for (Feature f : {Feature::kColour, Feature::kSift}) {
    EXPECT_EQ(c_lit[static_cast<int>(f)], 1.0);
    EXPECT_LT(c_dark[static_cast<int>(f)], 0.9);
    EXPECT_GT(c_dark[static_cast<int>(f)], 0.1);
  }
  // The light leaves geometry alone.
  for (int f = 0; f < kGeometricFeatureCount; ++f) EXPECT_EQ(c_dark[f], c_lit[f]);
  dark.illumination = 0.0;
  EXPECT_EQ(EnvironmentConfidence(dark, object, 0.005, params)[static_cast<int>(Feature::kSift)],
            0.0);
  // Colour whose class the noise flips on most pixels loses weight; SIFT does not.
  object.colour_separation = 0.5 * params.full_colour_separation;
  const auto c_flip = EnvironmentConfidence(lit, object, 0.005, params);
  EXPECT_NEAR(c_flip[static_cast<int>(Feature::kColour)], 0.5, 1e-12);
  EXPECT_EQ(c_flip[static_cast<int>(Feature::kSift)], 1.0);
}

TEST(AdaptiveConfidenceTest, DisabledLeavesEveryFeatureAtOne) {
  AdaptiveConfidenceParams params;
  params.enabled = false;
  FrameEnvironment frame;
  frame.illumination = 0.0;
  ObjectEnvironment object;
  object.depth_noise_m = 0.05;
  object.colour_separation = 0.0;
  for (double c : EnvironmentConfidence(frame, object, 0.005, params)) EXPECT_EQ(c, 1.0);
}

TEST(AdaptiveConfidenceTest, ColourSeparationDropsWhenNoiseNearsTheThresholds) {
  // 100 pixels of a saturated red and 100 of a red right on the chromatic threshold.
  OrganizedCloud cloud;
  cloud.width = 200;
  cloud.height = 1;
  cloud.p_C.assign(200, Eigen::Vector3f(0.0f, 0.0f, 1.2f));
  ObjectSegment segment;
  for (int i = 0; i < 200; ++i) {
    const std::uint8_t g = i < 100 ? 40 : 160;  // s = 0.8 or 0.2 at v = 200 / 255
    cloud.rgb.insert(cloud.rgb.end(), {200, g, g});
    segment.pixels.push_back(i);
  }
  FrameEnvironment frame;
  const ObjectEnvironment env = MeasureObjectEnvironment(cloud, segment, frame);
  EXPECT_NEAR(env.distance_m, 1.2, 1e-6);
  EXPECT_NEAR(env.depth_noise_m, SensorModelParams().AxialNoiseM(1.2), 1e-9);
  EXPECT_NEAR(env.colour_separation, 0.5, 1e-12);
  EXPECT_NEAR(env.mean_saturation, 0.5, 1e-3);
}

TEST(AdaptiveConfidenceTest, RejectsBadParams) {
  std::string error;
  AdaptiveConfidenceParams params;
  EXPECT_TRUE(params.IsValid(&error)) << error;
  params.full_illumination = params.dark_illumination;
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_NE(error.find("full_illumination"), std::string::npos) << error;
  SensorModelParams sensor;
  sensor.rgb_read_noise = 0.0;
  EXPECT_FALSE(sensor.IsValid(&error));
  EXPECT_NE(error.find("rgb_read_noise"), std::string::npos) << error;
  EXPECT_THROW(MeasureFrameEnvironment(OrganizedCloud{}, sensor), InputError);
  params = {};
  params.geometric_half_noise_cells = -1.0;
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_NE(error.find("geometric_half_noise_cells"), std::string::npos) << error;
  params = {};
  params.reference_radiance = 0.0;
  EXPECT_THROW(MeasureFrameEnvironment(OrganizedCloud{}, {}, params), InputError);
}

}  // namespace
}  // namespace cogrec::recognition
