// Real Kinect scenes of the mOSD learn set (../shared/data/mOSD/learn): contexts, intrinsics and
// object-level segmentation recall against the ground-truth labels, beside the classic PCL
// pipeline (RANSAC plane, polygonal prism, Euclidean clustering at 2 cm).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "recognition/baseline_pipeline.h"
#include "recognition/cloud_io.h"
#include "recognition/front_end.h"
#include "recognition/mosd.h"
#include "recognition/segmentation_score.h"

namespace cogrec::recognition {
namespace {

namespace fs = std::filesystem;

const fs::path kMosdDir = fs::path(COGREC_SOURCE_DIR) / ".." / "shared" / "data" / "mOSD";
const fs::path kLearnDir = kMosdDir / "learn";
const char* const kScenes[] = {"learn0",  "learn5",  "learn17", "learn20", "learn25",
                               "learn26", "learn27", "learn28", "learn29", "learn30",
                               "learn31", "learn32", "learn33", "learn38", "learn41"};

#define SKIP_WITHOUT_MOSD()                                                              \
  if (!fs::is_directory(kLearnDir)) {                                                    \
    GTEST_SKIP() << kLearnDir.string() << " not found: ../shared/data/mOSD/learn not found"; \
  }

struct Scene {
  std::string name;
  OrganizedCloud cloud;
  std::vector<std::uint32_t> labels;
};

Scene LoadScene(const std::string& name, const fs::path& dir = kLearnDir) {
  const std::string path = (dir / (name + ".pcd")).string();
  return {name, LoadOrganizedPcd(path), LoadPcdUintField(path, "label")};
}

bool IsTable(std::uint32_t label) { return label >= 1 && label <= 9; }

TEST(Mosd, IntrinsicsFitTheKinect) {
  SKIP_WITHOUT_MOSD();
  const CameraIntrinsics K = FitIntrinsics(LoadScene("learn0").cloud);
  EXPECT_NEAR(K.fx, 525.0, 1.0);
  EXPECT_NEAR(K.fy, 525.0, 1.0);
  EXPECT_NEAR(K.cx, 319.5, 1.0);
  EXPECT_NEAR(K.cy, 239.5, 1.0);
}

TEST(Mosd, TablePlaneIsFoundInEveryScene) {
  SKIP_WITHOUT_MOSD();
  for (const char* name : kScenes) {
    const Scene scene = LoadScene(name);
    const std::vector<Context> contexts = FindContexts(scene.cloud, std::nullopt);
    ASSERT_FALSE(contexts.empty()) << name;
    const Context& table = contexts[0];
    int on_table = 0, table_total = 0;
    for (int i : table.inlier_pixels) on_table += IsTable(scene.labels[i]);
    for (std::uint32_t label : scene.labels) table_total += IsTable(label);
    const double precision = static_cast<double>(on_table) / table.inlier_pixels.size();
    const double recall = static_cast<double>(on_table) / table_total;
    std::printf("%-8s table precision %.3f recall %.3f\n", name, precision, recall);
    EXPECT_GT(precision, 0.97) << name;
    EXPECT_GT(recall, 0.85) << name;
  }
}

// Segmentation as shipped (the concave-crease test at 15 degrees) and with the crease test off,
// which merges stacked flush boxes here (docs/recognition.md).
class MosdSegmentation : public ::testing::TestWithParam<double> {};

TEST_P(MosdSegmentation, RecallBeatsTheClassicPipeline) {
  SKIP_WITHOUT_MOSD();
  FrontEndParams params;
  if (GetParam() >= 0.0) params.segmentation.min_crease_rise_rad = GetParam();
  using Clock = std::chrono::steady_clock;
  SegmentationScore ours_total, baseline_total;
  double ours_s = 0.0, baseline_s = 0.0;
  std::printf("scene    objects | ours found segs extra   ms | classic found segs extra   ms\n");
  for (const char* name : kScenes) {
    const Scene scene = LoadScene(name);
    const auto t0 = Clock::now();
    const std::vector<ContextSegments> result =
        RunFrontEnd(scene.cloud, std::nullopt, std::nullopt, params);
    const auto t1 = Clock::now();
    const BaselineResult baseline = RunClassicPclPipeline(scene.cloud);
    const auto t2 = Clock::now();
    std::vector<std::vector<int>> segments;
    for (const ContextSegments& context : result) {
      for (const ObjectSegment& segment : context.segments) segments.push_back(segment.pixels);
    }
    const std::vector<int> truth = MosdObjectOfPixel(scene.labels);
    const SegmentationScore ours = ScoreSegmentation(truth, segments);
    const SegmentationScore classic = ScoreSegmentation(truth, baseline.clusters);
    const double ours_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    const double classic_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
    std::printf("%-8s %7d | %10d %4d %5d %4.0f | %13d %4d %5d %4.0f\n", name, ours.objects,
                ours.found, ours.segments, ours.extra, ours_ms, classic.found, classic.segments,
                classic.extra, classic_ms);
    ours_total += ours;
    baseline_total += classic;
    ours_s += ours_ms / 1000.0, baseline_s += classic_ms / 1000.0;
  }
  const int n = static_cast<int>(std::size(kScenes));
  const double recall = static_cast<double>(ours_total.found) / ours_total.objects;
  const double baseline_recall = static_cast<double>(baseline_total.found) / ours_total.objects;
  const double extra_per_scene = static_cast<double>(ours_total.extra) / n;
  std::printf("ours: %d of %d objects (recall %.3f), %.2f extra segments a scene, %.1f ms a frame\n",
              ours_total.found, ours_total.objects, recall, extra_per_scene, 1000.0 * ours_s / n);
  std::printf("classic: %d of %d (recall %.3f), %.2f extra segments a scene, %.1f ms a frame\n",
              baseline_total.found, ours_total.objects, baseline_recall,
              static_cast<double>(baseline_total.extra) / n, 1000.0 * baseline_s / n);
  ::testing::Test::RecordProperty("objects", ours_total.objects);
  ::testing::Test::RecordProperty("found", ours_total.found);
  ::testing::Test::RecordProperty("extra_segments", ours_total.extra);
  ::testing::Test::RecordProperty("classic_found", baseline_total.found);
  EXPECT_EQ(ours_total.objects, 35);
  if (GetParam() == 0.0) {
    // Without the crease test 29 of 35 are found, kept so that it cannot slip back.
    EXPECT_GE(ours_total.found, 29);
  } else {
    // The goal, as shipped: recall >= 0.9 (32 of 35; 33 are found).
    EXPECT_GE(recall, 0.9);
  }
  EXPECT_GE(ours_total.found, baseline_total.found + 3);
  EXPECT_LE(extra_per_scene, 1.0);
}

// -1: the shipped default (the crease test at 15 degrees); 0: the crease test off.
INSTANTIATE_TEST_SUITE_P(AsShippedAndCreaseOff, MosdSegmentation, ::testing::Values(-1.0, 0.0),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return info.param == 0.0 ? std::string("crease_off")
                                                    : std::string("as_shipped");
                         });

std::vector<std::vector<int>> FrontEndSegments(const OrganizedCloud& cloud) {
  std::vector<std::vector<int>> segments;
  for (const ContextSegments& context : RunFrontEnd(cloud, std::nullopt, std::nullopt)) {
    for (const ObjectSegment& segment : context.segments) segments.push_back(segment.pixels);
  }
  return segments;
}

// Every scene in ../shared/data/mOSD (the 45 learn scenes, the mixed and complex test scenes), per
// category, held to issue 12's bar: recall 0.92 on the learn set and 0.85 on each test category
// (with the concave fold at 17 degrees: learn 107 of 112, mixed 30 of 31, complex 40 of 46).
TEST(Mosd, RecallPerCategoryOverEveryScene) {
  SKIP_WITHOUT_MOSD();
  std::map<std::string, SegmentationScore> by_category;
  SegmentationScore learn;
  for (const fs::path& dir : {kLearnDir, kMosdDir / "test"}) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() != ".pcd") continue;
      const Scene scene = LoadScene(entry.path().stem().string(), dir);
      const SegmentationScore score =
          ScoreSegmentation(MosdObjectOfPixel(scene.labels), FrontEndSegments(scene.cloud));
      by_category[MosdCategory(scene.name)] += score;
      if (dir == kLearnDir) learn += score;
    }
  }
  for (const auto& [category, score] : by_category) {
    std::printf("%-18s %3d of %3d (recall %.3f), %d extra, %d glued\n", category.c_str(),
                score.found, score.objects, score.Recall(), score.extra, score.glued);
  }
  std::printf("learn set: %d of %d (recall %.3f)\n", learn.found, learn.objects, learn.Recall());
  EXPECT_EQ(learn.objects, 112);
  EXPECT_GE(learn.Recall(), 0.92);
  ASSERT_EQ(by_category.count("mixed"), 1u);
  ASSERT_EQ(by_category.count("complex"), 1u);
  EXPECT_GE(by_category["mixed"].Recall(), 0.85);
  EXPECT_GE(by_category["complex"].Recall(), 0.85);
}

