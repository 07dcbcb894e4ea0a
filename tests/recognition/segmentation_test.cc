#include "recognition/segmentation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "tests/recognition/ray_cast_scene.h"

#include "core/camera_intrinsics.h"
#include "recognition/front_end.h"

namespace cogrec::recognition {
namespace {

// Best intersection-over-union of label's pixels with any segment.
double BestIou(const std::vector<ContextSegments>& result, const std::vector<int>& labels,
               int label) {
  const int truth = static_cast<int>(std::count(labels.begin(), labels.end(), label));
  double best = 0.0;
  for (const ContextSegments& context : result) {
    for (const ObjectSegment& segment : context.segments) {
      int common = 0;
      for (int i : segment.pixels) common += labels[i] == label;
      best = std::max(best, static_cast<double>(common) /
                                (truth + static_cast<double>(segment.pixels.size()) - common));
    }
  }
  return best;
}

// Segments of the scene's one context: each of its two boxes (labels 2 and 3) one of them, or,
// with `split` false, both in one.
void ExpectBoxesSplit(const testing::SyntheticScene& scene, const FrontEndParams& params,
                      bool split, const char* why = "") {
  const std::vector<ContextSegments> result =
      RunFrontEnd(scene.cloud, std::nullopt, CameraIntrinsics{}, params);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].segments.size(), split ? 2u : 1u) << why;
  if (!split) return;
  EXPECT_GT(BestIou(result, scene.labels, 2), 0.8);
  EXPECT_GT(BestIou(result, scene.labels, 3), 0.8);
}

// A tall box and a lower box, standing out in front of it, touching along x = 0.
testing::SyntheticScene TwoTouchingBoxes() {
  const std::vector<testing::RayCastBox> boxes = {
      testing::AxisBox({-0.12, -0.05, 0.0}, {0.0, 0.05, 0.15}, {200, 40, 40}),
      testing::AxisBox({0.0, -0.07, 0.0}, {0.10, 0.03, 0.08}, {40, 40, 200}),
  };
  return testing::RayCast(boxes, Eigen::Vector3d(0.3, -0.8, 0.6), Eigen::Vector3d(0.0, 0.0, 0.05),
                          0.5, 0);
}

// A box stacked on another of the same depth, shifted 1.5 cm along x, their front and back
// faces flush; `upper_rgb` is the upper one's colour.
testing::SyntheticScene StackedBoxes(std::array<unsigned char, 3> upper_rgb) {
  const std::vector<testing::RayCastBox> boxes = {
      testing::AxisBox({-0.05, -0.04, 0.0}, {0.05, 0.04, 0.08}, {200, 40, 40}),
      testing::AxisBox({-0.035, -0.04, 0.08}, {0.065, 0.04, 0.16}, upper_rgb),
  };
  return testing::RayCast(boxes, Eigen::Vector3d(0.0, -0.8, 0.35), Eigen::Vector3d(0.0, 0.0, 0.08),
                          0.5, 0);
}

// The concave-crease test at its default 15 deg, on depth that is exact (ray cast) and so
// resolves the crease at any range: a sensor with no depth quantisation to speak of.
FrontEndParams ExactDepthParams() {
  FrontEndParams params = testing::TableAtZeroFrontEnd();
  params.sensor.disparity_subpixels = 1e6;
  return params;
}

void ExpectTwoTouchingBoxes(bool with_pose) {
  const testing::SyntheticScene scene = TwoTouchingBoxes();
  const FrontEndParams params = ExactDepthParams();
  ASSERT_NEAR(params.segmentation.min_crease_rise_rad, 15.0 * M_PI / 180.0, 1e-12);
  const std::vector<ContextSegments> result =
      RunFrontEnd(scene.cloud, with_pose ? std::optional(scene.X_WC) : std::nullopt,
                  CameraIntrinsics{}, params);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].segments.size(), 2u);
  EXPECT_GT(BestIou(result, scene.labels, 2), 0.8);
  EXPECT_GT(BestIou(result, scene.labels, 3), 0.8);
  if (with_pose) {
    const Eigen::Vector3d up_C = scene.X_WC.linear().transpose() * Eigen::Vector3d::UnitZ();
    EXPECT_GT(result[0].context.normal_C.dot(up_C), std::cos(0.01));
  }
}

TEST(TwoTouchingBoxes, GiveTwoSegmentsWithPose) { ExpectTwoTouchingBoxes(true); }

