// Scenarios load strictly, and every error names the file, the key and the rule before anything
// is simulated.
#include "errand/scenario.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/input_error.h"

namespace cogrec::errand {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = COGREC_SOURCE_DIR;

std::string ErrorOf(const std::string& path) {
  try {
    LoadScenario(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

class ScenarioFileTest : public ::testing::Test {
 protected:
  // A scenario in the temp dir; WORLDS in `text` stands for the shipped worlds/ folder.
  std::string Write(std::string text) {
    for (std::size_t at; (at = text.find("WORLDS")) != std::string::npos;) {
      text.replace(at, 6, (kSource / "worlds").string());
    }
    path_ = fs::temp_directory_path() / ("scenario_test_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(path_) << text;
    return path_.string();
  }
  void TearDown() override { fs::remove(path_); }
  fs::path path_;
};

TEST(ScenarioTest, ShippedScenariosLoad) {
  for (const char* name : {"paper_case_study", "cup_in_plain_view", "cup_absent", "dim_light"}) {
    const Scenario scenario = LoadScenario((kSource / "scenarios" / (std::string(name) + ".yaml")).string());
    EXPECT_EQ(scenario.name, name);
    EXPECT_EQ(scenario.target, "yellow_cup");
    EXPECT_EQ(scenario.search.planner, "proposed");
    EXPECT_EQ(scenario.target_in_world, std::string(name) != "cup_absent") << name;
  }
}

TEST(ScenarioTest, LightScaleDimsEveryLight) {
  const Scenario bright = LoadScenario((kSource / "scenarios/paper_case_study.yaml").string());
  const Scenario dim = LoadScenario((kSource / "scenarios/dim_light.yaml").string());
  ASSERT_EQ(bright.world.lights.size(), dim.world.lights.size());
  EXPECT_DOUBLE_EQ(dim.world.lights[0].intensity, 0.15 * bright.world.lights[0].intensity);
  EXPECT_DOUBLE_EQ(dim.world.ambient, 0.15 * bright.world.ambient);
}

// `backend: hw` with its hw block, read as strictly as the rest; on a build without ROS the
// scenario says exactly that.
TEST_F(ScenarioFileTest, BackendHwReadsTheHwBlockOrSaysTheBuildHasNoRos) {
  const std::string path = Write(
      "world: WORLDS/homemate_room.yaml\ntarget: yellow_cup\nbackend: hw\n"
      "hw: {camera: freenect, frames: {camera: kinect_rgb}, timeouts: {capture_s: 3}}\n");
  if (!hw::HwBackendBuilt()) {
    EXPECT_EQ(ErrorOf(path).rfind(path + ": backend: hw needs the ROS 1 backend, which this "
                                         "build does not have",
                                  0),
              0u)
        << ErrorOf(path);
    return;
  }
  const Scenario scenario = LoadScenario(path);
  EXPECT_EQ(scenario.backend, Scenario::Backend::kHw);
  ASSERT_TRUE(scenario.hw.has_value());
  EXPECT_EQ(scenario.hw->camera, hw::CameraSource::kFreenect);
  EXPECT_EQ(scenario.hw->camera_frame, "kinect_rgb");
  EXPECT_EQ(scenario.hw->base_frame, "base_link");
  EXPECT_DOUBLE_EQ(scenario.hw->capture_timeout_s, 3.0);
}

// The hw block's move and head timeouts are the errand loop's: one struct, one default, one rule.
TEST_F(ScenarioFileTest, HwMotionTimeoutsReachTheErrandLoop) {
  const Scenario sim = LoadScenario((kSource / "scenarios/paper_case_study.yaml").string());
  EXPECT_DOUBLE_EQ(ErrandParamsOf(sim).timeouts.move_s, MotionTimeouts{}.move_s);
  EXPECT_DOUBLE_EQ(ErrandParamsOf(sim).timeouts.head_s, MotionTimeouts{}.head_s);
  EXPECT_DOUBLE_EQ(MoveGoal{}.timeout_s, MotionTimeouts{}.move_s);

  ErrandParams params;
  params.timeouts.head_s = 0.0;
  std::string error;
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_EQ(error, "timeouts.head_s: must be positive, got 0");

  if (!hw::HwBackendBuilt()) GTEST_SKIP() << "this build has no ROS backend";
  const std::string head = "world: WORLDS/homemate_room.yaml\ntarget: yellow_cup\nbackend: hw\n";
  const Scenario robot = LoadScenario(Write(head + "hw: {timeouts: {move_s: 30, head_s: 4}}\n"));
  EXPECT_DOUBLE_EQ(ErrandParamsOf(robot).timeouts.move_s, 30.0);
  EXPECT_DOUBLE_EQ(ErrandParamsOf(robot).timeouts.head_s, 4.0);
  const std::string path = Write(head + "hw: {timeouts: {head_s: -1}}\n");
  EXPECT_EQ(ErrorOf(path), path + ": hw.timeouts.head_s: must be a positive number, got -1");
}

TEST_F(ScenarioFileTest, HwBlockErrorsNameTheKey) {
  if (!hw::HwBackendBuilt()) GTEST_SKIP() << "this build has no ROS backend";
  const std::string head = "world: WORLDS/homemate_room.yaml\ntarget: yellow_cup\nbackend: hw\n";
  std::string path = Write(head + "hw: {camera: webcam}\n");
  EXPECT_EQ(ErrorOf(path), path + ": hw.camera: unknown value 'webcam' (valid: ros, freenect)");
  path = Write(head + "hw: {timeouts: {capture_s: 0}}\n");
  EXPECT_EQ(ErrorOf(path), path + ": hw.timeouts.capture_s: must be a positive number, got 0");
  path = Write(head + "hw: {head: {pan_topic: /pan}}\n");
  EXPECT_EQ(ErrorOf(path).rfind(path + ": hw.head", 0), 0u) << ErrorOf(path);
  EXPECT_NE(ErrorOf(path).find("pan_topic"), std::string::npos) << ErrorOf(path);
  path = Write(head + "hw: {frames: {map: 'my map'}}\n");
  EXPECT_EQ(ErrorOf(path), path + ": hw.frames.map: must be a ROS name without spaces, got 'my map'");
  // A hw block on a sim scenario is a mistake, not ignored.
  path = Write("world: WORLDS/homemate_room.yaml\ntarget: yellow_cup\nhw: {}\n");
  EXPECT_EQ(ErrorOf(path), path + ": hw: only with backend: hw (this scenario runs on the sim)");
}

TEST_F(ScenarioFileTest, UnknownTargetListsTheCatalogue) {
  const std::string path = Write("world: WORLDS/homemate_room.yaml\ntarget: teapot\n");
  const std::string error = ErrorOf(path);
  EXPECT_NE(error.find(path + ": target: unknown model 'teapot'"), std::string::npos) << error;
  EXPECT_NE(error.find("yellow_cup"), std::string::npos) << error;
}

TEST_F(ScenarioFileTest, UnknownPlannerListsTheValidOnes) {
  const std::string path =
      Write("world: WORLDS/homemate_room.yaml\ntarget: yellow_cup\nsearch: {planner: greedy}\n");
  EXPECT_EQ(ErrorOf(path), path + ": search.planner: unknown value 'greedy' (valid: proposed, "
                                  "random, nearest, coverage, occlusion_blind)");
}

TEST_F(ScenarioFileTest, MissingWorldFileIsNamed) {
  const std::string path = Write("world: WORLDS/nowhere.yaml\ntarget: yellow_cup\n");
  EXPECT_NE(ErrorOf(path).find(path + ": world: file not found"), std::string::npos)
      << ErrorOf(path);
}

TEST_F(ScenarioFileTest, UnknownKeyIsAnError) {
  const std::string path =
      Write("world: WORLDS/homemate_room.yaml\ntarget: yellow_cup\nbudgett: 3\n");
  EXPECT_NE(ErrorOf(path).find(path + ": budgett: unknown key"), std::string::npos)
      << ErrorOf(path);
}

}  // namespace
}  // namespace cogrec::errand
