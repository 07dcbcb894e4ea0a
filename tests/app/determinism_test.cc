// The determinism matrix (issue 15): the same scenario and seed give the same result.json, timings
// aside, run after run and on either GL context; a study gives the same trials with one worker
// process or two.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_cogrec.h"
#include "tests/study/study_trials.h"

namespace cogrec {
namespace {

namespace fs = std::filesystem;
using testing::RunCogrec;

class DeterminismTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::FreshTestDir("cogrec_determinism"); }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs the case study with `flags` into DIR/name and returns its result.json as written, less
  // the timings (wall time, and each pose's capture, recognition and planning ms) and, with
  // `drop_context`, the context it names.
  std::string CaseStudy(const std::string& name, const std::string& flags, bool drop_context) {
    const fs::path out = dir_ / name;
    const testing::RunResult run =
        RunCogrec("run scenarios/paper_case_study.yaml --seed 7 --quiet " + flags + " --out " +
                  out.string());
    EXPECT_EQ(run.status, 0) << run.stderr_text;
    std::ifstream in(out / "result.json");
    nlohmann::json result = nlohmann::json::parse(in);
    result.erase("wall_time_s");
    if (drop_context) result.erase("context");
    for (nlohmann::json& step : result["steps"]) {
      for (const char* timing : {"capture_ms", "recognition_ms", "planning_ms"}) step.erase(timing);
    }
    return result.dump(2);
  }

  std::string FileBytes(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  fs::path dir_;
};

TEST_F(DeterminismTest, TheCaseStudyRepeatsToTheByteOnEitherContext) {
  const std::string first = CaseStudy("osmesa_1", "--context osmesa", false);
  EXPECT_EQ(CaseStudy("osmesa_2", "--context osmesa", false), first);
  EXPECT_EQ(FileBytes(dir_ / "osmesa_2" / "pose_01_rgb.png"),
            FileBytes(dir_ / "osmesa_1" / "pose_01_rgb.png"));
  // Mesa's llvmpipe under both contexts: the same frames, so the same run.
  EXPECT_EQ(CaseStudy("egl", "--context egl", true),
            CaseStudy("osmesa_3", "--context osmesa", true));
  EXPECT_EQ(FileBytes(dir_ / "egl" / "pose_02_rgb.png"),
            FileBytes(dir_ / "osmesa_3" / "pose_02_rgb.png"));
}

TEST_F(DeterminismTest, AStudyGivesTheSameTrialsWithOneWorkerOrTwo) {
  const std::string study = "tests/study/data/tiny_study.yaml";
  std::map<int, std::string> trials[2];
  for (int jobs : {1, 2}) {
    const fs::path out = dir_ / ("jobs_" + std::to_string(jobs));
    const testing::RunResult run = RunCogrec("study " + study + " --out " + out.string() +
                                             " --jobs " + std::to_string(jobs) + " --quiet");
    ASSERT_EQ(run.status, 0) << run.stderr_text;
    trials[jobs - 1] = testing::TrialsWithoutTimings(out);
  }
  EXPECT_EQ(trials[0].size(), 12u);
  EXPECT_EQ(trials[1], trials[0]);
}

}  // namespace
}  // namespace cogrec
