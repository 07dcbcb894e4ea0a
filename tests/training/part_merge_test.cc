// Parts of one object joined by their models (RecognizerParams::merge_parts_of_one_object): the
// white bowl seen into from 1.1 m splits into its outer wall and its inside, the near rim
// occluding the inside; with the build's trained models the two become one segment recognised as
// the bowl. In the cluttered room no segment may come to span two objects.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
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
#include "training/solo_views.h"

namespace cogrec::training {
namespace {

namespace fs = std::filesystem;

using recognition::RecognitionResult;
using recognition::Recognizer;
using recognition::RecognizerParams;
using testing::SegmentsOn;

const std::string kRoom = std::string(COGREC_SOURCE_DIR) + "/worlds/homemate_room.yaml";

struct Look {
  sim::SimFrame frame;
  recognition::OrganizedCloud cloud;
};

Look Capture(sim::TestBench* bench, const BasePose2d& base, double tilt_rad) {
  Look look;
  look.frame = bench->Capture(base, 0.0, tilt_rad);
  look.cloud = recognition::CloudFromFrame(look.frame.frame);
  return look;
}

RecognitionResult Recognise(const Look& look, bool merge) {
  RecognizerParams params;
  params.merge_parts_of_one_object = merge;
  const Recognizer recognizer(params,
                              recognition::ReadObjectModels(errand::DefaultObjectModelsPath()));
  return recognizer.Recognize(look.cloud, look.frame.frame.X_WC, look.frame.frame.rgb_intrinsics);
}

TEST(PartMergeTest, BowlSplitByItsRimIsOneObject) {
  sim::TestBench bench(SoloWorld(sim::LoadWorldConfig(kRoom), "white_bowl", 1.0, 2), {});
  // From 1.1 m at azimuth -49 deg about the table centre, looking 20 deg down into the bowl.
  const Look look = Capture(&bench, {1.821, 0.969, 130.93 * M_PI / 180.0}, -20.0 * M_PI / 180.0);

  const RecognitionResult split = Recognise(look, /*merge=*/false);
  const std::vector<int> parts = SegmentsOn(split, look.frame.labels, 1, 50);
  ASSERT_EQ(parts.size(), 2u) << "the view no longer splits the bowl: choose another";
  double best_part = 0.0;
  for (int id : parts) {
    const recognition::RecognizedObject& part = split.objects[id - 1];
    ASSERT_GE(part.best_model, 0);
    EXPECT_EQ(split.observation.objects[id - 1].best_match, "white_bowl");
    best_part = std::max(best_part, part.posteriors[part.best_model]);
  }
  // The split's mark: one part's occlusion boundary cells name the other as their occluder.
  int named = 0;
  for (int id : parts) {
    const int other = id == parts.front() ? parts.back() : parts.front();
    for (const auto& cell : split.objects[id - 1].occlusion.cells) {
      named += cell.occluder_segment_id == other;
    }
  }
  EXPECT_GT(named, 0);

  const RecognitionResult merged = Recognise(look, /*merge=*/true);
  const std::vector<int> whole = SegmentsOn(merged, look.frame.labels, 1, 50);
  ASSERT_EQ(whole.size(), 1u);
  const recognition::RecognizedObject& bowl = merged.objects[whole.front() - 1];
  EXPECT_EQ(merged.observation.objects[whole.front() - 1].best_match, "white_bowl");
  EXPECT_GE(bowl.posteriors[bowl.best_model], best_part);
  EXPECT_GE(bowl.posteriors[bowl.best_model], 0.9);
  EXPECT_EQ(merged.objects.size() + 1, split.objects.size());
}

// The yellow cup seen into from the cup_in_plain_view start (the errand's first look) splits
// into its body and its inside. Both parts and the whole cup are sure of the cup: the merge takes
// the union, so that the cup is one segment centred on the cup. (Until the contexts and the
// occluded-gap join changed, the body alone had more evidence than the whole and only the merge's
// tolerance joined them; the whole now has at least the body's, docs/recognition.md.)
TEST(PartMergeTest, CupSplitByItsRimIsOneObject) {
  sim::TestBench bench(
      sim::LoadWorldConfig(std::string(COGREC_SOURCE_DIR) + "/worlds/cup_in_plain_view.yaml"), {});
  const sim::RobotConfig& start = bench.world().robot;
  const auto cup = std::find_if(bench.physics().objects().begin(), bench.physics().objects().end(),
                                [](const sim::SettledObject& o) { return o.model == "yellow_cup"; });
  ASSERT_NE(cup, bench.physics().objects().end());
  const auto label = static_cast<std::uint16_t>(cup->label_id);
  Look look;
  look.frame = bench.Capture({start.start_x_m, start.start_y_m, start.start_yaw_rad},
                             1.3407 * M_PI / 180.0, -13.9259 * M_PI / 180.0);
  look.cloud = recognition::CloudFromFrame(look.frame.frame);

  const RecognitionResult split = Recognise(look, /*merge=*/false);
  const std::vector<int> parts = SegmentsOn(split, look.frame.labels, label, 50);
  ASSERT_EQ(parts.size(), 2u) << "the view no longer splits the cup: choose another";
  for (int id : parts) EXPECT_EQ(split.observation.objects[id - 1].best_match, "yellow_cup");

  const RecognitionResult merged = Recognise(look, /*merge=*/true);
  const std::vector<int> whole = SegmentsOn(merged, look.frame.labels, label, 50);
  ASSERT_EQ(whole.size(), 1u);
  const recognition::RecognizedObject& object = merged.objects[whole.front() - 1];
  EXPECT_EQ(merged.observation.objects[whole.front() - 1].best_match, "yellow_cup");
  EXPECT_GE(object.posteriors[object.best_model], 0.9);
  // The whole cup's box is centred on the cup's axis (its base centre), within 1 cm.
  const Eigen::Vector3d centre = merged.observation.objects[whole.front() - 1].center_W;
  EXPECT_LT((centre.head<2>() - cup->X_WO.translation().head<2>()).norm(), 0.01);
}

// Every segment of the room's first look, with and without the merge, lies on one object.
TEST(PartMergeTest, NoSegmentSpansTwoObjectsInTheRoom) {
  sim::TestBench bench(sim::LoadWorldConfig(kRoom), {});
  const sim::RobotConfig& start = bench.world().robot;
  for (const BasePose2d& base : {BasePose2d{start.start_x_m, start.start_y_m, start.start_yaw_rad},
                                 BasePose2d{1.925, 1.325, 150.07 * M_PI / 180.0}}) {
    const Look look = Capture(&bench, base, -20.0 * M_PI / 180.0);
    for (bool merge : {false, true}) {
      const RecognitionResult result = Recognise(look, merge);
      std::map<int, std::map<std::uint16_t, int>> on_label;  // segment id -> label -> pixels
      for (std::size_t i = 0; i < look.frame.labels.size(); ++i) {
        if (result.segments_image[i] != 0 && look.frame.labels[i] != 0) {
          ++on_label[result.segments_image[i]][look.frame.labels[i]];
        }
      }
      for (const auto& [id, labels] : on_label) {
        int total = 0, most = 0;
        for (const auto& [label, n] : labels) total += n, most = std::max(most, n);
        EXPECT_GE(most, 0.9 * total) << "segment " << id << (merge ? " (merge on)" : " (merge off)")
                                     << " at base " << base.x_m << ", " << base.y_m;
      }
    }
  }
}

// Real stacked boxes that no model knows (mOSD learn21 and learn23, three boxes each): the front
// end finds all three; the merge used to join two of them, which best-matched one bench box, at
// an evidence far below 0. A union must be explained (merge_min_union_evidence), so they stay
// apart.
TEST(PartMergeTest, RealBoxesNoModelExplainsStayApart) {
  const fs::path learn = fs::path(COGREC_SOURCE_DIR) / ".." / "shared" / "data" / "mOSD" / "learn";
  if (!fs::is_directory(learn)) {
    GTEST_SKIP() << learn.string() << " not found: the real scenes are not beside the tree";
  }
  const recognition::ObjectModelSet models =
      recognition::ReadObjectModels(errand::DefaultObjectModelsPath());
  RecognizerParams unexplained_unions;
  unexplained_unions.merge_min_union_evidence = -std::numeric_limits<double>::infinity();
  for (const char* scene : {"learn21", "learn23"}) {
    const fs::path file = learn / (std::string(scene) + ".pcd");
    const recognition::OrganizedCloud cloud = recognition::LoadOrganizedPcd(file.string());
    const std::vector<int> truth =
        recognition::MosdObjectOfPixel(recognition::LoadPcdUintField(file.string(), "label"));
    const auto score = [&](const RecognizerParams& params) {
      const Recognizer recognizer(params, models);
      std::vector<std::vector<int>> segments;
      for (const auto& context : recognizer.Recognize(cloud, std::nullopt, std::nullopt).front_end) {
        for (const auto& segment : context.segments) segments.push_back(segment.pixels);
      }
      return recognition::ScoreSegmentation(truth, segments, {});
    };
    const recognition::SegmentationScore now = score({});
    EXPECT_EQ(now.found, now.objects) << scene;
    EXPECT_EQ(now.glued, 0) << scene;
    EXPECT_GE(score(unexplained_unions).glued, 1)
        << scene << " no longer shows the merge's glue: choose another scene";
  }
}

}  // namespace
}  // namespace cogrec::training
