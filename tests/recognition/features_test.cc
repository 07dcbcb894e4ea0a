#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <map>
#include <numbers>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "tests/recognition/ray_cast_scene.h"

#include "core/camera_intrinsics.h"
#include "core/input_error.h"
#include "recognition/colour_features.h"
#include "recognition/feature_models.h"
#include "recognition/front_end.h"
#include "recognition/geometric_features.h"
#include "recognition/sift_features.h"

namespace cogrec::recognition {
namespace {

constexpr double kCell = 0.005;
constexpr double kPi = std::numbers::pi;

// Cell means of surface points, as the octree keeps them: points binned into kCell cubes of the
// plane frame, each cell the mean of its points.
std::vector<Eigen::Vector3d> CellsOf(const std::vector<Eigen::Vector3d>& points) {
  std::map<std::tuple<long, long, long>, std::pair<Eigen::Vector3d, int>> cells;
  for (const Eigen::Vector3d& p : points) {
    auto& [sum, count] = cells[{static_cast<long>(std::floor(p.x() / kCell)),
                                static_cast<long>(std::floor(p.y() / kCell)),
                                static_cast<long>(std::floor(p.z() / kCell))}];
    if (count == 0) sum.setZero();
    sum += p;
    ++count;
  }
  std::vector<Eigen::Vector3d> means;
  for (const auto& [key, cell] : cells) means.push_back(cell.first / cell.second);
  return means;
}

// The top and the four sides of a box standing on the plane, sampled every millimetre, turned by
// yaw about z and moved to centre_xy (off the cell grid, as real objects are).
std::vector<Eigen::Vector3d> BoxSurface(double size_x, double size_y, double size_z, double yaw,
                                        const Eigen::Vector2d& centre_xy) {
  const double step = 0.001;
  std::vector<Eigen::Vector3d> local;
  for (double x = -size_x / 2; x <= size_x / 2 + 1e-9; x += step) {
    for (double y = -size_y / 2; y <= size_y / 2 + 1e-9; y += step)
      local.emplace_back(x, y, size_z);
    for (double z = 0.0; z <= size_z + 1e-9; z += step) {
      local.emplace_back(x, -size_y / 2, z);
      local.emplace_back(x, size_y / 2, z);
    }
  }
  for (double y = -size_y / 2; y <= size_y / 2 + 1e-9; y += step) {
    for (double z = 0.0; z <= size_z + 1e-9; z += step) {
      local.emplace_back(-size_x / 2, y, z);
      local.emplace_back(size_x / 2, y, z);
    }
  }
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (Eigen::Vector3d& p : local) p = R * p + Eigen::Vector3d(centre_xy.x(), centre_xy.y(), 0.0);
  return local;
}

// The top disc and the side of an upright cylinder, sampled about every millimetre.
std::vector<Eigen::Vector3d> CylinderSurface(double diameter, double height,
                                             const Eigen::Vector2d& centre_xy) {
  const double step = 0.001, r = diameter / 2;
  std::vector<Eigen::Vector3d> points;
  for (double x = -r; x <= r; x += step) {
    for (double y = -r; y <= r; y += step) {
      if (x * x + y * y <= r * r) points.emplace_back(centre_xy.x() + x, centre_xy.y() + y, height);
    }
  }
  const int around = static_cast<int>(2 * kPi * r / step);
  for (int a = 0; a < around; ++a) {
    const double angle = 2 * kPi * a / around;
    for (double z = 0.0; z <= height + 1e-9; z += step) {
      points.emplace_back(centre_xy.x() + r * std::cos(angle), centre_xy.y() + r * std::sin(angle),
                          z);
    }
  }
  return points;
}

// Within 5 mm or 5 %.
void ExpectLength(double actual_m, double expected_m, const char* what) {
  EXPECT_LE(std::abs(actual_m - expected_m), std::max(0.005, 0.05 * expected_m))
      << what << ": " << actual_m << " vs " << expected_m;
}
void ExpectWithin5Percent(double actual, double expected, const char* what) {
  EXPECT_LE(std::abs(actual - expected), 0.05 * expected)
      << what << ": " << actual << " vs " << expected;
}

TEST(GeometricFeaturesTest, Box10x6x14) {
  for (const double yaw : {0.0, 0.4, 1.1}) {
    SCOPED_TRACE(yaw);
    const std::vector<Eigen::Vector3d> cells =
        CellsOf(BoxSurface(0.10, 0.06, 0.14, yaw, {0.3137, -0.2071}));
    const GeometricFeatures f = ComputeGeometricFeatures(cells, kCell);
    ExpectLength(f.height_m, 0.14, "height");
    ExpectWithin5Percent(f.top_area_m2, 0.10 * 0.06, "top area");
    ExpectLength(f.top_width_m, 0.06, "top width");
    ExpectLength(f.top_length_m, 0.10, "top length");
    ExpectLength(f.middle_width_m, 0.06, "middle width");
    ExpectWithin5Percent(f.volume_m3, 0.10 * 0.06 * 0.14, "volume");
    EXPECT_LT(f.concave_index, 0.05);
    // The box's corners stick out of the circle of the same area.
    EXPECT_GT(f.circle_surface, 0.1);
    const std::array<double, 9> a = f.AsArray();
    EXPECT_EQ(a[3], a[5]);
  }
}

TEST(GeometricFeaturesTest, Cylinder66x122) {
  const double d = 0.066, h = 0.122;
  const std::vector<Eigen::Vector3d> cells = CellsOf(CylinderSurface(d, h, {-0.1213, 0.0577}));
  const GeometricFeatures f = ComputeGeometricFeatures(cells, kCell);
  ExpectLength(f.height_m, h, "height");
  ExpectWithin5Percent(f.top_area_m2, kPi * d * d / 4, "top area");
  ExpectLength(f.top_width_m, d, "top width");
  ExpectLength(f.top_length_m, d, "top length");
  ExpectLength(f.middle_width_m, d, "middle width");
  ExpectWithin5Percent(f.volume_m3, kPi * d * d / 4 * h, "volume");
  EXPECT_LT(f.concave_index, 0.05);
  EXPECT_LT(f.circle_surface, 0.02);
}

// A flying pixel or two above a rim (the Kinect's mixed depths at an edge) must not set the top:
// with the highest cell as the top, the top layer keeps only the cells within 1 cm of the stray
// one (on the rendered red can, half its lid, which then read as a ring).
TEST(GeometricFeaturesTest, TwoStrayCellsAboveTheTopDoNotMoveIt) {
  const double d = 0.066, h = 0.122;
  std::vector<Eigen::Vector3d> cells = CellsOf(CylinderSurface(d, h, {0.0, 0.0}));
  const GeometricFeatures clean = ComputeGeometricFeatures(cells, kCell);
  cells.push_back({0.03, 0.0, h + 0.012});
  cells.push_back({-0.01, 0.03, h + 0.014});
  const GeometricFeatures f = ComputeGeometricFeatures(cells, kCell);
  EXPECT_NEAR(f.height_m, clean.height_m, 1e-9);
  ExpectWithin5Percent(f.top_area_m2, clean.top_area_m2, "top area");
  EXPECT_LT(f.concave_index, 0.05);
  // Taking the highest cell instead reads the stray one as the top, and the lid drops out of the
  // top layer.
  const GeometricFeatures highest = ComputeGeometricFeatures(cells, kCell, {.top_cell_rank = 1});
  EXPECT_NEAR(highest.height_m, h + 0.014, 1e-9);
  EXPECT_LT(highest.top_area_m2, 0.1 * clean.top_area_m2);
}

TEST(GeometricFeaturesTest, RankedTopSkipsNonFiniteHeightsAndFallsToTheLowest) {
  EXPECT_EQ(RankedTop({0.10, 0.30, 0.20, 0.25}, 3), 0.20);
  EXPECT_EQ(RankedTop({0.10, 0.30}, 3), 0.10);
  EXPECT_EQ(RankedTop({0.10, std::nan(""), 0.30, INFINITY}, 2), 0.10);
  EXPECT_EQ(RankedTop({}, 3), 0.0);
}

TEST(GeometricFeaturesTest, RingTopIsConcave) {
  // A tube: the side wall only, open at the top.
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& p : CylinderSurface(0.08, 0.10, {0.0, 0.0})) {
    if (p.z() < 0.10 - 1e-9) points.push_back(p);
  }
  const GeometricFeatures f = ComputeGeometricFeatures(CellsOf(points), kCell);
  EXPECT_GT(f.concave_index, 0.5);
}

TEST(GeometricFeaturesTest, EmptyAndBadInput) {
  const GeometricFeatures f = ComputeGeometricFeatures(std::vector<Eigen::Vector3d>{}, kCell);
  EXPECT_EQ(f.height_m, 0.0);
  EXPECT_EQ(f.volume_m3, 0.0);
  const std::vector<Eigen::Vector3d> one{{0.0, 0.0, 0.05}};
  EXPECT_THROW(ComputeGeometricFeatures(one, 0.0), InputError);
  EXPECT_THROW(ComputeGeometricFeatures(one, kCell, {.top_layer_cells = -1.0}), InputError);
  EXPECT_THROW(ComputeGeometricFeatures(one, kCell, {.top_cell_rank = 0}), InputError);
  // Fewer cells than the rank: the lowest is the top.
  const std::vector<Eigen::Vector3d> two{{0.0, 0.0, 0.05}, {0.01, 0.0, 0.08}};
  EXPECT_EQ(ComputeGeometricFeatures(two, kCell).height_m, 0.05);
}

// Angle between two hues, wrapping at 2 pi [rad].
double HueDistance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 2 * kPi);
  return std::min(d, 2 * kPi - d);
}

