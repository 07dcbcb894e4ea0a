// Object-level scoring of segments against per-pixel ground truth.
#include "recognition/segmentation_score.h"

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "recognition/mosd.h"

namespace cogrec::recognition {
namespace {

// Ten pixels: object 1 on 0..3, object 2 on 4..7, nothing on 8 and 9.
const std::vector<int> kTruth = {1, 1, 1, 1, 2, 2, 2, 2, 0, 0};

TEST(ScoreSegmentation, FindsObjectsAtHalfTheUnionAndCountsExtraSegments) {
  const SegmentationScore score = ScoreSegmentation(kTruth, {{0, 1, 2}, {8, 9}});
  EXPECT_EQ(score.objects, 2);
  EXPECT_EQ(score.found, 1);  // 3 of 4: IoU 0.75
  EXPECT_EQ(score.segments, 2);
  EXPECT_EQ(score.matched_segments, 1);
  EXPECT_EQ(score.extra, 1);
  EXPECT_DOUBLE_EQ(score.Recall(), 0.5);
  EXPECT_DOUBLE_EQ(score.Precision(), 0.5);
}

TEST(ScoreSegmentation, OneSegmentOverTwoObjectsFindsNeitherAndGluesBoth) {
  const SegmentationScore score = ScoreSegmentation(kTruth, {{0, 1, 2, 3, 4, 5, 6, 7, 8}});
  EXPECT_EQ(score.found, 0);  // IoU 4 / 9 each
  EXPECT_EQ(score.glued, 2);
  const std::vector<std::pair<int, int>> pairs = {{1, 2}, {2, 1}};
  EXPECT_EQ(score.glued_pairs, pairs);
}

TEST(ScoreSegmentation, AGluedObjectIsPairedWithTheObjectItsSegmentHoldsMostOf) {
  // Object 3 on 8..15: one segment holds all of object 1, 3 pixels of object 2 and 6 of object 3.
  const std::vector<int> truth = {1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3};
  const SegmentationScore score =
      ScoreSegmentation(truth, {{0, 1, 2, 3, 4, 5, 6, 8, 9, 10, 11, 12, 13}});
  ASSERT_FALSE(score.glued_pairs.empty());
  EXPECT_EQ(score.glued_pairs.front(), std::pair(1, 3));
  SegmentationScore total;
  total += score;
  EXPECT_TRUE(total.glued_pairs.empty()) << "ids are one scene's";
}

TEST(ScoreSegmentation, SmallObjectsAreNotAskedFor) {
  SegmentationScoreParams params;
  params.min_object_pixels = 5;
  const SegmentationScore score = ScoreSegmentation(kTruth, {{0, 1, 2, 3}}, params);
  EXPECT_EQ(score.objects, 0);
  EXPECT_EQ(score.extra, 0);  // it matches an object, though not a counted one
}

TEST(ScoreSegmentation, RejectsPixelsOutsideTheImage) {
  EXPECT_THROW(ScoreSegmentation(kTruth, {{10}}), InputError);
}

TEST(Mosd, CategoriesFollowTheDatasetsReadme) {
  EXPECT_EQ(MosdCategory("learn0"), "boxes");
  EXPECT_EQ(MosdCategory("learn17"), "stacked boxes");
  EXPECT_EQ(MosdCategory("learn32"), "occluded objects");
  EXPECT_EQ(MosdCategory("learn44"), "cylindric objects");
  EXPECT_EQ(MosdCategory("test44"), "mixed");
  EXPECT_EQ(MosdCategory("test55"), "complex");
  EXPECT_EQ(MosdCategory("scene3"), "other");
  EXPECT_EQ(MosdObjectOfPixel({0, 5, 20, 29, 31}), (std::vector<int>{0, 0, 2, 2, 3}));
}

}  // namespace
}  // namespace cogrec::recognition
