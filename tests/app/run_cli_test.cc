// `cogrec run`: the report it writes, and bad input as one line before anything is rendered.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_cogrec.h"

namespace cogrec {
namespace {

namespace fs = std::filesystem;
using testing::RunCogrec;

class RunCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cogrec_run_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // A scenario file in the temporary directory that uses the shipped world.
  std::string Scenario(const std::string& name, const std::string& body) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << "world: " << COGREC_SOURCE_DIR << "/worlds/homemate_room.yaml\n"
                        << body;
    return path.string();
  }
  fs::path dir_;
};

int LineCount(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST_F(RunCliTest, CaseStudyWritesTheReport) {
  const fs::path out = dir_ / "report";
  const auto run = RunCogrec("run scenarios/paper_case_study.yaml --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  // One progress line per pose on stderr.
  const nlohmann::json result = nlohmann::json::parse(std::ifstream(out / "result.json"));
  const int poses = result.at("poses");
  EXPECT_EQ(LineCount(run.stderr_text), poses) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("pose 1 at (0.40, 0.40)"), std::string::npos);
  for (const char* key : {"scenario", "target", "planner", "seed", "found", "poses", "estimate_m",
                          "truth_m", "error_m", "path_length_m", "wall_time_s", "steps"}) {
    EXPECT_TRUE(result.contains(key)) << key;
  }
  ASSERT_EQ(result.at("steps").size(), static_cast<std::size_t>(poses));
  for (const char* key : {"robot", "pan_deg", "tilt_deg", "utility", "target_posterior", "objects",
                          "occluded_cells", "recognition_ms", "planning_ms"}) {
    EXPECT_TRUE(result.at("steps")[0].contains(key)) << key;
  }
  // Every picture report.md shows exists.
  std::ifstream md_file(out / "report.md");
  const std::string md((std::istreambuf_iterator<char>(md_file)), {});
  const std::regex image(R"(!\[[^\]]*\]\(([^)]+)\))");
  int images = 0;
  for (auto it = std::sregex_iterator(md.begin(), md.end(), image); it != std::sregex_iterator();
       ++it, ++images) {
    EXPECT_TRUE(fs::is_regular_file(out / (*it)[1].str())) << (*it)[1].str();
  }
  EXPECT_EQ(images, 2 + 3 * poses);
}

TEST_F(RunCliTest, CupAbsentCompletesNotFoundWithStatusZero) {
  const fs::path out = dir_ / "absent";
  const auto run = RunCogrec("run scenarios/cup_absent.yaml --quiet --out " + out.string());
  EXPECT_EQ(run.status, 0) << run.stderr_text;
  EXPECT_EQ(run.stderr_text, "");
  EXPECT_NE(run.stdout_text.find("not found"), std::string::npos) << run.stdout_text;
  const nlohmann::json result = nlohmann::json::parse(std::ifstream(out / "result.json"));
  EXPECT_FALSE(result.at("found").get<bool>());
  EXPECT_TRUE(result.at("estimate_m").is_null());
  EXPECT_TRUE(result.at("truth_m").is_null());
  EXPECT_LE(result.at("poses").get<int>(), 6);  // the scenario's budget
}

TEST_F(RunCliTest, UnknownPlannerIsOneLineAndWritesNothing) {
  const fs::path out = dir_ / "none";
  const auto run =
      RunCogrec("run scenarios/paper_case_study.yaml --planner greedy --out " + out.string());
  EXPECT_NE(run.status, 0);
  EXPECT_EQ(LineCount(run.stderr_text), 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("greedy"), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("proposed"), std::string::npos) << run.stderr_text;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RunCliTest, UnknownTargetOrWorldIsOneLineBeforeRendering) {
  const fs::path out = dir_ / "none";
  const std::string bad_target = Scenario("bad_target.yaml", "target: purple_cup\n");
  auto run = RunCogrec("run " + bad_target + " --out " + out.string());
  EXPECT_NE(run.status, 0);
  EXPECT_EQ(LineCount(run.stderr_text), 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("purple_cup"), std::string::npos) << run.stderr_text;
  EXPECT_EQ(run.stdout_text.find("wrote"), std::string::npos);

  const fs::path no_world = dir_ / "no_world.yaml";
  std::ofstream(no_world) << "world: ../worlds/nowhere.yaml\ntarget: yellow_cup\n";
  run = RunCogrec("run " + no_world.string() + " --out " + out.string());
  EXPECT_NE(run.status, 0);
  EXPECT_EQ(LineCount(run.stderr_text), 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("world"), std::string::npos) << run.stderr_text;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RunCliTest, MissingModelsFileSaysHowToMakeIt) {
  const auto run = RunCogrec("run scenarios/paper_case_study.yaml --models " +
                             (dir_ / "none.json").string() + " --out " + (dir_ / "o").string());
  EXPECT_NE(run.status, 0);
  EXPECT_EQ(LineCount(run.stderr_text), 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("cogrec train"), std::string::npos) << run.stderr_text;
}

TEST_F(RunCliTest, HelpNamesEveryFlag) {
  const auto run = RunCogrec("run --help");
  EXPECT_EQ(run.status, 0);
  for (const char* flag : {"--planner", "--seed", "--context", "--models", "--out", "--quiet"}) {
    EXPECT_NE(run.stdout_text.find(flag), std::string::npos) << flag;
  }
}

}  // namespace
}  // namespace cogrec
