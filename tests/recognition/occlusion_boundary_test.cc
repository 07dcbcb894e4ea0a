#include "recognition/occlusion_boundary.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "tests/recognition/ray_cast_scene.h"

#include "recognition/fusion.h"

#include "recognition/front_end.h"

namespace cogrec::recognition {
namespace {

// The segment that covers most of label's pixels, or nullptr.
const ObjectSegment* SegmentOf(const ContextSegments& context, const std::vector<int>& labels,
                               int label) {
  const ObjectSegment* best = nullptr;
  int best_common = 0;
  for (const ObjectSegment& segment : context.segments) {
    int common = 0;
    for (int i : segment.pixels) common += labels[i] == label;
    if (common > best_common) best = &segment, best_common = common;
  }
  return best;
}

TEST(LineOfSightTest, FollowsThePaperConstraints) {
  const double cell = 0.005;
  const Eigen::Vector3d b_C(0.0, 0.0, 1.0);
  // On the line of sight, well in front: a boundary cell.
  LineOfSight los = MeasureLineOfSight(b_C, Eigen::Vector3d(0.005, 0.0, 0.9));
  EXPECT_NEAR(los.d1_m, 0.005, 1e-9);
  EXPECT_NEAR(los.d2_m, std::hypot(0.005, 0.1), 1e-9);
  EXPECT_TRUE(IsOcclusionBoundary(los, cell));
  // Just inside and just outside d1 <= sqrt(2) cell.
  EXPECT_TRUE(IsOcclusionBoundary(MeasureLineOfSight(b_C, {0.0070, 0.0, 0.9}), cell));
  EXPECT_FALSE(IsOcclusionBoundary(MeasureLineOfSight(b_C, {0.0072, 0.0, 0.9}), cell));
  // Too close behind the foreground: d2 < 2 cells.
  EXPECT_FALSE(IsOcclusionBoundary(MeasureLineOfSight(b_C, {0.0, 0.0, 0.991}), cell));
  EXPECT_TRUE(IsOcclusionBoundary(MeasureLineOfSight(b_C, {0.0, 0.0, 0.989}), cell));
  // Behind b is never foreground.
  EXPECT_FALSE(IsOcclusionBoundary(MeasureLineOfSight(b_C, {0.0, 0.0, 1.2}), cell));
}

TEST(ScaleTowardHalfTest, MovesLinearlyTowardOneHalf) {
  EXPECT_EQ(ScaleTowardHalf(0.9, 0.0), 0.5);
  EXPECT_EQ(ScaleTowardHalf(0.1, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(ScaleTowardHalf(0.9, 1.0), 0.9);
  EXPECT_DOUBLE_EQ(ScaleTowardHalf(0.9, 0.5), 0.7);
  EXPECT_DOUBLE_EQ(ScaleTowardHalf(0.2, 0.5), 0.35);
}

TEST(FeatureConfidenceTest, UnoccludedObjectKeepsFullConfidence) {
  const OcclusionSummary none;
  for (int f = 0; f < kFeatureCount; ++f) {
    EXPECT_EQ(FeatureConfidence(static_cast<Feature>(f), none), 1.0)
        << ToString(static_cast<Feature>(f));
  }
  OcclusionSummary top;
  top.side_fraction[static_cast<int>(ImageSide::kTop)] = 1.0;
  EXPECT_EQ(FeatureConfidence(Feature::kHeight, top), 0.0);
  EXPECT_EQ(FeatureConfidence(Feature::kCircleSurface, top), 1.0);
}

class HalfHiddenTarget : public ::testing::Test {
 protected:
  void SetUp() override {
    // The target behind; a taller occluder in front of its left half, as the camera sees it.
    const std::vector<testing::RayCastBox> boxes = {
        testing::AxisBox({-0.06, 0.05, 0.0}, {0.08, 0.15, 0.12}),
        testing::AxisBox({-0.25, -0.20, 0.0}, {0.0, -0.10, 0.36}),
    };
    scene_ = testing::RayCast(boxes, Eigen::Vector3d(0.1, -0.9, 0.7),
                              Eigen::Vector3d(0.0, 0.05, 0.06), 0.5);
    result_ = RunFrontEnd(scene_.cloud, scene_.X_WC, CameraIntrinsics{}, testing::TableAtZeroFrontEnd());
  }

  testing::SyntheticScene scene_;
  std::vector<ContextSegments> result_;
};

TEST_F(HalfHiddenTarget, GetsBoundaryCellsOnTheHiddenSideOnly) {
  ASSERT_EQ(result_.size(), 1u);
  const ContextSegments& context = result_[0];
  const ObjectSegment* target = SegmentOf(context, scene_.labels, 2);
  const ObjectSegment* occluder = SegmentOf(context, scene_.labels, 3);
  ASSERT_NE(target, nullptr);
  ASSERT_NE(occluder, nullptr);
  ASSERT_NE(target, occluder);

  const SegmentOcclusion occlusion =
      FindOcclusionBoundary(scene_.cloud, CameraIntrinsics{}, context.context, context.octree,
                            *target, context.segments);
  ASSERT_GE(occlusion.cells.size(), 5u);
  for (const OcclusionBoundaryCell& cell : occlusion.cells) {
    EXPECT_EQ(cell.side, ImageSide::kLeft) << cell.p_C.transpose();
    EXPECT_EQ(cell.occluder_segment_id, occluder->id);
    EXPECT_LE(cell.d1_m, std::sqrt(2.0) * 0.005 + 1e-9);
    EXPECT_GE(cell.d2_m, 2.0 * 0.005);
  }
  const OcclusionSummary& s = occlusion.summary;
  EXPECT_GT(s.side(ImageSide::kLeft), 0.5);
  EXPECT_EQ(s.side(ImageSide::kRight), 0.0);
  EXPECT_EQ(s.side(ImageSide::kTop), 0.0);
  EXPECT_EQ(s.side(ImageSide::kBottom), 0.0);
  EXPECT_FALSE(s.top_occluded);
  EXPECT_FALSE(s.bottom_occluded);
  EXPECT_GT(s.layer(Layer::kTop), 0.0);
  EXPECT_GT(s.layer(Layer::kMiddle), 0.0);

  // Features hit by a side occlusion move toward 0.5; height (top and foot seen) does not.
  EXPECT_EQ(FeatureConfidence(Feature::kHeight, s), 1.0);
  for (Feature f : {Feature::kVolume, Feature::kCircleSurface, Feature::kTopWidth,
                    Feature::kTopArea, Feature::kBodyMiddleWidth, Feature::kColour}) {
    EXPECT_LT(FeatureConfidence(f, s), 1.0) << ToString(f);
  }
  const double l = 0.9;
  EXPECT_LT(ScaleTowardHalf(l, FeatureConfidence(Feature::kVolume, s)), l);
  EXPECT_GE(ScaleTowardHalf(l, FeatureConfidence(Feature::kVolume, s)), 0.5);
  EXPECT_EQ(ScaleTowardHalf(l, FeatureConfidence(Feature::kHeight, s)), l);
}

TEST_F(HalfHiddenTarget, OccluderInFrontHasNoBoundaryCells) {
  ASSERT_EQ(result_.size(), 1u);
  const ContextSegments& context = result_[0];
  const ObjectSegment* occluder = SegmentOf(context, scene_.labels, 3);
  ASSERT_NE(occluder, nullptr);
  const SegmentOcclusion occlusion =
      FindOcclusionBoundary(scene_.cloud, CameraIntrinsics{}, context.context, context.octree,
                            *occluder, context.segments);
  EXPECT_TRUE(occlusion.cells.empty());
  EXPECT_EQ(FeatureConfidence(Feature::kVolume, occlusion.summary), 1.0);
}

TEST_F(HalfHiddenTarget, UnknownDepthBesideTheMaskIsNotAnOccluder) {
  ASSERT_EQ(result_.size(), 1u);
  const ContextSegments& context = result_[0];
  const ObjectSegment* target = SegmentOf(context, scene_.labels, 2);
  ASSERT_NE(target, nullptr);
  // Blank every occluder pixel: a shadow with nothing nearer beyond it.
  OrganizedCloud blanked = scene_.cloud;
  for (int i = 0; i < blanked.size(); ++i) {
    if (scene_.labels[i] == 3) blanked.p_C[i] = Eigen::Vector3f::Constant(std::nanf(""));
  }
  EXPECT_TRUE(FindOcclusionBoundary(blanked, CameraIntrinsics{}, context.context, context.octree,
                                    *target, context.segments)
                  .cells.empty());
  // A projector shadow: the 4 target pixels right of the occluder's edge have no depth. The
  // walk crosses them to the occluder.
  OrganizedCloud shadowed = scene_.cloud;
  for (int i = 0; i + 4 < shadowed.size(); ++i) {
    if (scene_.labels[i] != 3 || scene_.labels[i + 1] == 3) continue;
    for (int du = 1; du <= 4; ++du) {
      if (scene_.labels[i + du] == 2) shadowed.p_C[i + du] = Eigen::Vector3f::Constant(std::nanf(""));
    }
  }
  const std::vector<ContextSegments> shadowed_result =
      RunFrontEnd(shadowed, scene_.X_WC, CameraIntrinsics{}, testing::TableAtZeroFrontEnd());
  ASSERT_EQ(shadowed_result.size(), 1u);
  const ContextSegments& shadowed_context = shadowed_result[0];
  const ObjectSegment* shadowed_target = SegmentOf(shadowed_context, scene_.labels, 2);
  ASSERT_NE(shadowed_target, nullptr);
  const SegmentOcclusion occlusion =
      FindOcclusionBoundary(shadowed, CameraIntrinsics{}, shadowed_context.context,
                            shadowed_context.octree, *shadowed_target, shadowed_context.segments);
  EXPECT_GT(occlusion.cells.size(), 0u);
  for (const OcclusionBoundaryCell& cell : occlusion.cells) EXPECT_EQ(cell.side, ImageSide::kLeft);
}

}  // namespace
}  // namespace cogrec::recognition
