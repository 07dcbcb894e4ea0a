// `cogrec recognize` end to end: a rendered frame, a real mOSD capture, and the one-line errors.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/app/run_cogrec.h"
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

namespace fs = std::filesystem;

namespace cogrec {
namespace {

using testing::RunCogrec;
using testing::RunResult;

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

class RecognizeCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("cogrec_recognize_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    out_ = root_ / "out";
  }
  void TearDown() override { fs::remove_all(root_); }

  // Expects a failure with exactly one line on stderr containing `text`, and no output dir.
  void ExpectOneLineError(const std::string& args, const std::string& text) {
    const RunResult run = RunCogrec("recognize " + args + " --out " + out_.string());
    EXPECT_NE(run.status, 0) << args;
    EXPECT_NE(run.stderr_text.find(text), std::string::npos) << args << ": " << run.stderr_text;
    EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1)
        << run.stderr_text;
    EXPECT_FALSE(fs::exists(out_)) << args << ": no half-written output on error";
  }

  // Checks the files every successful run writes; returns the json.
  nlohmann::json ExpectOutput(int width, int height) {
    const nlohmann::json json = ReadJson(out_ / "recognition.json");
    const cv::Mat segments = cv::imread((out_ / "segments.png").string(), cv::IMREAD_UNCHANGED);
    EXPECT_EQ(segments.type(), CV_16UC1);
    EXPECT_EQ(segments.cols, width);
    EXPECT_EQ(segments.rows, height);
    EXPECT_TRUE(fs::exists(out_ / "segments_preview.png"));
    double max_k = 0.0;
    cv::minMaxLoc(segments, nullptr, &max_k);
    EXPECT_EQ(static_cast<std::size_t>(max_k), json["objects"].size());
    for (const char* stage : {"contexts", "octree", "segmentation", "occlusion", "observation"}) {
      EXPECT_TRUE(json["timings_ms"].contains(stage)) << stage;
    }
    for (const nlohmann::json& object : json["objects"]) {
      EXPECT_TRUE(object["best_match"].is_null());
      EXPECT_GT(object["box"]["height_m"].get<double>(), 0.0);
      EXPECT_EQ(object["feature_confidence"].size(), 11u);
      for (const auto& [name, c] : object["feature_confidence"].items()) {
        EXPECT_GE(c.get<double>(), 0.0) << name;
        EXPECT_LE(c.get<double>(), 1.0) << name;
      }
    }
    return json;
  }

  fs::path root_;
  fs::path out_;
};

TEST_F(RecognizeCliTest, RecognizesARenderedFrame) {
  const fs::path frame = root_ / "frame";
  const RunResult render =
      RunCogrec("render worlds/homemate_room.yaml --seed 3 --out " + frame.string());
  ASSERT_EQ(render.status, 0) << render.stderr_text;
  const RunResult run = RunCogrec("recognize --frame " + frame.string() + " --out " + out_.string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  EXPECT_NE(run.stdout_text.find("wrote"), std::string::npos);
  const nlohmann::json json = ExpectOutput(640, 480);
  EXPECT_EQ(json["world_frame"], "world");
  EXPECT_GE(json["contexts"].size(), 1u);
  EXPECT_GE(json["objects"].size(), 3u);
  // Every object is measured; without models none is classified.
  for (const nlohmann::json& object : json["objects"]) {
    EXPECT_GT(object["geometric_features"]["height_m"].get<double>(), 0.0);
    EXPECT_TRUE(object["sift_keypoint_count"].is_number());
    EXPECT_TRUE(object["colour_clusters"].is_array());
    EXPECT_TRUE(object["best_match"].is_null());
  }
  EXPECT_NE(json["note"].get<std::string>().find("no --models"), std::string::npos);

  // A second run replaces the previous output.
  const RunResult again = RunCogrec("recognize --frame " + frame.string() + " --out " + out_.string());
  EXPECT_EQ(again.status, 0) << again.stderr_text;
}

// Issue 15's limits: a frame without a single depth reading (the camera covered, or a sensor that
// gave nothing) is recognized as empty, not an error and not a crash.
TEST_F(RecognizeCliTest, AFrameWithoutAnyDepthReadingIsEmpty) {
  const fs::path frame = root_ / "frame";
  const RunResult render =
      RunCogrec("render worlds/homemate_room.yaml --seed 3 --out " + frame.string());
  ASSERT_EQ(render.status, 0) << render.stderr_text;
  ASSERT_TRUE(cv::imwrite((frame / "depth.png").string(), cv::Mat::zeros(480, 640, CV_16UC1)));
  const RunResult run = RunCogrec("recognize --frame " + frame.string() + " --out " + out_.string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const nlohmann::json json = ExpectOutput(640, 480);
  EXPECT_EQ(json["contexts"].size(), 0u);
  EXPECT_EQ(json["objects"].size(), 0u);
}

TEST_F(RecognizeCliTest, RecognizesAKinectCapture) {
  const fs::path pcd = fs::path(COGREC_SOURCE_DIR) / "../shared/data/mOSD/learn/learn29.pcd";
  if (!fs::exists(pcd)) GTEST_SKIP() << pcd << " is absent";
  const RunResult run = RunCogrec("recognize --cloud " + pcd.string() + " --out " + out_.string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const nlohmann::json json = ExpectOutput(640, 480);
  EXPECT_EQ(json["world_frame"], "camera_levelled");
  EXPECT_TRUE(json["intrinsics"]["fitted"].get<bool>());
  EXPECT_NEAR(json["intrinsics"]["fx"].get<double>(), 525.0, 5.0);
  EXPECT_EQ(json["objects"].size(), 2u);
  ASSERT_GE(json["contexts"].size(), 1u);
  EXPECT_NEAR(json["contexts"][0]["height_m"].get<double>(), 0.0, 1e-6);
}

TEST_F(RecognizeCliTest, BadInputsAreOneLineErrors) {
  ExpectOneLineError("--cloud " + (root_ / "missing.pcd").string(), "missing.pcd");
  ExpectOneLineError("--frame " + root_.string(), "frame.json");
  ExpectOneLineError("--frame " + (root_ / "nowhere").string(), "nowhere");
  ExpectOneLineError("", "--frame");
  ExpectOneLineError("--frame a --cloud b.pcd", "excludes");
  {
    std::ofstream bad(root_ / "flat.pcd");
    bad << "VERSION .7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
           "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
           "0 0 1 0\n0 0 1 0\n";
  }
  ExpectOneLineError("--cloud " + (root_ / "flat.pcd").string(), "flat.pcd");
  {
    std::ofstream bad(root_ / "grey.pcd");
    bad << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
           "WIDTH 640\nHEIGHT 480\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 307200\nDATA ascii\n";
    for (int i = 0; i < 640 * 480; ++i) bad << "nan nan nan\n";
  }
  ExpectOneLineError("--cloud " + (root_ / "grey.pcd").string(), "grey.pcd");
  const fs::path pcd = fs::path(COGREC_SOURCE_DIR) / "../shared/data/mOSD/learn/learn29.pcd";
  if (fs::exists(pcd)) {
    ExpectOneLineError("--cloud " + pcd.string() + " --models " + (root_ / "none.yaml").string(),
                       "none.yaml");
    ExpectOneLineError("--cloud " + pcd.string() + " --target yellow_cup",
                       "--target yellow_cup needs --models FILE");
    std::ofstream(root_ / "garbage.json") << "{\"format\": \"something else\"}";
    ExpectOneLineError("--cloud " + pcd.string() + " --models " + (root_ / "garbage.json").string(),
                       "garbage.json");
  }
}

}  // namespace
}  // namespace cogrec
