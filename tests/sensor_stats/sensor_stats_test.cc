// The sensor statistics on synthetic depth images whose answer is known: quantised planes, noise
// with and without correlation, a hole, a shadow and a flying pixel.
#include "sensor_stats/sensor_stats.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/input_error.h"

namespace cogrec::sensor_stats {
namespace {

constexpr int kW = 640, kH = 480;

DepthImage Flat(double z_m) {
  DepthImage image;
  image.source = "synthetic";
  image.depth_m.assign(kW * kH, static_cast<float>(z_m));
  return image;
}

// The bin of depth z in the default params (a copy: the stats are often a temporary).
RangeBinStats BinAt(const SensorStats& stats, double z_m) {
  for (const RangeBinStats& bin : stats.bins) {
    if (z_m >= bin.lo_m && z_m < bin.hi_m) return bin;
  }
  ADD_FAILURE() << "no bin holds " << z_m;
  return stats.bins.front();
}

SensorStats Measure(const DepthImage& image) {
  SensorStatsAccumulator accumulator;
  accumulator.Add(image);
  return accumulator.Finish();
}

TEST(SensorStats, DepthStepIsTheGapBetweenLevels) {
  // A plane sloping in depth from 1.05 to 1.21 m, quantised to 4 mm levels.
  DepthImage image = Flat(1.0);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const double z = 1.05 + 0.15 * v / kH + 0.00001 * u;
      image.depth_m[v * kW + u] = static_cast<float>(std::round(z / 0.004) * 0.004);
    }
  }
  const RangeBinStats bin = BinAt(Measure(image), 1.1);
  EXPECT_NEAR(bin.depth_step_m, 0.004, 1e-6);
  EXPECT_EQ(bin.pixels, kW * kH);
}

TEST(SensorStats, IndependentNoiseIsUncorrelatedAndSmoothedNoiseIsNot) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.002);
  DepthImage white = Flat(1.1), smooth = Flat(1.1);
  std::vector<double> n(kW * kH);
  for (double& x : n) x = noise(rng);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const int i = v * kW + u;
      white.depth_m[i] = static_cast<float>(1.1 + n[i]);
      // A 3 x 3 box filter: neighbours share 6 of 9 samples, correlation 2/3 at lag 1.
      double sum = 0.0;
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          sum += n[std::clamp(v + dv, 0, kH - 1) * kW + std::clamp(u + du, 0, kW - 1)];
        }
      }
      smooth.depth_m[i] = static_cast<float>(1.1 + sum / 3.0);
    }
  }
  const RangeBinStats white_bin = BinAt(Measure(white), 1.1);
  EXPECT_NEAR(white_bin.plane_residual_m, 0.002, 0.0002);
  EXPECT_LT(std::abs(white_bin.neighbour_correlation), 0.05);
  EXPECT_LT(white_bin.correlation_length_px, 1.0);
  const RangeBinStats smooth_bin = BinAt(Measure(smooth), 1.1);
  EXPECT_NEAR(smooth_bin.plane_residual_m, 0.002, 0.0003);
  // The window's plane fit takes a little of the correlation away.
  EXPECT_NEAR(smooth_bin.neighbour_correlation, 2.0 / 3.0, 0.08);
  EXPECT_GT(smooth_bin.correlation_length_px, 1.5);
}

TEST(SensorStats, AHoleInAPlaneCountsAndTheImageBorderDoesNot) {
  DepthImage image = Flat(1.3);
  image.depth_m[200 * kW + 300] = NAN;
  image.depth_m[200 * kW + 301] = NAN;
  image.depth_m[0] = NAN;  // touches the border: not a hole on a surface
  const RangeBinStats bin = BinAt(Measure(image), 1.3);
  EXPECT_EQ(bin.hole_pixels, 2);
  EXPECT_NEAR(bin.HoleFraction(), 2.0 / (kW * kH - 1), 1e-9);
}