// A 50 x 50 patch of red and blue pixels with a little deterministic noise; blue where is_blue.
struct Patch {
  std::vector<std::array<std::uint8_t, 3>> rgb;
  std::vector<Eigen::Vector2d> uv;
};
template <typename IsBlue>
Patch TwoColourPatch(IsBlue is_blue) {
  Patch patch;
  for (int v = 0; v < 50; ++v) {
    for (int u = 0; u < 50; ++u) {
      const auto noise = static_cast<std::uint8_t>((u * 7 + v * 13) % 21);
      if (is_blue(u, v)) {
        patch.rgb.push_back(
            {noise, static_cast<std::uint8_t>(20 - noise), static_cast<std::uint8_t>(235 + noise)});
      } else {
        patch.rgb.push_back(
            {static_cast<std::uint8_t>(235 + noise), noise, static_cast<std::uint8_t>(20 - noise)});
      }
      patch.uv.emplace_back(u, v);
    }
  }
  return patch;
}

// Blue in a disc of 30 % of the patch around its centre, red around it.
bool CompactBlue(int u, int v) {
  const double r2 = 0.3 * 2500 / kPi;
  return (u - 24.5) * (u - 24.5) + (v - 24.5) * (v - 24.5) <= r2;
}
// Blue on 3 pixels of every 10, spread over the whole patch.
bool ScatteredBlue(int u, int v) { return (u * 3 + v * 7) % 10 < 3; }