// Without the pose (the plane frame from RANSAC alone) the two boxes were one segment (IoU 0.60
// and 0.37): one diagonal cell pair across the fold, 39 degrees apart, passed as convex. With
// SegmentationParams::min_convex_alignment it is concave, and a boundary.
TEST(TwoTouchingBoxes, GiveTwoSegmentsWithoutPose) { ExpectTwoTouchingBoxes(false); }

// With the former rule (any fold whose normals part along the step is convex) the boxes are one
// segment without the pose: at the cell level the alignment is what separates them...
TEST(TwoTouchingBoxes, JoinWithoutTheConvexAlignment) {
  const testing::SyntheticScene scene = TwoTouchingBoxes();
  FrontEndParams params = ExactDepthParams();
  params.segmentation.min_convex_alignment = 0.0;
  params.segmentation.convexity_patch_m = 0.0;
  // The boxes differ in height and colour: the seam of the taller one's sides, where the lower
  // one's top ends, would cut the glued pair across both.
  params.segmentation.min_seam_colour_distance = 0.0;
  params.segmentation.min_ledge_seam_colour_distance = 0.0;
  params.segmentation.min_seam_facing_change = 0.0;
  const std::vector<ContextSegments> result =
      RunFrontEnd(scene.cloud, std::nullopt, CameraIntrinsics{}, params);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].segments.size(), 1u);
}

// ... and 2 cm patches, which fold concavely where the boxes meet, split them without it.
TEST(TwoTouchingBoxes, PatchConvexitySplitsThemWithoutTheConvexAlignment) {
  const testing::SyntheticScene scene = TwoTouchingBoxes();
  FrontEndParams params = ExactDepthParams();
  params.segmentation.min_convex_alignment = 0.0;
  ASSERT_GT(params.segmentation.convexity_patch_m, 0.0);
  const std::vector<ContextSegments> result =
      RunFrontEnd(scene.cloud, std::nullopt, CameraIntrinsics{}, params);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].segments.size(), 2u);
  EXPECT_GT(BestIou(result, scene.labels, 2), 0.8);
  EXPECT_GT(BestIou(result, scene.labels, 3), 0.8);
}

// Issue 12, stacked objects: the sides of a stack change colour where one box stands on the
// other and their outline steps there; the colour seam cuts them apart where nothing folds...
TEST(StackedBoxes, SplitAtTheirSidesColourSeam) {
  const testing::SyntheticScene scene = StackedBoxes({40, 40, 200});
  FrontEndParams params = ExactDepthParams();
  ASSERT_GT(params.segmentation.min_seam_colour_distance, 0.0);
  ExpectBoxesSplit(scene, params, true);

  params.segmentation.min_seam_colour_distance = 0.0;
  params.segmentation.min_ledge_seam_colour_distance = 0.0;
  ExpectBoxesSplit(scene, params, false, "the stack no longer needs the seam: choose another");
}

// ... and only there: boxes of one colour stay one segment, their outline step alone is no seam.
TEST(StackedBoxes, OfOneColourStayOneSegment) {
  const testing::SyntheticScene scene = StackedBoxes({200, 40, 40});
  const std::vector<ContextSegments> result =
      RunFrontEnd(scene.cloud, std::nullopt, CameraIntrinsics{}, ExactDepthParams());
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].segments.size(), 1u);
}

// A box of the lower one's colour standing on it turned by 40 degrees: the sides change the
// directions they face where it stands, not their colour...
testing::SyntheticScene TurnedBoxOnABox() {
  testing::RayCastBox upper = testing::StandingBox({0.0, 0.0}, {0.07, 0.05, 0.08}, 40.0 * M_PI / 180);
  upper.X_WB.translation().z() = 0.08;
  upper.rgb = {200, 40, 40};
  const std::vector<testing::RayCastBox> boxes = {
      testing::AxisBox({-0.05, -0.05, 0.0}, {0.05, 0.05, 0.08}, {200, 40, 40}), upper};
  return testing::RayCast(boxes, Eigen::Vector3d(0.25, -0.75, 0.4), Eigen::Vector3d(0.0, 0.0, 0.08),
                          0.5, 0);
}

