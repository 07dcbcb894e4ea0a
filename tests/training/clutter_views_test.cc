// Randomized cluttered tables: drawn from the seed alone, objects on the table and apart as the
// arrangement says, and scored against the rendered labels.
#include "training/clutter_views.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sim/world_config.h"
#include "tests/training/view_helpers.h"

namespace cogrec::training {
namespace {

using testing::OneView;

const std::string kRoom = std::string(COGREC_SOURCE_DIR) + "/worlds/homemate_room.yaml";

TEST(ClutterGenerator, TheSameSeedAndIndexGiveTheSameWorld) {
  const ClutterGenerator generator(sim::LoadWorldConfig(kRoom), {});
  for (int k = 0; k < 8; ++k) {
    const ClutterScene a = generator.Make(k), b = generator.Make(k);
    ASSERT_EQ(a.world.objects.size(), b.world.objects.size());
    for (std::size_t i = 0; i < a.world.objects.size(); ++i) {
      EXPECT_EQ(a.world.objects[i].model, b.world.objects[i].model);
      EXPECT_EQ(*a.world.objects[i].placement.fixed_xy_m, *b.world.objects[i].placement.fixed_xy_m);
    }
    EXPECT_EQ(a.base.x_m, b.base.x_m);
    EXPECT_EQ(a.pan_rad, b.pan_rad);
    // Another attempt draws another world.
    const ClutterScene c = generator.Make(k, 1);
    EXPECT_NE(*a.world.objects.front().placement.fixed_xy_m,
              *c.world.objects.front().placement.fixed_xy_m);
  }
}

TEST(ClutterGenerator, ObjectsStandOnTheTableAndTheRobotInTheRoom) {
  const ClutterGenerator generator(sim::LoadWorldConfig(kRoom), {});
  for (int k = 0; k < 40; ++k) {
    const ClutterScene scene = generator.Make(k);
    ASSERT_EQ(scene.world.tables.size(), 1u);
    const sim::TableConfig& table = scene.world.tables.front();
    EXPECT_GE(scene.world.objects.size(), 2u) << "view " << k;
    for (const sim::ObjectConfig& object : scene.world.objects) {
      if (object.placement.Stacked()) {
        EXPECT_EQ(scene.arrangement, ClutterArrangement::kStacked);
        continue;
      }
      ASSERT_TRUE(object.placement.fixed_xy_m.has_value()) << object.name;
      const auto& xy = *object.placement.fixed_xy_m;
      EXPECT_LT(std::abs(xy[0] - table.center_m[0]), table.size_m[0] / 2) << object.name;
      EXPECT_LT(std::abs(xy[1] - table.center_m[1]), table.size_m[1] / 2) << object.name;
    }
    EXPECT_GT(scene.base.x_m, 0.25);
    EXPECT_LT(scene.base.x_m, scene.world.room.width_m - 0.25);
    EXPECT_GT(scene.base.y_m, 0.25);
    EXPECT_LT(scene.base.y_m, scene.world.room.length_m - 0.25);
    if (scene.arrangement == ClutterArrangement::kImageEdge) {
      EXPECT_GT(std::abs(scene.pan_rad), 0.3);
    } else {
      EXPECT_EQ(scene.pan_rad, 0.0);
    }
  }
}

// Five views, one of each arrangement, rendered and scored: each shows objects, and the scores
// add up.
TEST(EvaluateClutterSegmentation, ScoresEveryArrangement) {
  ClutterViewParams params;
  params.views = 5;
  ASSERT_EQ(params.arrangements.size(), 5u);
  const std::vector<ClutterView> views =
      EvaluateClutterSegmentation(sim::LoadWorldConfig(kRoom), params);
  ASSERT_EQ(views.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    const ClutterView& view = views[k];
    EXPECT_EQ(view.arrangement, params.arrangements[k]);
    EXPECT_GE(view.score.objects, 1) << ToString(view.arrangement);
    EXPECT_LE(view.score.found, view.score.objects);
    EXPECT_LE(view.score.matched_segments + view.score.extra, view.score.segments);
  }
  // Apart, nothing is glued and every object is found.
  EXPECT_EQ(views[0].score.glued, 0);
  EXPECT_EQ(views[0].score.found, views[0].score.objects);
}

// A view of `seed` drawn as `arrangement`, scored with the shipped front end and with
// `without` (one rule turned off).
struct WithAndWithout {
  ClutterView with, without;
};
WithAndWithout ScoreBoth(unsigned seed, int view, ClutterArrangement arrangement,
                         const recognition::FrontEndParams& without) {
  const ClutterViewParams params = OneView(seed, view, arrangement);
  const sim::WorldConfig room = sim::LoadWorldConfig(kRoom);
  return {EvaluateClutterSegmentation(room, params).at(0),
          EvaluateClutterSegmentation(room, params, without).at(0)};
}

// A stacked view in which the shipped parameters find every object and glue none, while
// `without` the rule under test glues at least one.
void ExpectStackSplitOnlyWithTheRule(unsigned seed, int view_index,
                                     const recognition::FrontEndParams& without) {
  const auto [view, before] = ScoreBoth(seed, view_index, ClutterArrangement::kStacked, without);
  EXPECT_EQ(view.score.glued, 0);
  EXPECT_EQ(view.score.found, view.score.objects);
  EXPECT_GE(before.score.glued, 1) << "the view no longer shows the glued stack: choose another";
}

// Issue 12, cause 3: touching objects. View 5 of seed 5, one of the views the patch convexity
// was chosen on: two purple prisms turned alike stand side by side, a box against a jar, a bowl
// behind. The cell-level folds alone glue the two prisms into one segment; cut where 2 cm patches
// meet concavely, every object is found and none is glued.
TEST(EvaluateClutterSegmentation, TouchingPairsSplitWherePatchesMeetConcavely) {
  // The arrangement of view 5 when the views took turns at four (any list drawing it touching
  // draws the same world).
  const ClutterViewParams params = OneView(5, 5, ClutterArrangement::kTouching);
  const sim::WorldConfig room = sim::LoadWorldConfig(kRoom);
  const std::vector<ClutterView> views = EvaluateClutterSegmentation(room, params);
  ASSERT_EQ(views.size(), 1u);
  ASSERT_EQ(views[0].index, 5);
  ASSERT_EQ(views[0].arrangement, ClutterArrangement::kTouching);
  EXPECT_EQ(views[0].score.glued, 0);
  EXPECT_EQ(views[0].score.found, views[0].score.objects);

  recognition::FrontEndParams cells_only;
  cells_only.segmentation.convexity_patch_m = 0.0;
  const ClutterView before = EvaluateClutterSegmentation(room, params, cells_only).front();
  EXPECT_GE(before.score.glued, 2) << "the view no longer shows the glued pair: choose another";
}

// Stacked objects: view 9 of seed 5 drawn stacked, one of the views the seam colour distance was
// chosen on. An object stands on another of another colour, their sides flush: nothing folds
// between them, and without the colour seam they are one segment; cut at the seam, every object
// is found and none is glued.
TEST(EvaluateClutterSegmentation, StackedPairsSplitAtTheirSidesColourSeam) {
  int stacked = 0;
  ClutterScene scene;
  RenderClutterView(ClutterGenerator(sim::LoadWorldConfig(kRoom),
                                     OneView(5, 9, ClutterArrangement::kStacked)),
                    9, sim::TestBenchOptions{}, &scene);
  for (const sim::ObjectConfig& object : scene.world.objects) stacked += object.placement.Stacked();
  EXPECT_GE(stacked, 1);

  recognition::FrontEndParams no_seams;
  no_seams.segmentation.min_seam_colour_distance = 0.0;
  no_seams.segmentation.min_ledge_seam_colour_distance = 0.0;
  no_seams.segmentation.min_seam_facing_change = 0.0;
  ExpectStackSplitOnlyWithTheRule(5, 9, no_seams);
}

// Turned stacks: view 18 of seed 5 drawn stacked, one of the views the facing change was chosen
// on. A tall bottle stands on a blue box; the colour seams leave them one segment, but above the
// box's top the sides face other ways.
TEST(EvaluateClutterSegmentation, StacksSplitWhereTheirSidesFaceElsewhere) {
  recognition::FrontEndParams no_facing;
  no_facing.segmentation.min_seam_facing_change = 0.0;
  ExpectStackSplitOnlyWithTheRule(5, 18, no_facing);
}

// Stepped stacks of close colours: view 59 of seed 5 drawn stacked, one of the views the stepped
// seam colour distance was chosen on. A yellow cup and a red can stand one on the other; their
// sides differ in colour by less than min_seam_colour_distance, but the outline steps by more
// than a centimetre under the centred upper object.
TEST(EvaluateClutterSegmentation, StacksOfCloseColoursSplitWhereTheOutlineStepsWide) {
  recognition::FrontEndParams unstepped;
  unstepped.segmentation.min_stepped_seam_colour_distance = 0.0;
  ExpectStackSplitOnlyWithTheRule(5, 59, unstepped);
}

// Hidden slivers: view 23 of seed 5 drawn touching, one of the views the kept-piece colour
// distance was chosen on. A red can stands behind a blue box that hides most of it; the strip
// left in view is smaller than merge_below_points, and merged into the box it glues the two.
// Kept apart by its colour, it is found and nothing is glued.
TEST(EvaluateClutterSegmentation, AHiddenObjectsSliverKeepsApartByItsColour) {
  recognition::FrontEndParams merged;
  merged.segmentation.min_kept_piece_colour_distance = 0.0;
  const auto [view, before] = ScoreBoth(5, 23, ClutterArrangement::kTouching, merged);
  EXPECT_EQ(view.score.glued, 0);
  EXPECT_GT(view.score.found, before.score.found);
  EXPECT_GE(before.score.glued, 1) << "the view no longer shows the glued sliver: choose another";
}

TEST(ClutterViewParams, NamesTheFieldItRejects) {
  ClutterViewParams params;
  params.max_objects = 2;
  std::string error;
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_EQ(error, "max_objects: must be at least min_objects");
}

}  // namespace
}  // namespace cogrec::training