TEST(ColourFeaturesTest, TwoColourPatch) {
  const Patch patch = TwoColourPatch(CompactBlue);
  const std::vector<ColourCluster> clusters = ComputeColourFeatures(patch.rgb, patch.uv);
  ASSERT_EQ(clusters.size(), 2u);
  const ColourCluster& red = clusters[0];
  const ColourCluster& blue = clusters[1];
  EXPECT_FALSE(red.achromatic);
  EXPECT_LT(HueDistance(red.mean_hue_rad, 0.0), 5.0 * kPi / 180.0);
  EXPECT_LT(HueDistance(blue.mean_hue_rad, 240.0 * kPi / 180.0), 5.0 * kPi / 180.0);
  EXPECT_GT(red.mean_saturation, 0.85);
  EXPECT_LE(red.mean_saturation, 1.0);
  EXPECT_NEAR(red.pixel_fraction, 0.7, 0.02);
  EXPECT_NEAR(blue.pixel_fraction, 0.3, 0.02);
  // The compact blue disc is less spread than the red around it.
  EXPECT_LT(blue.scattering_index, 0.8);
  EXPECT_GT(red.scattering_index, blue.scattering_index);
  for (const ColourCluster& c : clusters) {
    EXPECT_GE(c.scale, 0.0);
    EXPECT_LT(c.scale, 0.01);  // tight colours
    EXPECT_GE(c.photometric_ratio, 0.0);
    EXPECT_LE(c.photometric_ratio, 1.0);
    EXPECT_GE(c.orientation_rad, 0.0);
    EXPECT_LT(c.orientation_rad, kPi);
  }
}

TEST(ColourFeaturesTest, ScatteredColourHasHigherScatteringIndex) {
  const Patch compact = TwoColourPatch(CompactBlue);
  const Patch scattered = TwoColourPatch(ScatteredBlue);
  const std::vector<ColourCluster> a = ComputeColourFeatures(compact.rgb, compact.uv);
  const std::vector<ColourCluster> b = ComputeColourFeatures(scattered.rgb, scattered.uv);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_NEAR(b[1].pixel_fraction, 0.3, 0.02);
  EXPECT_NEAR(b[1].scattering_index, 1.0, 0.05);
  EXPECT_GT(b[1].scattering_index, a[1].scattering_index + 0.2);
}

TEST(ColourFeaturesTest, ElongatedClusterScaleOrientationAndRatio) {
  // Saturation 0.5 .. 1 at hue 0: spread along the a axis only.
  std::vector<std::array<std::uint8_t, 3>> rgb;
  std::vector<Eigen::Vector2d> uv;
  for (int i = 0; i < 200; ++i) {
    const auto low = static_cast<std::uint8_t>(i % 2 == 0 ? 0 : 127);
    rgb.push_back({255, low, low});
    uv.emplace_back(i % 20, i / 20);
  }
  const std::vector<ColourCluster> clusters =
      ComputeColourFeatures(rgb, uv, {.max_cluster_rms = 1.0});
  ASSERT_EQ(clusters.size(), 1u);
  // Saturations 1 and 0.502 in equal numbers: variance (0.498 / 2)^2 along a, none along b.
  EXPECT_NEAR(clusters[0].scale, 0.249 * 0.249, 1e-3);
  EXPECT_NEAR(std::min(clusters[0].orientation_rad, kPi - clusters[0].orientation_rad), 0.0, 1e-6);
  EXPECT_NEAR(clusters[0].photometric_ratio, 0.0, 1e-6);
  EXPECT_NEAR(clusters[0].mean_saturation, 0.751, 2e-3);
  EXPECT_DOUBLE_EQ(clusters[0].pixel_fraction, 1.0);
}