TEST(SensorStats, ShadowIsMeasuredAgainstTheBaselinePrediction) {
  // A box at 1.0 m before a wall at 1.5 m, its left side shadowed by 5 px.
  DepthImage image = Flat(1.5);
  for (int v = 100; v < 300; ++v) {
    for (int u = 300; u < 400; ++u) image.depth_m[v * kW + u] = 1.0f;
    for (int u = 295; u < 300; ++u) image.depth_m[v * kW + u] = NAN;
  }
  const SensorStats stats = Measure(image);
  const double predicted = 525.0 * 0.075 * (1.0 / 1.0 - 1.0 / 1.5);
  int bins_with_edges = 0;
  for (const ShadowBinStats& bin : stats.shadows) {
    if (bin.edges == 0) continue;
    ++bins_with_edges;
    EXPECT_EQ(bin.edges, 200);
    EXPECT_NEAR(bin.mean_predicted_px, predicted, 1e-4);
    EXPECT_DOUBLE_EQ(bin.mean_measured_px, 5.0);
  }
  EXPECT_EQ(bins_with_edges, 1);
  // The shadowed band is no hole on a surface: too large, and its ring spans the jump.
  EXPECT_EQ(BinAt(stats, 1.0).hole_pixels + BinAt(stats, 1.5).hole_pixels, 0);
}

TEST(SensorStats, FlyingPixelsArePerEdgePixel) {
  // A box at 1.0 m before a wall at 1.5 m; one pixel of its right edge reads 1.25 m.
  DepthImage image = Flat(1.5);
  for (int v = 100; v < 300; ++v) {
    for (int u = 300; u < 400; ++u) image.depth_m[v * kW + u] = 1.0f;
  }
  image.depth_m[200 * kW + 400] = 1.25f;
  const SensorStats stats = Measure(image);
  const RangeBinStats& bin = BinAt(stats, 1.0);
  EXPECT_EQ(bin.flying_pixels, 1);
  // The box's outline: 2 x 200 + 2 x 100 less the 4 corners counted once, all at 1.0 m.
  EXPECT_EQ(bin.edge_pixels, 2 * 200 + 2 * 100 - 4);
  EXPECT_NEAR(bin.FlyingPer100EdgePx(), 100.0 / 596, 1e-9);
}

TEST(SensorStats, BorderIsTheBandOfNearlyEmptyLinesOnEachSide) {
  // 64 empty columns on the right, 3 empty rows at the top; one stray reading in a band column
  // (under 1 % of its 480 pixels) leaves the band whole. The set's figure is the median of its
  // images'.
  DepthImage banded = Flat(1.0);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      if (u >= kW - 64 || v < 3) banded.depth_m[v * kW + u] = NAN;
    }
  }
  banded.depth_m[200 * kW + (kW - 10)] = 1.0f;
  SensorStatsAccumulator accumulator;
  accumulator.Add(banded);
  SensorStats one = accumulator.Finish();
  EXPECT_EQ(one.border.right_px, 64);
  EXPECT_EQ(one.border.top_px, 3);
  EXPECT_EQ(one.border.left_px, 0);
  EXPECT_EQ(one.border.bottom_px, 0);
  accumulator.Add(banded);
  accumulator.Add(Flat(1.0));
  const SensorStats three = accumulator.Finish();
  EXPECT_EQ(three.border.right, (std::vector<int>{64, 64, 0}));
  EXPECT_EQ(three.border.right_px, 64);  // the median of three
}

TEST(SensorStats, ImageOfTheWrongSizeIsAnInputError) {
  DepthImage image = Flat(1.0);
  image.depth_m.resize(100);
  SensorStatsAccumulator accumulator;
  EXPECT_THROW(accumulator.Add(image), InputError);
  SensorStatsParams params;
  params.max_lag_px = params.window_px;
  std::string error;
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_EQ(error.rfind("max_lag_px", 0), 0u) << error;
}

}  // namespace
}  // namespace cogrec::sensor_stats
