// `cogrec render` end to end: the files it writes, and the one-line errors it gives.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "frame_io/frame_dir.h"
#include "tests/app/run_cogrec.h"

namespace fs = std::filesystem;

namespace cogrec {
namespace {

using testing::RunCogrec;
using testing::RunResult;

class RenderCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = fs::temp_directory_path() /
           ("cogrec_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(out_);
  }
  void TearDown() override { fs::remove_all(out_); }

  // Expects a failure with exactly one line on stderr containing `text`, and no output dir.
  void ExpectOneLineError(const std::string& args, const std::string& text) {
    const RunResult run = RunCogrec(args + " --out " + out_.string());
    EXPECT_NE(run.status, 0) << args;
    EXPECT_NE(run.stderr_text.find(text), std::string::npos) << run.stderr_text;
    EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1)
        << run.stderr_text;
    EXPECT_FALSE(fs::exists(out_)) << "no half-written output on error";
  }

  fs::path out_;
};

TEST_F(RenderCliTest, WritesEveryFileOfTheFrameDirectory) {
  const RunResult run = RunCogrec("render worlds/homemate_room.yaml --seed 3 --out " + out_.string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  EXPECT_NE(run.stdout_text.find("wrote"), std::string::npos);

  const cv::Mat rgb = cv::imread((out_ / "rgb.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(rgb.cols, 640);
  EXPECT_EQ(rgb.rows, 480);
  const cv::Mat depth = cv::imread((out_ / "depth.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(depth.type(), CV_16UC1);
  const cv::Mat labels = cv::imread((out_ / "labels.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(labels.type(), CV_16UC1);
  EXPECT_TRUE(fs::exists(out_ / "preview.png"));

  std::ifstream json_file(out_ / "frame.json");
  const nlohmann::json json = nlohmann::json::parse(json_file);
  EXPECT_EQ(json["fx"], 525.0);
  EXPECT_EQ(json["fy"], 525.0);
  EXPECT_EQ(json["cx"], 319.5);
  EXPECT_EQ(json["cy"], 239.5);
  EXPECT_EQ(json["width"], 640);
  EXPECT_EQ(json["height"], 480);
  EXPECT_EQ(json["seed"], 3);
  EXPECT_EQ(json["context"], "osmesa");
  EXPECT_NE(json["world"].get<std::string>().find("homemate_room.yaml"), std::string::npos);
  ASSERT_EQ(json["X_WC"].size(), 4u);
  bool has_cup = false;
  for (const auto& [id, object] : json["objects"].items()) {
    has_cup |= object["model"] == "yellow_cup";
  }
  EXPECT_TRUE(has_cup);

  // The organized cloud agrees with depth.png pixel for pixel.
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile((out_ / "cloud.pcd").string(), cloud), 0);
  ASSERT_EQ(cloud.width, 640u);
  ASSERT_EQ(cloud.height, 480u);
  int mismatches = 0;
  for (int v = 0; v < 480; v += 3) {
    for (int u = 0; u < 640; u += 3) {
      const auto& p = cloud.at(u, v);
      const std::uint16_t mm = depth.at<std::uint16_t>(v, u);
      if ((mm == 0) != std::isnan(p.z) || (mm != 0 && std::abs(p.z * 1000.0f - mm) > 0.6f)) {
        ++mismatches;
      }
    }
  }
  EXPECT_EQ(mismatches, 0);

  // The directory reads back as the frame it was.
  const RgbdFrame frame = ReadFrameDir(out_.string());
  EXPECT_EQ(frame.rgb_intrinsics.fx, 525.0);
  EXPECT_EQ(frame.raw_disparity.size(), 640u * 480u);
  EXPECT_EQ(frame.depth_raw_m.size(), 640u * 480u);
}

TEST_F(RenderCliTest, SameSeedWritesTheSameImages) {
  ASSERT_EQ(RunCogrec("render worlds/homemate_room.yaml --seed 9 --out " + out_.string()).status, 0);
  const cv::Mat first = cv::imread((out_ / "depth.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(RunCogrec("render worlds/homemate_room.yaml --seed 9 --out " + out_.string()).status, 0);
  const cv::Mat second = cv::imread((out_ / "depth.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::countNonZero(first != second), 0);
}

TEST_F(RenderCliTest, BadInputIsOneClearLine) {
  ExpectOneLineError("render worlds/homemate_room.yaml --context vulkan",
                     "--context: unknown GL context 'vulkan' (valid: osmesa, egl)");
  ExpectOneLineError("render worlds/homemate_room.yaml --robot 1,2",
                     "--robot: expected X,Y,YAW_DEG");
  ExpectOneLineError("render worlds/no_such_world.yaml",
                     "worlds/no_such_world.yaml: cannot read: no such file");
  ExpectOneLineError("render worlds/homemate_room.yaml --robot 1.1,1.8,0",
                     "would stand inside furniture");
  ExpectOneLineError("render worlds/homemate_room.yaml --tilt -80", "outside the tilt joint's limits");
  ExpectOneLineError("render worlds/homemate_room.yaml --frobnicate", "--frobnicate");
}

TEST_F(RenderCliTest, RefusesToReplaceADirectoryThatIsNotAFrame) {
  fs::create_directories(out_);
  std::ofstream(out_ / "notes.txt") << "keep me\n";
  const RunResult run = RunCogrec("render worlds/homemate_room.yaml --out " + out_.string());
  EXPECT_NE(run.status, 0);
  EXPECT_NE(run.stderr_text.find("is not a frame directory"), std::string::npos);
  EXPECT_TRUE(fs::exists(out_ / "notes.txt"));
}

TEST_F(RenderCliTest, HelpDescribesEveryFlag) {
  const RunResult run = RunCogrec("render --help");
  EXPECT_EQ(run.status, 0);
  for (const char* flag : {"--robot", "--pan", "--tilt", "--context", "--seed", "--ideal", "--out"}) {
    EXPECT_NE(run.stdout_text.find(flag), std::string::npos) << flag;
  }
}

}  // namespace
}  // namespace cogrec