TEST(ColourFeaturesTest, GreyPixelsFormAnAchromaticCluster) {
  Patch patch = TwoColourPatch(CompactBlue);
  // The left fifth turns grey.
  for (std::size_t i = 0; i < patch.rgb.size(); ++i) {
    if (patch.uv[i].x() < 10) patch.rgb[i] = {128, 128, 130};
  }
  const std::vector<ColourCluster> clusters = ComputeColourFeatures(patch.rgb, patch.uv);
  int achromatic = 0;
  for (const ColourCluster& c : clusters) {
    if (!c.achromatic) continue;
    ++achromatic;
    EXPECT_NEAR(c.pixel_fraction, 0.2, 0.02);
    EXPECT_LT(c.mean_saturation, 0.05);
  }
  EXPECT_EQ(achromatic, 1);
  EXPECT_EQ(clusters.size(), 3u);
}

TEST(ColourFeaturesTest, DeterministicAndRejectsBadInput) {
  const Patch patch = TwoColourPatch(ScatteredBlue);
  const std::vector<ColourCluster> a = ComputeColourFeatures(patch.rgb, patch.uv);
  const std::vector<ColourCluster> b = ComputeColourFeatures(patch.rgb, patch.uv);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].AsArray(), b[i].AsArray());
  EXPECT_TRUE(ComputeColourFeatures(std::vector<std::array<std::uint8_t, 3>>{},
                                    std::vector<Eigen::Vector2d>{})
                  .empty());
  EXPECT_THROW(ComputeColourFeatures(patch.rgb, std::vector<Eigen::Vector2d>{}), InputError);
  EXPECT_THROW(ComputeColourFeatures(patch.rgb, patch.uv, {.max_clusters = 0}), InputError);
}

// A 160 x 120 grey image with two patches of random 4 x 4 px blocks: [20, 70) x [30, 80) and
// [100, 150) x [30, 80) (columns x rows).
OrganizedCloud TexturedImage() {
  OrganizedCloud cloud;
  cloud.width = 160;
  cloud.height = 120;
  cloud.rgb.assign(3 * 160 * 120, 128);
  std::uint32_t state = 12345;
  std::map<std::pair<int, int>, std::uint8_t> blocks;
  for (int v = 30; v < 80; ++v) {
    for (int u = 0; u < 160; ++u) {
      if (!((u >= 20 && u < 70) || (u >= 100 && u < 150))) continue;
      auto [it, fresh] = blocks.try_emplace({u / 4, v / 4}, 0);
      if (fresh) {
        state = state * 1664525u + 1013904223u;
        it->second = static_cast<std::uint8_t>(state >> 24);
      }
      for (int ch = 0; ch < 3; ++ch) cloud.rgb[3 * (v * 160 + u) + ch] = it->second;
    }
  }
  return cloud;
}

std::vector<int> RectanglePixels(int u0, int u1, int v0, int v1) {
  std::vector<int> pixels;
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) pixels.push_back(v * 160 + u);
  }
  return pixels;
}

TEST(SiftFeaturesTest, KeypointsOnlyInsideTheMask) {
  const OrganizedCloud image = TexturedImage();
  const SiftFeatures f = ComputeSiftFeatures(image, RectanglePixels(20, 70, 30, 80));
  EXPECT_GE(f.count(), 10);
  ASSERT_EQ(f.descriptors.rows(), f.count());
  for (const Eigen::Vector2f& uv : f.keypoints_uv) {
    EXPECT_GE(uv.x(), 19.0f);
    EXPECT_LT(uv.x(), 71.0f);
    EXPECT_GE(uv.y(), 29.0f);
    EXPECT_LT(uv.y(), 81.0f);
  }
  EXPECT_GT(f.descriptors.norm(), 0.0f);
}

TEST(SiftFeaturesTest, NoKeypointsOnAFlatMaskOrNoMask) {
  const OrganizedCloud image = TexturedImage();
  EXPECT_EQ(ComputeSiftFeatures(image, RectanglePixels(10, 150, 90, 120)).count(), 0);
  EXPECT_EQ(ComputeSiftFeatures(image, std::vector<int>{}).count(), 0);
  const std::vector<int> outside{160 * 120};
  EXPECT_THROW(ComputeSiftFeatures(image, outside), InputError);
  EXPECT_THROW(ComputeSiftFeatures(OrganizedCloud{}, RectanglePixels(0, 1, 0, 1)), InputError);
}

TEST(FeatureModelsTest, GaussianLikelihood) {
  const GaussianModel m{.mean = 0.14, .sigma = 0.01};
  EXPECT_DOUBLE_EQ(m.Likelihood(0.14), 1.0);
  EXPECT_NEAR(m.Likelihood(0.15), std::exp(-0.5), 1e-12);
  EXPECT_DOUBLE_EQ(m.Likelihood(1.0), kLikelihoodFloor);
}

