// Stacked and touching objects cut where the models say so (RecognizerParams::
// split_stacked_objects and split_touching_objects, issue 12 cause 3): an object standing flush on
// another, or two objects side by side, which the segmentation leaves as one segment, are cut
// (across at the height of a model's body; upright across the footprint's long axis) when both
// parts are then explained better than the whole. With the build's trained models; a single
// tall or wide object must stay whole.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "errand/scenario.h"
#include "recognition/cloud_io.h"
#include "recognition/feature_models.h"
#include "recognition/mosd.h"
#include "recognition/recognizer.h"
#include "recognition/segmentation_score.h"
#include "sim/test_bench.h"
#include "tests/training/view_helpers.h"
#include "training/clutter_views.h"
#include "training/solo_views.h"

namespace cogrec::training {
namespace {

namespace fs = std::filesystem;
using recognition::Recognizer;
using recognition::RecognizerParams;
using testing::OneView;
using testing::SegmentsOn;

const std::string kRoom = std::string(COGREC_SOURCE_DIR) + "/worlds/homemate_room.yaml";

// View `view` of `seed` scored with the recognizer's segments, with `params`.
ClutterView ScoreWithModels(unsigned seed, int view, ClutterArrangement arrangement,
                            const RecognizerParams& params) {
  const Recognizer recognizer(params,
                              recognition::ReadObjectModels(errand::DefaultObjectModelsPath()));
  const ClutterSegmenter segmenter = [&](const recognition::OrganizedCloud& cloud,
                                         const std::optional<RigidTransform>& X_WC,
                                         const std::optional<CameraIntrinsics>& K) {
    return recognizer.Recognize(cloud, X_WC, K).front_end;
  };
  return EvaluateClutterSegmentation(sim::LoadWorldConfig(kRoom),
                                     OneView(seed, view, arrangement), segmenter)
      .at(0);
}

// View `view` of `seed` shows a glued pair with `without` (the shipped parameters less the rule
// under test) and none with the shipped parameters, which find at least one object more.
void ExpectPartedByTheCut(unsigned seed, int view, ClutterArrangement arrangement,
                          const RecognizerParams& without) {
  const ClutterView before = ScoreWithModels(seed, view, arrangement, without);
  ASSERT_GE(before.score.glued, 2) << "view " << view
                                   << " no longer shows the glued pair: choose another";
  const ClutterView after = ScoreWithModels(seed, view, arrangement, {});
  EXPECT_EQ(after.score.glued, 0) << "view " << view;
  EXPECT_GE(after.score.found, before.score.found + 1) << "view " << view;
  EXPECT_EQ(after.score.objects, before.score.objects) << "view " << view;
}

// View 1 of the tuning seed 3 drawn stacked, one of the views the cut's thresholds were chosen
// on: a tall bottle stands on a purple prism, their sides nearly flush and the colour seam too
// weak for the segmentation, so the stack is one segment (as is a tall bottle on a red can). Cut
// at the prism's height, both parts are explained by their models and the prism and the bottle
// are found. (The can's stack stays one: its weaker part's evidence, -2.7, is below the -2 asked.)
TEST(ModelCutTest, FlushStacksAreCutWhereTheModelsExplainBothParts) {
  RecognizerParams no_cut;
  no_cut.split_stacked_objects = false;
  const ClutterView before = ScoreWithModels(3, 1, ClutterArrangement::kStacked, no_cut);
  ASSERT_GE(before.score.glued, 2) << "the view no longer shows the glued stacks: choose another";
  const ClutterView after = ScoreWithModels(3, 1, ClutterArrangement::kStacked, {});
  EXPECT_LT(after.score.glued, before.score.glued);
  EXPECT_GE(after.score.found, before.score.found + 1);
  EXPECT_EQ(after.score.objects, before.score.objects);
}

// Views 43 and 74 of the tuning seed 3 drawn stacked (two of the views the hidden top was chosen
// on): a red can on a red can, an orange jar on an orange jar, one segment each. Cut at the
// model's height, the lower part's top layer is the upper object's foot, not its own top; its top
// features (area, widths, length, concave index) no longer count against it: the two are cut
// apart, and the one the glued segment hid is found.
TEST(ModelCutTest, TheLowerObjectOfAStackIsJudgedWithoutItsHiddenTop) {
  RecognizerParams top_counted;
  top_counted.split_lower_top_hidden = false;
  // The larger of the two was found before too, its segment holding the other as well.
  for (int view : {43, 74}) ExpectPartedByTheCut(3, view, ClutterArrangement::kStacked, top_counted);
}

// The real scene learn35 of mOSD (three cylinders; no model knows them): with the lower part's top
// not counted, a cut 1 cm below a cylinder's top would leave a slab that looks like the bowl's rim
// and a body that no longer argues against it. What stands on a lower part must rise at least
// split_min_upper_part_height_m above the cut, and the three cylinders stay whole and found.
TEST(ModelCutTest, ARealCylinderIsNotCutBelowASlabOfItsTop) {
  const fs::path path =
      fs::path(COGREC_SOURCE_DIR) / ".." / "shared" / "data" / "mOSD" / "learn" / "learn35.pcd";
  if (!fs::exists(path)) {
    GTEST_SKIP() << path.string() << " not found: the real scenes are not beside the tree";
  }
  const recognition::OrganizedCloud cloud = recognition::LoadOrganizedPcd(path.string());
  const std::vector<int> truth =
      recognition::MosdObjectOfPixel(recognition::LoadPcdUintField(path.string(), "label"));
  const auto found = [&](const RecognizerParams& params) {
    const Recognizer recognizer(params,
                                recognition::ReadObjectModels(errand::DefaultObjectModelsPath()));
    const recognition::RecognitionResult result =
        recognizer.Recognize(cloud, std::nullopt, std::nullopt);
    std::vector<std::vector<int>> segments;
    for (const recognition::ContextSegments& cs : result.front_end) {
      for (const recognition::ObjectSegment& segment : cs.segments) {
        segments.push_back(segment.pixels);
      }
    }
    return recognition::ScoreSegmentation(truth, segments);
  };
  RecognizerParams any_height;
  any_height.split_min_upper_part_height_m = 0.0;
  const recognition::SegmentationScore cut = found(any_height);
  ASSERT_EQ(cut.objects, 3);
  EXPECT_LT(cut.found, 3) << "the slab is no longer cut off without the height: choose another";
  const recognition::SegmentationScore whole = found({});
  EXPECT_EQ(whole.found, 3);
  EXPECT_LT(whole.extra, cut.extra);
}

// Views 16 and 21 of the tuning seed 5 drawn touching (two of the views the side cut's screen
// floor was chosen on): two green bottles, and two blue boxes, side by side 2 mm apart, each pair
// one segment, which the front end cannot part (one colour, and the crease between them too
// shallow at this range). Cut upright between them, both parts are explained by their models.
TEST(ModelCutTest, TouchingObjectsAreCutWhereTheModelsExplainBothParts) {
  RecognizerParams no_side_cut;
  no_side_cut.split_touching_objects = false;
  for (int view : {16, 21}) ExpectPartedByTheCut(5, view, ClutterArrangement::kTouching, no_side_cut);
}

// Tall and wide objects alone on the table, seen from 1.1 m: taller than several models' bodies
// and wider than others, so every cut is tried, and none may be taken.
TEST(ModelCutTest, ASingleTallOrWideObjectStaysWhole) {
  const Recognizer recognizer({}, recognition::ReadObjectModels(errand::DefaultObjectModelsPath()));
  for (const char* name :
       {"cereal_box_a", "tall_bottle_a", "green_bottle", "white_bowl", "cereal_box_b"}) {
    sim::TestBench bench(SoloWorld(sim::LoadWorldConfig(kRoom), name, 1.0, 2), {});
    const sim::SimFrame frame =
        bench.Capture({1.821, 0.969, 130.93 * M_PI / 180.0}, 0.0, -25.0 * M_PI / 180.0);
    const recognition::RecognitionResult result =
        recognizer.Recognize(recognition::CloudFromFrame(frame.frame), frame.frame.X_WC,
                             frame.frame.rgb_intrinsics);
    EXPECT_EQ(SegmentsOn(result, frame.labels, 1, 50).size(), 1u) << name;
  }
}

}  // namespace
}  // namespace cogrec::training