// test55 (14 objects, heavy clutter): the objects cut the visible table into pieces, and the
// largest piece alone left half of them outside every context, the rest of the table was a second
// context and a book's top a third. The whole plane is one context, and its volume of interest
// holds the objects.
TEST(Mosd, OneContextCoversEveryObjectOfAClutteredTable) {
  SKIP_WITHOUT_MOSD();
  const Scene scene = LoadScene("test55", kMosdDir / "test");
  const std::vector<Context> contexts = FindContexts(scene.cloud, std::nullopt);
  ASSERT_EQ(contexts.size(), 1u);
  std::vector<char> in_voi(scene.labels.size(), 0);
  for (int i : contexts[0].voi_pixels) in_voi[i] = 1;
  // Per object: its points, and those in the volume of interest.
  std::map<int, std::pair<int, int>> points;
  for (std::size_t i = 0; i < scene.labels.size(); ++i) {
    if (scene.labels[i] < 20 || !scene.cloud.IsValid(static_cast<int>(i))) continue;
    auto& [all, covered] = points[scene.labels[i] / 10];
    ++all;
    covered += in_voi[i];
  }
  int held = 0;
  for (const auto& [object, count] : points) {
    std::printf("test55 object %2d: %4d of %4d points in the volume of interest\n", object,
                count.second, count.first);
    held += 2 * count.second >= count.first;
  }
  EXPECT_EQ(points.size(), 14u);
  // All but one hold at least half their points there; the one is a flat board whose points
  // (about 1 cm above the table) lie inside the plane's inlier band.
  EXPECT_GE(held, 13);
}

}  // namespace
}  // namespace cogrec::recognition