TEST(FeatureModelsTest, ColourLikelihoodMatchesBestClusterAndWrapsHue) {
  ColourCluster red{.mean_hue_rad = 0.05, .mean_saturation = 0.9, .pixel_fraction = 1.0};
  const ColourModel model{.views = {{red}}};
  EXPECT_DOUBLE_EQ(model.Likelihood({red}), 1.0);
  // Hue 2 pi - 0.05 is 0.1 rad from 0.05: d^2 = (0.1 / sigma_hue)^2.
  ColourCluster wrapped = red;
  wrapped.mean_hue_rad = 2 * kPi - 0.05;
  const double z = 0.1 / model.sigmas[0];
  EXPECT_NEAR(model.Likelihood({wrapped}), std::exp(-0.5 * z * z), 1e-9);
  // The best of several measured clusters counts.
  ColourCluster blue = red;
  blue.mean_hue_rad = 4.19;
  EXPECT_DOUBLE_EQ(model.Likelihood({blue, red}), 1.0);
  EXPECT_DOUBLE_EQ(model.Likelihood({blue}), kLikelihoodFloor);
  ColourCluster grey = red;
  grey.achromatic = true;
  EXPECT_DOUBLE_EQ(model.Likelihood({grey}), kLikelihoodFloor);
  EXPECT_DOUBLE_EQ(model.Likelihood({}), 0.5);
  EXPECT_DOUBLE_EQ(ColourModel{}.Likelihood({red}), 0.5);
}

ObjectModel SiftOnlyModel(const std::string& name, const SiftDescriptors& bank) {
  ObjectModel model;
  model.name = name;
  model.sift.bank = bank;
  return model;
}

// Vote rates for every object with a bank: half of its descriptors vote for itself, `elsewhere`
// for the other objects (shared equally), the rest for none.
ObjectModelSet WithVoteRates(ObjectModelSet set, double elsewhere = 0.1) {
  const std::size_t n = set.objects.size();
  for (std::size_t i = 0; i < n; ++i) {
    ObjectModel& o = set.objects[i];
    if (o.sift.bank.rows() == 0) continue;
    o.sift.vote_rates.assign(n + 1, elsewhere / static_cast<double>(n - 1));
    o.sift.vote_rates[i] = 0.5;
    o.sift.vote_rates[n] = 0.5 - elsewhere;
  }
  return set;
}

TEST(FeatureModelsTest, SiftDescriptorsVoteForTheObjectWhoseBankMatches) {
  const OrganizedCloud image = TexturedImage();
  const SiftFeatures left = ComputeSiftFeatures(image, RectanglePixels(20, 70, 30, 80));
  const SiftFeatures right = ComputeSiftFeatures(image, RectanglePixels(100, 150, 30, 80));
  ASSERT_GE(left.count(), 10);
  ASSERT_GE(right.count(), 10);
  const ObjectModelSet models = WithVoteRates({{SiftOnlyModel("left", left.descriptors),
                                                SiftOnlyModel("right", right.descriptors),
                                                SiftOnlyModel("plain", SiftDescriptors())}});
  const std::vector<double> l = SiftLikelihoods(models, left);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_DOUBLE_EQ(l[0], 1.0);
  // Each of the (at least 10) votes for left is 0.05 / 0.5 as likely under right.
  EXPECT_DOUBLE_EQ(l[1], kLikelihoodFloor);
  // No bank: no evidence either way.
  EXPECT_DOUBLE_EQ(l[2], 0.5);
  const std::vector<double> r = SiftLikelihoods(models, right);
  EXPECT_DOUBLE_EQ(r[1], 1.0);
  EXPECT_DOUBLE_EQ(r[0], kLikelihoodFloor);
  EXPECT_EQ(SiftLikelihoods(models, SiftFeatures{}), std::vector<double>(3, 0.5));
  // One bank alone leaves no rival for the ratio test.
  const ObjectModelSet alone = WithVoteRates(
      {{SiftOnlyModel("left", left.descriptors), SiftOnlyModel("plain", SiftDescriptors())}});
  EXPECT_EQ(SiftLikelihoods(alone, left), std::vector<double>(2, 0.5));
}

// SIFT describes a keypoint with two dominant orientations twice: one image structure, one vote.
TEST(FeatureModelsTest, DescriptorsAtOneKeypointVoteOnce) {
  const std::vector<int> votes = {0, 0, 1, -1, -1};
  const std::vector<Eigen::Vector2f> at = {{5, 5}, {5, 5}, {5, 5}, {7, 5}, {7, 5}};
  EXPECT_EQ(SiftVoteCounts(votes, at, 2), (std::vector<int>{1, 1, 1}));
  const std::vector<Eigen::Vector2f> apart = {{1, 5}, {2, 5}, {3, 5}, {4, 5}, {5, 5}};
  EXPECT_EQ(SiftVoteCounts(votes, apart, 2), (std::vector<int>{2, 1, 2}));
}

