// Stacked and touching objects cut where the models say so (RecognizerParams::
// split_stacked_objects and split_touching_objects, issue 12 cause 3): an object standing flush on
// another, or two objects side by side, which the segmentation leaves as one segment, are cut
// (across at the height of a model's body; upright across the footprint's long axis) when both
// parts are then explained better than the whole. With the build's trained models; a single
// tall or wide object must stay whole.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "errand/scenario.h"
#include "recognition/feature_models.h"
#include "recognition/recognizer.h"
#include "sim/test_bench.h"
#include "tests/training/view_helpers.h"
#include "training/clutter_views.h"
#include "training/solo_views.h"

namespace cogrec::training {
namespace {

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

// Views 16 and 21 of the tuning seed 5 drawn touching (two of the views the side cut's screen
// floor was chosen on): two green bottles, and two blue boxes, side by side 2 mm apart, each pair
// one segment, which the front end cannot part (one colour, and the crease between them too
// shallow at this range). Cut upright between them, both parts are explained by their models.
TEST(ModelCutTest, TouchingObjectsAreCutWhereTheModelsExplainBothParts) {
  RecognizerParams no_side_cut;
  no_side_cut.split_touching_objects = false;
  for (int view : {16, 21}) {
    const ClutterView before = ScoreWithModels(5, view, ClutterArrangement::kTouching, no_side_cut);
    ASSERT_GE(before.score.glued, 2) << "view " << view
                                     << " no longer shows the glued pair: choose another";
    const ClutterView after = ScoreWithModels(5, view, ClutterArrangement::kTouching, {});
    EXPECT_EQ(after.score.glued, 0) << "view " << view;
    EXPECT_GE(after.score.found, before.score.found + 1) << "view " << view;
    EXPECT_EQ(after.score.objects, before.score.objects) << "view " << view;
  }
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
