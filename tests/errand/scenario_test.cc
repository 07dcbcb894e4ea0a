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