// Descriptors that two objects share are no evidence for either: matched bank by bank, each
// would take every vote.
TEST(FeatureModelsTest, SiftDescriptorsSharedByTwoObjectsVoteForNeither) {
  const OrganizedCloud image = TexturedImage();
  const SiftFeatures left = ComputeSiftFeatures(image, RectanglePixels(20, 70, 30, 80));
  const SiftFeatures right = ComputeSiftFeatures(image, RectanglePixels(100, 150, 30, 80));
  const ObjectModelSet models = WithVoteRates({{SiftOnlyModel("left", left.descriptors),
                                                SiftOnlyModel("left_copy", left.descriptors),
                                                SiftOnlyModel("right", right.descriptors)}});
  const std::vector<double> l = SiftLikelihoods(models, left);
  // Every descriptor votes for none, as likely under each object.
  EXPECT_EQ(l, std::vector<double>(3, 1.0));
  CandidateFeatures measured;
  measured.sift = left;
  const FeatureLikelihoods fused = Likelihoods(models, measured);
  EXPECT_EQ(fused.per_feature[kSiftFeatureRow], l);
}

// The first n of `features`' descriptors at n different keypoint positions (each votes once).
SiftFeatures AtDistinctKeypoints(const SiftFeatures& features, int n) {
  SiftFeatures out;
  out.descriptors.resize(n, 128);
  for (int d = 0; d < features.count() && out.count() < n; ++d) {
    if (std::find(out.keypoints_uv.begin(), out.keypoints_uv.end(), features.keypoints_uv[d]) !=
        out.keypoints_uv.end()) {
      continue;
    }
    out.descriptors.row(out.count()) = features.descriptors.row(d);
    out.keypoints_uv.push_back(features.keypoints_uv[d]);
  }
  out.descriptors.conservativeResize(out.count(), 128);
  return out;
}

// A vote for a rival is evidence against an object in proportion to how often the object's own
// descriptors vote for that rival: print that two objects share costs little.
TEST(FeatureModelsTest, AVoteForARivalCostsWhatTheVoteRatesSay) {
  const OrganizedCloud image = TexturedImage();
  const SiftFeatures left = ComputeSiftFeatures(image, RectanglePixels(20, 70, 30, 80));
  const SiftFeatures right = ComputeSiftFeatures(image, RectanglePixels(100, 150, 30, 80));
  ObjectModelSet models = WithVoteRates(
      {{SiftOnlyModel("left", left.descriptors), SiftOnlyModel("right", right.descriptors)}});
  // Of right's descriptors that vote at all, 0.4 / 0.9 vote for left; of left's, 0.5 / 0.6. Right's
  // vote at all at 0.9, left's at 0.6. So each vote for left is (0.4 / 0.9) / (0.5 / 0.6)
  // (0.9 / 0.6)^w as likely under right as under left.
  models.objects[1].sift.vote_rates = {0.4, 0.5, 0.1};
  // Five of left's descriptors at five keypoint positions: five votes for left.
  const SiftFeatures five = AtDistinctKeypoints(left, 5);
  ASSERT_EQ(five.count(), 5);
  const std::vector<double> l = SiftLikelihoods(models, five);
  EXPECT_DOUBLE_EQ(l[0], 1.0);
  EXPECT_NEAR(l[1], std::pow((0.4 / 0.9) / (0.5 / 0.6) * std::pow(0.9 / 0.6, kSiftVoteOrNoneWeight), 5),
              1e-12);
  // With the default rates ((0.1 / 0.6) / (0.5 / 0.6) per vote) the same votes put right at the
  // floor.
  EXPECT_DOUBLE_EQ(SiftLikelihoods(WithVoteRates(models), five)[0], 1.0);
  EXPECT_DOUBLE_EQ(SiftLikelihoods(WithVoteRates(models), five)[1], kLikelihoodFloor);
}