TEST(StackedBoxes, TurnedOnEachOtherSplitWhereTheirSidesFaceElsewhere) {
  const testing::SyntheticScene scene = TurnedBoxOnABox();
  // Ray-cast depth shows the concave fold where the upper box meets the lower one's top, which
  // the Kinect's noise blurs on rendered stacks: with the fold tests off only the seam can cut.
  FrontEndParams params = ExactDepthParams();
  params.segmentation.convexity_patch_m = 0.0;
  params.segmentation.max_concave_angle_rad = M_PI;
  params.segmentation.min_crease_rise_rad = 0.0;
  ASSERT_GT(params.segmentation.min_seam_facing_change, 0.0);
  ExpectBoxesSplit(scene, params, true);

  params.segmentation.min_seam_facing_change = 0.0;
  ExpectBoxesSplit(scene, params, false, "the stack no longer needs the facing rule");
}

// ... while a tall box of one colour, whose sides face the same ways all the way up, stays whole.
TEST(StackedBoxes, ATallBoxStaysWholeUnderTheFacingRule) {
  testing::RayCastBox tall = testing::StandingBox({0.0, 0.0}, {0.08, 0.06, 0.2}, 30.0 * M_PI / 180);
  tall.rgb = {200, 40, 40};
  const testing::SyntheticScene scene = testing::RayCast(
      {tall}, Eigen::Vector3d(0.25, -0.75, 0.4), Eigen::Vector3d(0.0, 0.0, 0.08), 0.5, 0);
  const std::vector<ContextSegments> result =
      RunFrontEnd(scene.cloud, std::nullopt, CameraIntrinsics{}, ExactDepthParams());
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].segments.size(), 1u);
}

// A wide box centred on a narrow one, the two of close colours (chromaticity 44 apart, under
// min_seam_colour_distance): the outline steps by 4 cm a side where one stands on the other,
// and the colour needed falls with that step.
TEST(StackedBoxes, AWideBoxOnANarrowOneOfACloseColourSplitsWhereTheOutlineSteps) {
  const std::vector<testing::RayCastBox> boxes = {
      testing::AxisBox({-0.03, -0.04, 0.0}, {0.03, 0.04, 0.08}, {200, 40, 40}),
      testing::AxisBox({-0.07, -0.04, 0.08}, {0.07, 0.04, 0.16}, {200, 90, 40}),
  };
  const testing::SyntheticScene scene = testing::RayCast(
      boxes, Eigen::Vector3d(0.0, -0.8, 0.5), Eigen::Vector3d(0.0, 0.0, 0.08), 0.5, 0);
  FrontEndParams params = ExactDepthParams();
  ASSERT_GT(params.segmentation.min_stepped_seam_colour_distance, 0.0);
  ExpectBoxesSplit(scene, params, true);

  params.segmentation.min_stepped_seam_colour_distance = 0.0;
  ExpectBoxesSplit(scene, params, false, "the stack no longer needs the stepped seam");
}

// A long low box seen behind a nearer pole that cuts it in two, or two boxes of different heights
// side by side behind it; eye in front of the pole, looking down at 37 degrees.
testing::SyntheticScene BehindAPole(const std::vector<testing::RayCastBox>& behind) {
  std::vector<testing::RayCastBox> boxes = {
      testing::AxisBox({-0.015, -0.215, 0.0}, {0.015, -0.185, 0.35}, {40, 200, 40})};
  boxes.insert(boxes.end(), behind.begin(), behind.end());
  return testing::RayCast(boxes, Eigen::Vector3d(0.0, -0.8, 0.6), Eigen::Vector3d(0.0, 0.0, 0.05),
                          0.5, 0);
}

int SegmentCount(const std::vector<ContextSegments>& result) {
  int count = 0;
  for (const ContextSegments& context : result) count += static_cast<int>(context.segments.size());
  return count;
}

TEST(OccludedGapJoin, JoinsTheTwoPartsOfABoxThatAPoleSplits) {
  const testing::SyntheticScene scene =
      BehindAPole({testing::AxisBox({-0.15, 0.05, 0.0}, {0.15, 0.11, 0.08}, {200, 40, 40})});
  const FrontEndParams params = testing::TableAtZeroFrontEnd();
  const std::vector<ContextSegments> result =
      RunFrontEnd(scene.cloud, scene.X_WC, CameraIntrinsics{}, params);
  EXPECT_EQ(SegmentCount(result), 2);
  EXPECT_GT(BestIou(result, scene.labels, 3), 0.9);
  // Without the join the box is two parts, neither of them half of it.
  FrontEndParams no_join = params;
  no_join.segmentation.max_occluded_gap_m = 0.0;
  const std::vector<ContextSegments> split =
      RunFrontEnd(scene.cloud, scene.X_WC, CameraIntrinsics{}, no_join);
  EXPECT_EQ(SegmentCount(split), 3);
  EXPECT_LT(BestIou(split, scene.labels, 3), 0.6);
}

