// `cogrec evaluate-segmentation --pictures DIR` end to end: a picture a scene, the rendered views'
// world files with a `cogrec render` line that renders the view again, and nothing left behind
// when the folder cannot be written.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sim/world_config.h"
#include "tests/app/run_cogrec.h"

namespace fs = std::filesystem;

namespace cogrec {
namespace {

using testing::RunCogrec;
using testing::RunResult;

const fs::path kMosdLearn =
    fs::path(COGREC_SOURCE_DIR) / ".." / "shared" / "data" / "mOSD" / "learn";

class EvaluateSegmentationCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cogrec_evaluate_segmentation_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
};

// The second line of a rendered view's world file: "# render it again: cogrec render ...".
std::string RenderCommand(const fs::path& world_file) {
  std::ifstream in(world_file);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  const std::string prefix = "# render it again: cogrec ";
  return line.rfind(prefix, 0) == 0 ? line.substr(prefix.size()) : "";
}

TEST_F(EvaluateSegmentationCliTest, RenderedViewsGetPicturesAndWorldsThatRenderAgain) {
  const fs::path pictures = dir_ / "pictures";
  const RunResult run = RunCogrec("evaluate-segmentation --rendered 2 --seed 7 --pictures " +
                                  pictures.string() + " --json " + (dir_ / "scores.json").string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  std::ifstream in(dir_ / "scores.json");
  const nlohmann::json scores = nlohmann::json::parse(in);
  ASSERT_EQ(scores.at("scenes").size(), 2u);
  for (const nlohmann::json& scene : scores.at("scenes")) {
    const std::string name = scene.at("scene");
    const cv::Mat picture = cv::imread((pictures / (name + ".png")).string());
    ASSERT_FALSE(picture.empty()) << name;
    EXPECT_EQ(picture.cols, 2 * 640);  // segments | truth
    EXPECT_EQ(picture.rows, 480);
    const fs::path world = pictures / (name + ".world.yaml");
    const sim::WorldConfig config = sim::LoadWorldConfig(world.string());
    EXPECT_FALSE(config.objects.empty()) << name;

    // The line renders the view again from the picture folder.
    std::string command = RenderCommand(world);
    ASSERT_FALSE(command.empty()) << world;
    const std::string out = (dir_ / ("render_" + name)).string();
    command.replace(command.find("render " + name), 7 + name.size(),
                    "render " + (pictures / name).string());
    command.replace(command.rfind("--out " + name), 6 + name.size(), "--out " + out);
    const RunResult render = RunCogrec(command);
    EXPECT_EQ(render.status, 0) << command << "\n" << render.stderr_text;
    EXPECT_TRUE(fs::exists(fs::path(out) / "labels.png")) << command;
  }
}

TEST_F(EvaluateSegmentationCliTest, RealScenesGetPictures) {
  if (!fs::is_directory(kMosdLearn)) {
    GTEST_SKIP() << kMosdLearn.string() << " not found: the real scenes are not beside the tree";
  }
  const fs::path pictures = dir_ / "pictures";
  const RunResult run = RunCogrec("evaluate-segmentation --mosd " +
                                  (kMosdLearn / "learn0.pcd").string() + " --pictures " +
                                  pictures.string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const cv::Mat picture = cv::imread((pictures / "learn0.png").string());
  ASSERT_FALSE(picture.empty());
  EXPECT_EQ(picture.cols, 2 * 640);
}

TEST_F(EvaluateSegmentationCliTest, AnUnwritablePictureFolderIsOneLineAndLeavesNothing) {
  std::ofstream(dir_ / "a_file") << "not a folder\n";
  const fs::path pictures = dir_ / "a_file" / "pictures";
  const RunResult run =
      RunCogrec("evaluate-segmentation --rendered 1 --pictures " + pictures.string());
  EXPECT_NE(run.status, 0);
  EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1)
      << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("a_file"), std::string::npos) << run.stderr_text;
  EXPECT_FALSE(fs::exists(pictures));
}

// With models the recognizer's segments are scored (after its joins and cuts); a models file that
// is not there is one line naming it.
TEST_F(EvaluateSegmentationCliTest, ModelsScoreTheRecognizersSegments) {
  const RunResult run = RunCogrec("evaluate-segmentation --rendered 1 --arrangements stacked "
                                  "--models " COGREC_TEST_OBJECT_MODELS);
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  EXPECT_NE(run.stdout_text.find("stacked"), std::string::npos) << run.stdout_text;
  EXPECT_NE(run.stdout_text.find("recognition with models"), std::string::npos)
      << run.stdout_text;

  const fs::path missing = dir_ / "no_models.json";
  const RunResult bad =
      RunCogrec("evaluate-segmentation --rendered 1 --models " + missing.string());
  EXPECT_EQ(bad.status, 1);
  EXPECT_EQ(bad.stderr_text,
            "cogrec: --models " + missing.string() + ": no such file\n");
}

// The lines of `help` that describe `flag` (its line and the wrapped lines after it).
std::string HelpOf(const std::string& help, const std::string& flag) {
  const std::size_t at = help.find("  " + flag + " ");
  if (at == std::string::npos) return "";
  std::size_t end = help.find("\n  -", at + 1);
  return help.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

// sensor-stats declares the rendered views' flags with evaluate-segmentation's declaration: the
// same help, range and error for each.
TEST_F(EvaluateSegmentationCliTest, SensorStatsSharesTheRenderedViewFlags) {
  const RunResult segmentation = RunCogrec("evaluate-segmentation --help");
  const RunResult sensor = RunCogrec("sensor-stats --help");
  ASSERT_EQ(segmentation.status, 0);
  ASSERT_EQ(sensor.status, 0);
  for (const char* flag : {"--world", "--seed", "--context"}) {
    const std::string help = HelpOf(sensor.stdout_text, flag);
    EXPECT_FALSE(help.empty()) << flag << "\n" << sensor.stdout_text;
    EXPECT_EQ(help, HelpOf(segmentation.stdout_text, flag)) << flag;
  }
  EXPECT_NE(HelpOf(sensor.stdout_text, "--rendered").find("at least 0"), std::string::npos)
      << sensor.stdout_text;
  for (const char* command : {"evaluate-segmentation", "sensor-stats"}) {
    const RunResult bad = RunCogrec(std::string(command) + " --rendered 1 --context vulkan");
    EXPECT_EQ(bad.status, 1) << command;
    EXPECT_EQ(bad.stderr_text,
              "cogrec: --context: unknown GL context 'vulkan' (valid: osmesa, egl)\n")
        << command;
  }
}

}  // namespace
}  // namespace cogrec