// Descriptors that vote for no object are weak evidence: as much as the objects' training views
// matched nothing, at kSiftVoteOrNoneWeight (a far, small view finds fewer matches than training
// did).
TEST(FeatureModelsTest, DescriptorsThatVoteForNoObjectAreWeakEvidence) {
  const OrganizedCloud image = TexturedImage();
  const SiftFeatures left = ComputeSiftFeatures(image, RectanglePixels(20, 70, 30, 80));
  const SiftFeatures right = ComputeSiftFeatures(image, RectanglePixels(100, 150, 30, 80));
  // Left's descriptors, which two banks share, vote for none.
  ObjectModelSet models = WithVoteRates({{SiftOnlyModel("left", left.descriptors),
                                          SiftOnlyModel("left_copy", left.descriptors),
                                          SiftOnlyModel("right", right.descriptors)}});
  // The two lefts' training views matched nothing at 0.8, right's at 0.1.
  models.objects[0].sift.vote_rates = {0.1, 0.05, 0.05, 0.8};
  models.objects[1].sift.vote_rates = {0.05, 0.1, 0.05, 0.8};
  models.objects[2].sift.vote_rates = {0.05, 0.05, 0.8, 0.1};
  // Two of them, at two keypoints: two votes for none.
  const SiftFeatures two = AtDistinctKeypoints(left, 2);
  const std::vector<int> counts = SiftVoteCounts(
      SiftVotes(models, {NearestInBank(two.descriptors, left.descriptors),
                         NearestInBank(two.descriptors, left.descriptors),
                         NearestInBank(two.descriptors, right.descriptors)}),
      two.keypoints_uv, 3);
  ASSERT_EQ(counts, (std::vector<int>{0, 0, 0, 2}));
  const std::vector<double> l = SiftLikelihoods(models, two);
  EXPECT_DOUBLE_EQ(l[0], 1.0);
  EXPECT_DOUBLE_EQ(l[1], 1.0);
  // (0.1 / 0.8)^(2 w): 0.125 at w = 0.5, where the plain product of the rates gave 0.016.
  EXPECT_NEAR(l[2], std::pow(0.1 / 0.8, 2 * kSiftVoteOrNoneWeight), 1e-12);
}

// A model centred on measured geometric features, with 1 cm / 10 % sigmas.
ObjectModel ModelOf(const std::string& name, const GeometricFeatures& f) {
  ObjectModel model;
  model.name = name;
  const std::array<double, 9> values = f.AsArray();
  for (int k = 0; k < 9; ++k) {
    model.geometric[k] = {.mean = values[k], .sigma = std::max(0.01, 0.1 * std::abs(values[k]))};
  }
  return model;
}

TEST(FeatureModelsTest, VoteRatesMustBeOnePerObjectAndNoneSummingToOne) {
  ObjectModelSet models{{ModelOf("a", GeometricFeatures{}), ModelOf("b", GeometricFeatures{})}};
  std::string error;
  models.objects[0].sift.vote_rates = {0.5, 0.5};
  EXPECT_FALSE(models.IsValid(&error));
  EXPECT_EQ(error,
            "objects[0].sift.vote_rates: must hold 3 numbers (one per object, then none), got 2");
  models.objects[0].sift.vote_rates = {0.5, 0.0, 0.5};
  EXPECT_FALSE(models.IsValid(&error));
  EXPECT_EQ(error, "objects[0].sift.vote_rates: each must be in (0, 1]");
  models.objects[0].sift.vote_rates = {0.5, 0.2, 0.2};
  EXPECT_FALSE(models.IsValid(&error));
  EXPECT_EQ(error, "objects[0].sift.vote_rates: must sum to 1, got 0.900000");
  models.objects[0].sift.vote_rates = {0.5, 0.2, 0.3};
  EXPECT_TRUE(models.IsValid(&error)) << error;
}

TEST(FeatureModelsTest, LikelihoodsFavourTheMatchingObject) {
  const GeometricFeatures box =
      ComputeGeometricFeatures(CellsOf(BoxSurface(0.10, 0.06, 0.14, 0.3, {0.0, 0.0})), kCell);
  const GeometricFeatures cylinder =
      ComputeGeometricFeatures(CellsOf(CylinderSurface(0.066, 0.122, {0.0, 0.0})), kCell);
  const ObjectModelSet models{{ModelOf("box", box), ModelOf("can", cylinder)}};
  CandidateFeatures measured;
  measured.geometric = box;
  const FeatureLikelihoods l = Likelihoods(models, measured);
  ASSERT_EQ(l.objects, (std::vector<std::string>{"box", "can"}));
  ASSERT_EQ(static_cast<int>(l.per_feature.size()), kFeatureRowCount);
  EXPECT_DOUBLE_EQ(l.per_feature[0][0], 1.0);
  // No colour or SIFT was measured: no evidence either way.
  EXPECT_DOUBLE_EQ(l.per_feature[kColourFeatureRow][0], 0.5);
  EXPECT_DOUBLE_EQ(l.per_feature[kSiftFeatureRow][1], 0.5);
  EXPECT_GT(Posterior(0, l, 0.5), 0.99);
  EXPECT_LT(Posterior(1, l, 0.5), 0.01);
}

