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

namespace cogrec::recognition {
namespace {

namespace fs = std::filesystem;

const fs::path kLearnDir = fs::path(COGREC_SOURCE_DIR) / ".." / "shared" / "data" / "mOSD" / "learn";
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

Scene LoadScene(const std::string& name) {
  const std::string path = (kLearnDir / (name + ".pcd")).string();
  return {name, LoadOrganizedPcd(path), LoadPcdUintField(path, "label")};
}

bool IsTable(std::uint32_t label) { return label >= 1 && label <= 9; }

// Object-level scores of one scene: an object (label / 10 >= 2, parts merged) is found when one
// segment covers it with intersection-over-union >= 0.5; a segment that covers no object so is
// extra.
struct Score {
  int objects = 0;
  int found = 0;
  int segments = 0;
  int extra = 0;
};

Score ScoreSegments(const std::vector<std::uint32_t>& labels,
                    const std::vector<std::vector<int>>& segments) {
  std::map<int, int> object_size;
  for (std::uint32_t label : labels) {
    if (label / 10 >= 2) ++object_size[label / 10];
  }
  Score score;
  score.objects = static_cast<int>(object_size.size());
  score.segments = static_cast<int>(segments.size());
  std::map<int, bool> found;
  for (const std::vector<int>& segment : segments) {
    std::map<int, int> common;
    for (int i : segment) {
      if (labels[i] / 10 >= 2) ++common[labels[i] / 10];
    }
    bool matched = false;
    for (const auto& [object, n] : common) {
      const double iou = static_cast<double>(n) / (object_size[object] + segment.size() - n);
      if (iou >= 0.5) found[object] = matched = true;
    }
    if (!matched) ++score.extra;
  }
  score.found = static_cast<int>(found.size());
  return score;
}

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
  Score ours_total, baseline_total;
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
    const Score ours = ScoreSegments(scene.labels, segments);
    const Score classic = ScoreSegments(scene.labels, baseline.clusters);
    const double ours_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    const double classic_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
    std::printf("%-8s %7d | %10d %4d %5d %4.0f | %13d %4d %5d %4.0f\n", name, ours.objects,
                ours.found, ours.segments, ours.extra, ours_ms, classic.found, classic.segments,
                classic.extra, classic_ms);
    ours_total.objects += ours.objects, ours_total.found += ours.found;
    ours_total.segments += ours.segments, ours_total.extra += ours.extra;
    baseline_total.found += classic.found, baseline_total.extra += classic.extra;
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

}  // namespace
}  // namespace cogrec::recognition
