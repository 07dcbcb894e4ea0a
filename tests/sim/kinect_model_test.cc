// The Kinect v1 effects, each measured on a rendered frame against the model's formulas.
#include "sim/kinect_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "tests/sim/render_rig.h"

#include "core/input_error.h"

namespace cogrec::sim {
namespace {

using testing::BoxInView;

class KinectModelTest : public ::testing::Test {
 protected:
  KinectModelTest() : renderer_(GlContextKind::kOsmesa, 640, 480) {}

  // A fronto-parallel wall at depth z, large enough to fill the view.
  void RenderWall(double z_m) {
    testing::SetUpRig(&renderer_, {BoxInView{{0, 0, z_m + 0.005}, {20, 20, 0.01}}});
    testing::RenderDepthAndProjector(&renderer_, kinect_, &depth_view_, &projector_view_);
  }

  void MakeDepth(const KinectModel& kinect, std::uint64_t seed = 1) {
    kinect.MakeDepth(depth_view_, projector_view_, seed, &raw_, &depth_m_);
  }

  Renderer renderer_;
  KinectModel kinect_{KinectParams{}};
  RenderImages depth_view_, projector_view_;
  std::vector<std::uint16_t> raw_;
  std::vector<float> depth_m_;
};

// Params built in code, which no world loader checked, are checked by the model itself.
TEST(KinectModelParams, InvalidParamsThrowNamingTheField) {
  KinectParams params;
  params.max_incidence_deg = 95.0;
  try {
    KinectModel kinect(params);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("KinectParams.max_incidence_deg"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(KinectModel{KinectParams{}});
}

TEST_F(KinectModelTest, PlaneRendersToItsDepthWithinOneQuantisationStep) {
  for (double z : {1.0, 2.0, 3.0}) {
    RenderWall(z);
    MakeDepth(kinect_);
    double mean = 0, sigma = 0;
    std::size_t n = 0;
    testing::MeanAndSigma(depth_m_, testing::CentreWindow(640, 480, 100), &mean, &sigma, &n);
    ASSERT_GT(n, 30000u) << "z = " << z;
    EXPECT_NEAR(mean, z, kinect_.QuantisationStepM(z)) << "z = " << z;
  }
}

TEST_F(KinectModelTest, RangeCutRemovesReadingsOutsideTheWorkingRange) {
  const std::vector<std::size_t> window = testing::CentreWindow(640, 480, 100);
  for (double z : {0.3, 0.42, 4.3, 5.0}) {
    RenderWall(z);
    MakeDepth(kinect_);
    double mean = 0, sigma = 0;
    std::size_t n = 0;
    testing::MeanAndSigma(depth_m_, window, &mean, &sigma, &n);
    EXPECT_EQ(n, 0u) << "a wall at " << z << " m must give no reading";
    for (std::size_t i : window) EXPECT_EQ(raw_[i], RgbdFrame::kNoDisparity);
  }
  // The device reads from about 0.46 m (kKinectMinRangeM), not from its specified 0.8 m.
  RenderWall(0.5);
  MakeDepth(kinect_);
  double mean = 0, sigma = 0;
  std::size_t n = 0;
  testing::MeanAndSigma(depth_m_, window, &mean, &sigma, &n);
  EXPECT_GT(n, window.size() * 9 / 10) << "0.5 m is inside the default range";

  KinectParams near_params;
  near_params.near_mode = true;
  RenderWall(0.42);
  MakeDepth(KinectModel(near_params));
  testing::MeanAndSigma(depth_m_, window, &mean, &sigma, &n);
  EXPECT_GT(n, window.size() * 9 / 10) << "near mode reads from 0.4 m";
}

TEST_F(KinectModelTest, QuantisationStepGrowsWithTheSquareOfDepth) {
  // A wall slanted by 60 degrees spans a range of depths; the distinct depth values it reads are
  // the disparity levels, spaced by about z^2 / (8 f b).
  testing::SetUpRig(&renderer_, {BoxInView{{0, 0, 2.0}, {6, 6, 0.01}, 1.0}});
  testing::RenderDepthAndProjector(&renderer_, kinect_, &depth_view_, &projector_view_);
  KinectParams quiet;
  quiet.axial_noise_a_m = quiet.axial_noise_b = quiet.axial_noise_grazing = 0.0;
  MakeDepth(KinectModel(quiet));
  std::set<float> levels;
  for (float z : depth_m_) {
    if (std::isfinite(z)) levels.insert(z);
  }
  ASSERT_GT(levels.size(), 50u);
  int checked = 0;
  for (double z : {1.5, 2.0, 2.5}) {
    auto above = levels.lower_bound(static_cast<float>(z));
    ASSERT_NE(above, levels.end());
    ASSERT_NE(above, levels.begin());
    const double step = *above - *std::prev(above);
    EXPECT_NEAR(step, 0.0031 * z * z, 0.1 * 0.0031 * z * z) << "z = " << z;
    EXPECT_NEAR(step, kinect_.QuantisationStepM(*above), 0.03 * step);
    ++checked;
  }
  EXPECT_EQ(checked, 3);
  EXPECT_NEAR(kinect_.QuantisationStepM(1.0), 0.003, 0.0005);
  EXPECT_NEAR(kinect_.QuantisationStepM(2.0), 0.012, 0.0015);
}

TEST_F(KinectModelTest, AxialNoiseMatchesTheNguyenModelAtThreeDistances) {
  for (double z : {1.0, 2.0, 3.0}) {
    RenderWall(z);
    MakeDepth(kinect_, 42);
    double mean = 0, sigma = 0;
    std::size_t n = 0;
    testing::MeanAndSigma(depth_m_, testing::CentreWindow(640, 480, 120), &mean, &sigma, &n);
    const double expected = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
    EXPECT_NEAR(sigma, expected, 0.2 * expected) << "z = " << z << " over " << n << " pixels";
  }
}

TEST_F(KinectModelTest, ProjectorShadowLiesOnTheProjectorsFarSideWithTheFormulasWidth) {
  // A foreground board at 1 m in front of a wall at 2 m: the projector sits at +x, so the band
  // of missing depth lies just left (-x) of the board, f b (1/z_fg - 1/z_bg) px wide.
  const double z_fg = 1.0, z_bg = 2.0;
  testing::SetUpRig(&renderer_, {BoxInView{{0, 0, z_bg + 0.005}, {20, 20, 0.01}},
                                 BoxInView{{0, 0, z_fg}, {0.3, 0.3, 0.01}}});
  testing::RenderDepthAndProjector(&renderer_, kinect_, &depth_view_, &projector_view_);
  MakeDepth(kinect_);
  const double f = kinect_.params().depth_focal_px;
  const double expected_px = f * kinect_.params().baseline_m * (1.0 / z_fg - 1.0 / z_bg);

  std::vector<int> left_widths, right_widths;
  for (int v = 240 - 60; v < 240 + 60; v += 2) {
    const float* row_ideal = &depth_view_.depth_m[static_cast<std::size_t>(v) * 640];
    const float* row = &depth_m_[static_cast<std::size_t>(v) * 640];
    // Board edges in the ideal image.
    int left_edge = -1, right_edge = -1;
    for (int u = 0; u < 640; ++u) {
      if (row_ideal[u] < 1.5f) {
        if (left_edge < 0) left_edge = u;
        right_edge = u;
      }
    }
    ASSERT_GT(left_edge, 0);
    // Missing readings just outside each edge of the board.
    int left = 0;
    for (int u = left_edge - 1; u >= 0 && !std::isfinite(row[u]); --u) ++left;
    int right = 0;
    for (int u = right_edge + 1; u < 640 && !std::isfinite(row[u]); ++u) ++right;
    left_widths.push_back(left);
    right_widths.push_back(right);
  }
  std::sort(left_widths.begin(), left_widths.end());
  std::sort(right_widths.begin(), right_widths.end());
  const int left_median = left_widths[left_widths.size() / 2];
  const int right_median = right_widths[right_widths.size() / 2];
  EXPECT_NEAR(left_median, expected_px, 2.0) << "shadow band on the projector's far side";
  EXPECT_LE(right_median, 1) << "no band on the projector's side";
}

TEST_F(KinectModelTest, ShadowFillCarriesTheBackgroundIntoTheShadow) {
  // The rig above without lateral jitter, with the wall 2 m away (a 22 px shadow) and 1.15 m away
  // (a 5 to 6 px one): with shadow_fill_px 3 each row's band left of the board loses
  // min(3, half its width) pixels, and the filled pixels read the wall behind, not the board.
  for (const double z_bg : {2.0, 1.15}) {
    SCOPED_TRACE("wall at " + std::to_string(z_bg) + " m");
    const double z_fg = 1.0;
    testing::SetUpRig(&renderer_, {BoxInView{{0, 0, z_bg + 0.005}, {20, 20, 0.01}},
                                   BoxInView{{0, 0, z_fg}, {0.3, 0.3, 0.01}}});
    testing::RenderDepthAndProjector(&renderer_, kinect_, &depth_view_, &projector_view_);
    KinectParams params;
    params.lateral_noise_a_px = 0.0;
    params.lateral_noise_b_px = 0.0;
    MakeDepth(KinectModel(params));
    const std::vector<float> unfilled = depth_m_;
    params.shadow_fill_px = 3;
    MakeDepth(KinectModel(params));
    for (int v = 240 - 60; v < 240 + 60; v += 2) {
      const std::size_t row = static_cast<std::size_t>(v) * 640;
      int left_edge = 0;
      while (left_edge < 640 && !(depth_view_.depth_m[row + left_edge] < z_fg + 0.05)) {
        ++left_edge;
      }
      ASSERT_LT(left_edge, 640);
      auto band = [&](const std::vector<float>& depth) {
        int width = 0;
        for (int u = left_edge - 1; u >= 0 && !std::isfinite(depth[row + u]); --u) ++width;
        return width;
      };
      const int before = band(unfilled);
      ASSERT_GT(before, 3) << "row " << v;
      const int filled = std::min(3, before / 2);
      EXPECT_EQ(band(depth_m_), before - filled) << "row " << v;
      const int first_filled = left_edge - before;
      for (int u = first_filled; u < first_filled + filled; ++u) {
        EXPECT_NEAR(depth_m_[row + u], z_bg, 0.03) << "row " << v << ", column " << u;
      }
    }
  }
}

TEST_F(KinectModelTest, IdealModeShowsNoEffect) {
  KinectParams ideal;
  ideal.ideal = true;
  const KinectModel kinect(ideal);
  // No noise and exact depth on a wall at 2 m; no range cut at 5 m.
  for (double z : {2.0, 5.0}) {
    RenderWall(z);
    MakeDepth(kinect, 7);
    double mean = 0, sigma = 0;
    std::size_t n = 0;
    testing::MeanAndSigma(depth_m_, testing::CentreWindow(640, 480, 100), &mean, &sigma, &n);
    EXPECT_EQ(n, 200u * 200u);
    EXPECT_NEAR(mean, z, 1e-4);
    EXPECT_LT(sigma, 1e-4);
  }
  // No projector shadow beside a foreground board.
  testing::SetUpRig(&renderer_, {BoxInView{{0, 0, 2.005}, {20, 20, 0.01}},
                                 BoxInView{{0, 0, 1.0}, {0.3, 0.3, 0.01}}});
  testing::RenderDepthAndProjector(&renderer_, kinect_, &depth_view_, &projector_view_);
  MakeDepth(kinect);
  std::size_t missing = 0;
  for (float z : depth_m_) missing += !std::isfinite(z);
  EXPECT_EQ(missing, 0u);
}

TEST_F(KinectModelTest, SameSeedSameFrameOtherSeedOtherNoise) {
  RenderWall(2.0);
  std::vector<float> first, second, other;
  MakeDepth(kinect_, 5);
  first = depth_m_;
  MakeDepth(kinect_, 5);
  second = depth_m_;
  MakeDepth(kinect_, 6);
  other = depth_m_;
  EXPECT_EQ(0, std::memcmp(first.data(), second.data(), first.size() * sizeof(float)));
  EXPECT_NE(0, std::memcmp(first.data(), other.data(), first.size() * sizeof(float)));
}

// The correlated disparity noise (off by default): its sigma in disparity, the same at every
// depth, its lag-1 correlation that of a Gaussian kernel (exp(-1 / (4 s^2))), seeded.
TEST_F(KinectModelTest, CorrelatedDisparityNoiseHasItsSigmaAndCorrelation) {
  EXPECT_EQ(KinectParams{}.disparity_noise_px, 0.0);
  KinectParams params;
  params.disparity_noise_px = 0.5;  // large against the 1/8 px quantisation
  params.disparity_noise_correlation_px = 1.2;
  params.lateral_noise_a_px = params.lateral_noise_b_px = 0.0;
  const KinectModel kinect(params);
  RenderWall(1.5);
  MakeDepth(kinect, 3);
  const double sfb = 8.0 * 580.0 * 0.075;
  double sum = 0, sum2 = 0, lag1 = 0;
  int n = 0;
  for (int v = 140; v < 340; ++v) {
    for (int u = 220; u < 420; ++u) {
      // Disparity [px] from the raw value; its deviation from the wall's.
      const double d = (1090.0 - raw_[v * 640 + u]) / 8.0 - sfb / 8.0 / 1.5;
      const double right = (1090.0 - raw_[v * 640 + u + 1]) / 8.0 - sfb / 8.0 / 1.5;
      sum += d, sum2 += d * d, lag1 += d * right, ++n;
    }
  }
  const double sigma = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sigma, std::hypot(0.5, 0.125 / std::sqrt(12.0)), 0.05);
  const double expected_correlation = std::exp(-1.0 / (4.0 * 1.2 * 1.2)) * 0.25 / (0.25 + 0.0013);
  EXPECT_NEAR(lag1 / sum2, expected_correlation, 0.06);
  const std::vector<std::uint16_t> first = raw_;
  MakeDepth(kinect, 3);
  EXPECT_EQ(first, raw_);
  MakeDepth(kinect, 4);
  EXPECT_NE(first, raw_);
}

TEST_F(KinectModelTest, RawDisparityRoundTripsAndMarksNoReading) {
  for (double z : {0.8, 1.3, 2.0, 3.9}) {
    const std::uint16_t raw = kinect_.RawDisparityFromDepth(z);
    ASSERT_LT(raw, 2047);
    EXPECT_NEAR(kinect_.DepthFromRawDisparity(raw), z, kinect_.QuantisationStepM(z));
  }
  EXPECT_EQ(kinect_.RawDisparityFromDepth(0.0), RgbdFrame::kNoDisparity);
  EXPECT_TRUE(std::isnan(kinect_.DepthFromRawDisparity(RgbdFrame::kNoDisparity)));
}

}  // namespace
}  // namespace cogrec::sim
