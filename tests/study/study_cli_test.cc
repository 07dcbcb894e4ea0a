// `cogrec study` end to end (issue 13): a study killed with SIGKILL and resumed equals an
// uninterrupted run, shards merged equal the unsharded run, a trial's world file reruns to the
// same result, and bad input is one line and a non-zero exit.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_cogrec.h"
#include "tests/study/study_trials.h"

namespace cogrec::study {
namespace {

namespace fs = std::filesystem;
using cogrec::testing::RunCogrec;
using cogrec::testing::TrialsWithoutTimings;

const std::string kStudy = "tests/study/data/tiny_study.yaml";

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("cogrec_study_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

int CompleteLines(const fs::path& file) {
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

std::map<int, std::string> RunWhole(const fs::path& out) {
  const auto run = RunCogrec("study " + kStudy + " --out " + out.string() + " --jobs 2 --quiet");
  EXPECT_EQ(run.status, 0) << run.stderr_text;
  return TrialsWithoutTimings(out);
}

TEST(StudyCli, KilledWithItsProcessGroupAndResumedEqualsAnUninterruptedRun) {
  const fs::path whole = TempDir("whole"), killed = TempDir("killed");
  const std::map<int, std::string> expected = RunWhole(whole);
  ASSERT_EQ(expected.size(), 12u);

  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::setpgid(0, 0);
    if (::chdir(COGREC_SOURCE_DIR) != 0) ::_exit(127);
    const std::string cogrec = std::string(COGREC_BIN_DIR) + "/cogrec";
    ::execl(cogrec.c_str(), cogrec.c_str(), "study", kStudy.c_str(), "--out",
            killed.c_str(), "--jobs", "2", "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  // Killed once a few trials are in, while others are in flight.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(3);
  while (CompleteLines(killed / "trials.jsonl") < 3 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(::kill(-pid, SIGKILL), 0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const int before = CompleteLines(killed / "trials.jsonl");
  ASSERT_GE(before, 3);
  ASSERT_LT(before, 12) << "the study ended before it was killed: nothing was tested";

  const auto again = RunCogrec("study " + kStudy + " --out " + killed.string() + " --quiet");
  ASSERT_NE(again.status, 0) << "an existing study directory needs --resume";
  EXPECT_NE(again.stderr_text.find("--resume"), std::string::npos) << again.stderr_text;

  const auto resumed =
      RunCogrec("study " + kStudy + " --out " + killed.string() + " --jobs 2 --resume --quiet");
  ASSERT_EQ(resumed.status, 0) << resumed.stderr_text;
  EXPECT_EQ(TrialsWithoutTimings(killed), expected);

  // Resuming a finished study runs nothing and changes nothing.
  const auto idle =
      RunCogrec("study " + kStudy + " --out " + killed.string() + " --resume --quiet");
  ASSERT_EQ(idle.status, 0) << idle.stderr_text;
  EXPECT_NE(idle.stdout_text.find("0 run now"), std::string::npos) << idle.stdout_text;
  EXPECT_EQ(CompleteLines(killed / "trials.jsonl"), 12);
  fs::remove_all(whole);
  fs::remove_all(killed);
}

TEST(StudyCli, ThreeShardsMergedEqualTheUnshardedRunAndAWorldFileRerunsItsTrial) {
  const fs::path whole = TempDir("unsharded"), shards = TempDir("shards");
  const std::map<int, std::string> expected = RunWhole(whole);
  ASSERT_EQ(expected.size(), 12u);
  std::string dirs;
  for (int i = 1; i <= 3; ++i) {
    const fs::path dir = shards / ("shard-" + std::to_string(i));
    const auto run = RunCogrec("study " + kStudy + " --out " + dir.string() + " --shard " +
                               std::to_string(i) + "/3 --quiet");
    ASSERT_EQ(run.status, 0) << run.stderr_text;
    EXPECT_EQ(TrialsWithoutTimings(dir).size(), 4u) << "shard " << i;
    dirs += " " + dir.string();
  }
  const auto merged = RunCogrec("study merge" + dirs + " --out " + (shards / "merged").string());
  ASSERT_EQ(merged.status, 0) << merged.stderr_text;
  EXPECT_EQ(TrialsWithoutTimings(shards / "merged"), expected);
  // Merging a shard twice is refused.
  const auto twice = RunCogrec("study merge" + dirs + " " + (shards / "shard-1").string() +
                               " --out " + (shards / "twice").string());
  EXPECT_NE(twice.status, 0);
  EXPECT_NE(twice.stderr_text.find("also in"), std::string::npos) << twice.stderr_text;

  // World 1's files rerun its proposed trial alone, to the same result.
  const nlohmann::json trial = nlohmann::json::parse(expected.at(2));
  ASSERT_EQ(trial["planner"], "proposed");
  const fs::path rerun = shards / "rerun";
  const auto run = RunCogrec("run " + (whole / "worlds/w00001/scenario.yaml").string() +
                             " --planner proposed --quiet --out " + rerun.string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  std::ifstream result_file(rerun / "result.json");
  const nlohmann::json result = nlohmann::json::parse(result_file);
  EXPECT_EQ(result["found"], trial["found"]);
  EXPECT_EQ(result["poses"], trial["poses"]);
  EXPECT_EQ(result["path_length_m"], trial["path_length_m"]);
  EXPECT_EQ(result["status"], trial["status"]);
  fs::remove_all(whole);
  fs::remove_all(shards);
}

TEST(StudyCli, APlanningOnlyStudyReadsNoModelsRunsTheSameWorldsAndIsTheSameWithOneOrTwoJobs) {
  const fs::path full = TempDir("full"), one = TempDir("plan1"), two = TempDir("plan2");
  const std::map<int, std::string> full_trials = RunWhole(full);
  ASSERT_EQ(full_trials.size(), 12u);
  const std::string study = "study tests/study/data/tiny_planning_study.yaml --quiet";
  // No object models exist at this path: a planning-only study recognises nothing.
  const auto run_two = RunCogrec(study + " --jobs 2 --models /nonexistent/models.json --out " +
                                 two.string());
  ASSERT_EQ(run_two.status, 0) << run_two.stderr_text;
  const auto run_one = RunCogrec(study + " --jobs 1 --out " + one.string());
  ASSERT_EQ(run_one.status, 0) << run_one.stderr_text;
  const std::map<int, std::string> trials = TrialsWithoutTimings(two);
  ASSERT_EQ(trials.size(), 30u);  // 6 worlds x 5 planners
  EXPECT_EQ(TrialsWithoutTimings(one), trials);

  std::ifstream study_file(two / "study.json");
  EXPECT_EQ(nlohmann::json::parse(study_file)["mode"], "planning_only");
  // A full study's study.json names no mode, as before modes existed (old directories resume).
  std::ifstream full_study_file(full / "study.json");
  EXPECT_FALSE(nlohmann::json::parse(full_study_file).contains("mode"));
  // The report says what the figures are.
  const auto report = RunCogrec("study report " + two.string() + " --no-plots");
  ASSERT_EQ(report.status, 0) << report.stderr_text;
  std::ifstream summary_file(two / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(summary_file)["mode"], "planning_only");
  std::ifstream fig10_file(two / "fig10.md");
  EXPECT_NE(std::string(std::istreambuf_iterator<char>(fig10_file), {}).find("Planning only"),
            std::string::npos);
  std::map<int, nlohmann::json> ground_truth;  // world -> the full study's findable, best view
  for (const auto& [index, line] : full_trials) {
    const nlohmann::json trial = nlohmann::json::parse(line);
    ground_truth[trial["world"].get<int>()] = {trial["findable"], trial["best_view"]};
  }
  int found = 0;
  for (const auto& [index, line] : trials) {
    const nlohmann::json trial = nlohmann::json::parse(line);
    SCOPED_TRACE(line);
    EXPECT_TRUE(trial["error"].is_null());
    EXPECT_GE(trial["poses"].get<int>(), 1);
    EXPECT_LE(trial["poses"].get<int>(), 3);
    // The same worlds as the full study: the same ground truth, and the same world files.
    const int world = trial["world"].get<int>();
    EXPECT_EQ(nlohmann::json({trial["findable"], trial["best_view"]}), ground_truth.at(world));
    if (trial["found"].get<bool>()) {
      ++found;
      EXPECT_LT(trial["error_m"].get<double>(), 1e-9);
      EXPECT_FALSE(trial["wrong_object"].get<bool>());
    }
  }
  EXPECT_GT(found, 0);
  for (int world = 0; world < 6; ++world) {
    char name[16];
    std::snprintf(name, sizeof(name), "w%05d", world);
    std::ifstream a(full / "worlds" / name / "world.yaml"), b(two / "worlds" / name / "world.yaml");
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}),
              std::string(std::istreambuf_iterator<char>(b), {}))
        << name;
  }
  fs::remove_all(full);
  fs::remove_all(one);
  fs::remove_all(two);
}

TEST(StudyCli, BadInputIsOneLineAndANonZeroExit) {
  const fs::path dir = TempDir("bad");
  fs::create_directories(dir);
  std::ofstream(dir / "a_file") << "x";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"study no/such/study.yaml --out " + (dir / "o1").string(), "no/such/study.yaml"},
      {"study " + kStudy + " --out " + (dir / "o2").string() + " --shard 4/3", "--shard"},
      {"study " + kStudy + " --out " + (dir / "o3").string() + " --shard two", "--shard"},
      {"study " + kStudy + " --out " + (dir / "o4").string() + " --jobs 0", "--jobs"},
      {"study " + kStudy + " --out " + (dir / "a_file/out").string(), "a_file"},
      {"study " + kStudy + " --out " + (dir / "o5").string() + " --models no_models.json",
       "no_models.json"},
      {"study " + kStudy, "--out"},
      {"study merge " + (dir / "nothing_here").string() + " --out " + (dir / "m").string(),
       "study.json"},
  };
  for (const Case& c : cases) {
    const auto run = RunCogrec(c.args);
    EXPECT_NE(run.status, 0) << c.args;
    EXPECT_NE(run.stderr_text.find(c.message), std::string::npos) << c.args << "\n"
                                                                 << run.stderr_text;
    EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1)
        << c.args << "\n" << run.stderr_text;
    EXPECT_EQ(run.stderr_text.find("terminate"), std::string::npos) << run.stderr_text;
  }
  // Nothing was left behind as if it were a study.
  EXPECT_FALSE(fs::exists(dir / "o2"));
  EXPECT_FALSE(fs::exists(dir / "o5"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cogrec::study