TEST(FeatureModelsTest, ModelSetRoundTripsThroughItsFile) {
  const Patch patch = TwoColourPatch(CompactBlue);
  const OrganizedCloud image = TexturedImage();
  ObjectModelSet models;
  ObjectModel& box = models.objects.emplace_back(ModelOf(
      "box", ComputeGeometricFeatures(CellsOf(BoxSurface(0.1, 0.06, 0.14, 0.3, {0, 0})), kCell)));
  box.colour.views.push_back(ComputeColourFeatures(patch.rgb, patch.uv));
  box.colour.views.back().back().achromatic = true;
  box.colour.views.push_back({box.colour.views.front().front()});
  box.colour.sigmas[2] = 0.02;
  box.sift.bank = ComputeSiftFeatures(image, RectanglePixels(20, 70, 30, 80)).descriptors;
  box.sift.ratio = 0.7;
  box.sift.vote_rates = {0.6, 0.1, 0.3};
  models.objects.push_back(ModelOf("empty", GeometricFeatures{}));

  const std::string path = ::testing::TempDir() + "/features_test_models.json";
  WriteObjectModels(models, path);
  const ObjectModelSet read = ReadObjectModels(path);
  ASSERT_EQ(read.names(), models.names());
  for (std::size_t i = 0; i < models.objects.size(); ++i) {
    const ObjectModel& a = models.objects[i];
    const ObjectModel& b = read.objects[i];
    for (int k = 0; k < 9; ++k) {
      EXPECT_EQ(a.geometric[k].mean, b.geometric[k].mean);
      EXPECT_EQ(a.geometric[k].sigma, b.geometric[k].sigma);
    }
    EXPECT_EQ(a.colour.sigmas, b.colour.sigmas);
    ASSERT_EQ(a.colour.views.size(), b.colour.views.size());
    for (std::size_t v = 0; v < a.colour.views.size(); ++v) {
      ASSERT_EQ(a.colour.views[v].size(), b.colour.views[v].size());
      for (std::size_t c = 0; c < a.colour.views[v].size(); ++c) {
        EXPECT_EQ(a.colour.views[v][c].AsArray(), b.colour.views[v][c].AsArray());
        EXPECT_EQ(a.colour.views[v][c].achromatic, b.colour.views[v][c].achromatic);
      }
    }
    EXPECT_EQ(a.sift.ratio, b.sift.ratio);
    EXPECT_EQ(a.sift.vote_rates, b.sift.vote_rates);
    ASSERT_EQ(a.sift.bank.rows(), b.sift.bank.rows());
    EXPECT_TRUE(a.sift.bank == b.sift.bank);
  }
  EXPECT_GT(read.objects[0].sift.bank.rows(), 0);
  EXPECT_NE(read.Find("empty"), nullptr);
  EXPECT_EQ(read.Find("nothing"), nullptr);
}

TEST(FeatureModelsTest, ReadRejectsBadFiles) {
  const std::string path = ::testing::TempDir() + "/features_test_bad.json";
  auto expect_error = [&](const std::string& text, const std::string& fragment) {
    std::ofstream(path) << text;
    try {
      ReadObjectModels(path);
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error("{", "not valid JSON");
  expect_error(R"({"format": "cogrec_object_models", "version": 1})", "objects: missing");
  expect_error(R"({"format": "x", "version": 1, "objects": []})", "format");
  expect_error(R"({"format": "cogrec_object_models", "version": 1, "objects": [], "extra": 1})",
               "extra: unknown key");
  EXPECT_THROW(ReadObjectModels(::testing::TempDir() + "/no_such_models.json"), InputError);

  ObjectModelSet repeated{{ModelOf("a", GeometricFeatures{}), ModelOf("a", GeometricFeatures{})}};
  EXPECT_THROW(WriteObjectModels(repeated, path), InputError);
}

TEST(FeaturesFromFrontEndTest, RayCastBox) {
  // A red box on a 1 m x 1 m grey table top.
  const OrganizedCloud cloud =
      testing::RayCast({testing::AxisBox({-0.05, -0.03, 0.0}, {0.05, 0.03, 0.14}, {220, 30, 30})},
                       {0.25, -0.6, 0.55}, {0.0, 0.0, 0.07}, 0.5)
          .cloud;
  const std::vector<ContextSegments> result = RunFrontEnd(cloud, std::nullopt, CameraIntrinsics{});
  ASSERT_EQ(result.size(), 1u);
  ASSERT_FALSE(result[0].segments.empty());
  const ObjectSegment& segment = result[0].segments[0];

  // The camera sees the top and two sides, so the top layer is whole.
  const GeometricFeatures f =
      ComputeGeometricFeatures(result[0].octree, segment, result[0].context);
  ExpectLength(f.height_m, 0.14, "height");
  ExpectLength(f.top_width_m, 0.06, "top width");
  ExpectLength(f.top_length_m, 0.10, "top length");
  EXPECT_NEAR(f.top_area_m2, 0.006, 0.1 * 0.006);

  const std::vector<ColourCluster> colour = ComputeColourFeatures(cloud, segment);
  ASSERT_FALSE(colour.empty());
  EXPECT_LT(HueDistance(colour[0].mean_hue_rad, 0.0), 5.0 * kPi / 180.0);
  EXPECT_GT(colour[0].pixel_fraction, 0.9);
}

}  // namespace
}  // namespace cogrec::recognition