// The gap between the two boxes is hidden by the pole, as it is between the parts of one box, but
// their tops differ by 6 cm: no surface continues across the occluder, and they stay apart (the
// former rule, a hidden gap alone, glued them).
TEST(OccludedGapJoin, KeepsTwoObjectsOfDifferentHeightsBehindAPoleApart) {
  const testing::SyntheticScene scene =
      BehindAPole({testing::AxisBox({-0.15, 0.05, 0.0}, {-0.01, 0.11, 0.08}, {200, 40, 40}),
                   testing::AxisBox({0.01, 0.05, 0.0}, {0.15, 0.11, 0.14}, {40, 40, 200})});
  const std::vector<ContextSegments> result =
      RunFrontEnd(scene.cloud, scene.X_WC, CameraIntrinsics{}, testing::TableAtZeroFrontEnd());
  EXPECT_EQ(SegmentCount(result), 3);
  EXPECT_GT(BestIou(result, scene.labels, 3), 0.9);
  EXPECT_GT(BestIou(result, scene.labels, 4), 0.9);
  // The hidden gap alone would join them: the continuity of the tops is what keeps them apart.
  FrontEndParams gap_only = testing::TableAtZeroFrontEnd();
  gap_only.segmentation.max_occluded_top_difference_m = 1.0;
  const std::vector<ContextSegments> glued =
      RunFrontEnd(scene.cloud, scene.X_WC, CameraIntrinsics{}, gap_only);
  EXPECT_EQ(SegmentCount(glued), 2);
}

// Two equal boxes with the table seen between them: the empty gap keeps them apart.
TEST(OccludedGapJoin, KeepsBoxesWithTheGapSeenEmptyApart) {
  const std::vector<testing::RayCastBox> boxes = {
      testing::AxisBox({-0.15, 0.05, 0.0}, {-0.03, 0.11, 0.08}, {200, 40, 40}),
      testing::AxisBox({0.03, 0.05, 0.0}, {0.15, 0.11, 0.08}, {200, 40, 40})};
  const testing::SyntheticScene scene = testing::RayCast(
      boxes, Eigen::Vector3d(0.0, -0.8, 0.6), Eigen::Vector3d(0.0, 0.0, 0.05), 0.5, 0);
  const std::vector<ContextSegments> result =
      RunFrontEnd(scene.cloud, scene.X_WC, CameraIntrinsics{}, testing::TableAtZeroFrontEnd());
  EXPECT_EQ(SegmentCount(result), 2);
  EXPECT_GT(BestIou(result, scene.labels, 2), 0.9);
  EXPECT_GT(BestIou(result, scene.labels, 3), 0.9);
}

TEST(JoinSegments, UnitesCellsPixelsAndPointsAndKeepsTheSmallerId) {
  ObjectSegment a, b;
  a.id = 4, a.cells = {7, 2}, a.pixels = {30, 10}, a.point_count = 1;
  a.centroid_C = Eigen::Vector3d(0.0, 0.0, 1.0);
  b.id = 2, b.cells = {5}, b.pixels = {20}, b.point_count = 3;
  b.centroid_C = Eigen::Vector3d(0.4, 0.0, 1.0);
  const ObjectSegment whole = JoinSegments(a, b);
  EXPECT_EQ(whole.id, 2);
  EXPECT_EQ(whole.cells, (std::vector<int>{2, 5, 7}));
  EXPECT_EQ(whole.pixels, (std::vector<int>{10, 20, 30}));
  EXPECT_EQ(whole.point_count, 4);
  EXPECT_TRUE(whole.centroid_C.isApprox(Eigen::Vector3d(0.3, 0.0, 1.0)));
}

TEST(SegmentOctree, RejectsInvalidParams) {
  SegmentationParams params;
  params.min_segment_points = 0;
  std::string error;
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_EQ(error, "min_segment_points: must be at least 1");
  params = {};
  params.min_convex_alignment = 1.0;
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_EQ(error, "min_convex_alignment: must be in [0, 1)");
  params = {};
  params.convexity_patch_m = -0.02;
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_EQ(error, "convexity_patch_m: must be 0 (off) or in (0, 0.2] m");
  params = {};
  params.max_patch_concave_angle_rad = std::nan("");
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_EQ(error, "max_patch_concave_angle_rad: must be in [0, pi]");
}

}  // namespace
}  // namespace cogrec::recognition
