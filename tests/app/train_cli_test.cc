// `cogrec train` end to end: the models file it writes, and the one-line errors it gives.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "recognition/feature_models.h"
#include "tests/app/run_cogrec.h"

namespace fs = std::filesystem;

namespace cogrec {
namespace {

using testing::RunCogrec;
using testing::RunResult;

class TrainCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = fs::temp_directory_path() /
           ("cogrec_train_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".json");
    fs::remove(out_);
  }
  void TearDown() override { fs::remove(out_); }

  // Expects a failure with exactly one line on stderr containing `text`, and no file.
  void ExpectOneLineError(const std::string& args, const std::string& text) {
    const RunResult run = RunCogrec("train " + args + " --out " + out_.string());
    EXPECT_NE(run.status, 0) << args;
    EXPECT_NE(run.stderr_text.find(text), std::string::npos) << run.stderr_text;
    EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1)
        << run.stderr_text;
    EXPECT_FALSE(fs::exists(out_)) << "no file on error";
  }

  fs::path out_;
};

TEST_F(TrainCliTest, WritesAModelsFileTheRecognizerLoads) {
  const RunResult run = RunCogrec(
      "train --objects yellow_cup,red_can --distances 1.2 --azimuths 2 --lights 1.0 --out " +
      out_.string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  EXPECT_NE(run.stdout_text.find("yellow_cup"), std::string::npos) << run.stdout_text;
  EXPECT_NE(run.stdout_text.find("red_can"), std::string::npos) << run.stdout_text;
  EXPECT_NE(run.stdout_text.find("wrote"), std::string::npos) << run.stdout_text;
  const recognition::ObjectModelSet models = recognition::ReadObjectModels(out_.string());
  ASSERT_EQ(models.objects.size(), 2u);
  EXPECT_EQ(models.objects[0].name, "yellow_cup");
  EXPECT_EQ(models.objects[1].name, "red_can");
  // No staging file is left beside it.
  for (const auto& entry : fs::directory_iterator(out_.parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find("." + out_.filename().string() + ".partial"),
              std::string::npos);
  }
}

TEST_F(TrainCliTest, BadInputIsOneClearLine) {
  ExpectOneLineError("--lights -1", "--lights: must be positive");
  ExpectOneLineError("--objects yellow_cup,no_such_thing", "no_such_thing");
  ExpectOneLineError("--azimuths 0", "--azimuths: must be at least 1");
  ExpectOneLineError("--sift-bank 1", "--sift-bank: must be at least 2");
  ExpectOneLineError("--context vulkan", "--context: unknown GL context 'vulkan'");
  ExpectOneLineError("--world worlds/no_such_world.yaml", "no_such_world.yaml");
  ExpectOneLineError("--frobnicate", "--frobnicate");
}

TEST_F(TrainCliTest, HelpDescribesEveryFlag) {
  const RunResult run = RunCogrec("train --help");
  EXPECT_EQ(run.status, 0);
  for (const char* flag : {"--world", "--objects", "--distances", "--azimuths", "--lights",
                           "--sift-bank", "--seed", "--context", "--out"}) {
    EXPECT_NE(run.stdout_text.find(flag), std::string::npos) << flag;
  }
}

}  // namespace
}  // namespace cogrec
