// Issue 12, cause 1: the occluded-gap join glued the yellow cup to the bottle behind it. Case study
// world, seed 3, from the south-east side of the table (pose 5 of that seed's run before the fix):
// the cup stands in front of the green bottle, and the former join (a gap hidden by the parts' own
// pixels) made them one segment in 2 of these 20 noise draws (4, the frame of that run, and 10;
// 1607 cup and 1633 other pixels). Now no segment spans the cup and another object under any draw.
#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "recognition/cloud_io.h"
#include "recognition/front_end.h"
#include "sim/test_bench.h"
#include "sim/world_config.h"

namespace cogrec::recognition {
namespace {

TEST(GluedCup, TheCupInFrontOfTheBottleIsItsOwnSegmentUnderEveryNoiseDraw) {
  sim::TestBenchOptions options;
  options.seed = 3;
  sim::TestBench bench(
      sim::LoadWorldConfig(std::string(COGREC_SOURCE_DIR) + "/worlds/homemate_room.yaml"), options);
  const auto cup = std::find_if(bench.physics().objects().begin(), bench.physics().objects().end(),
                                [](const sim::SettledObject& o) { return o.model == "yellow_cup"; });
  ASSERT_NE(cup, bench.physics().objects().end());
  const BasePose2d base{1.925, 1.325, 150.068 * M_PI / 180.0};
  // Each capture draws its sensor noise anew.
  for (int draw = 0; draw < 20; ++draw) {
    const sim::SimFrame frame = bench.Capture(base, -5.0 * M_PI / 180.0, -10.0 * M_PI / 180.0);
    const OrganizedCloud cloud = CloudFromFrame(frame.frame);
    int cup_pixels = 0;
    for (int i = 0; i < cloud.size(); ++i) {
      cup_pixels += cloud.IsValid(i) && frame.labels[i] == cup->label_id;
    }
    ASSERT_GT(cup_pixels, 1000) << "the cup is no longer in view: choose another pose";
    // Every segment that holds part of the cup is the cup's alone (the recognizer's part merge
    // joins the pieces of a cup split by its rim), and together they hold most of it.
    int covered = 0;
    for (const ContextSegments& context :
         RunFrontEnd(cloud, frame.frame.X_WC, frame.frame.rgb_intrinsics)) {
      for (const ObjectSegment& segment : context.segments) {
        int on_cup = 0;
        for (int i : segment.pixels) on_cup += frame.labels[i] == cup->label_id;
        if (on_cup < 100) continue;
        covered += on_cup;
        EXPECT_GT(on_cup, 0.9 * segment.pixels.size())
            << "draw " << draw << ": a segment with " << on_cup << " cup pixels has "
            << segment.pixels.size() - on_cup << " of other things";
      }
    }
    EXPECT_GT(covered, 0.8 * cup_pixels) << "draw " << draw;
  }
}

}  // namespace
}  // namespace cogrec::recognition
