// `cogrec evaluate` end to end: the total it prints agrees with the views it writes, and bad
// flags give one-line errors before anything is rendered.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "errand/scenario.h"
#include "tests/app/run_cogrec.h"

namespace fs = std::filesystem;

namespace cogrec {
namespace {

using testing::RunCogrec;
using testing::RunResult;

class EvaluateCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    json_ = fs::temp_directory_path() /
            ("cogrec_evaluate_cli_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".json");
    fs::remove(json_);
  }
  void TearDown() override { fs::remove(json_); }

  void ExpectOneLineError(const std::string& args, const std::string& text) {
    const RunResult run = RunCogrec("evaluate " + args + " --json " + json_.string());
    EXPECT_NE(run.status, 0) << args;
    EXPECT_NE(run.stderr_text.find(text), std::string::npos) << run.stderr_text;
    EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1)
        << run.stderr_text;
    EXPECT_FALSE(fs::exists(json_)) << "no file on error";
  }

  const std::string models_ = errand::DefaultObjectModelsPath();
  fs::path json_;
};

TEST_F(EvaluateCliTest, PrintsTheConfusionMatrixAndWritesEveryView) {
  const RunResult run = RunCogrec("evaluate --objects yellow_cup,red_can --models " + models_ +
                                  " --distances 1.1 --azimuths 4 --offset 0.5 --lights 1 --json " +
                                  json_.string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  EXPECT_NE(run.stdout_text.find("true \\ best"), std::string::npos) << run.stdout_text;
  EXPECT_NE(run.stdout_text.find("yellow_cup"), std::string::npos) << run.stdout_text;

  std::ifstream in(json_);
  const nlohmann::json root = nlohmann::json::parse(in);
  const nlohmann::json& views = root.at("views");
  ASSERT_FALSE(views.empty());
  int correct = 0;
  for (const nlohmann::json& v : views) {
    const std::string object = v.at("object");
    EXPECT_TRUE(object == "yellow_cup" || object == "red_can") << object;
    EXPECT_DOUBLE_EQ(v.at("distance_m").get<double>(), 1.1);
    const bool is_correct = v.at("best_match") == object && v.at("best_posterior") >= 0.9;
    EXPECT_EQ(v.at("correct").get<bool>(), is_correct);
    correct += is_correct;
    // Every feature row, for every model of the file.
    const nlohmann::json& likelihoods = v.at("feature_likelihoods");
    ASSERT_TRUE(likelihoods.is_object()) << object;
    EXPECT_EQ(likelihoods.size(), 11u);
    for (const char* row : {"height", "colour", "sift"}) {
      ASSERT_TRUE(likelihoods.contains(row)) << row;
      EXPECT_EQ(likelihoods.at(row).size(), 11u) << row;
      const double own = likelihoods.at(row).at(object);
      EXPECT_TRUE(own >= 0.0 && own <= 1.0) << row << " " << own;
    }
  }
  // The last line sums what the file lists.
  const std::string total = std::to_string(correct) + " of " + std::to_string(views.size()) +
                            " views at posterior >= 0.9";
  EXPECT_NE(run.stdout_text.find(total), std::string::npos) << run.stdout_text;
}

TEST_F(EvaluateCliTest, BadFlagsAreOneLineErrors) {
  ExpectOneLineError("--models " + models_ + " --offset 1.5", "--offset: must be in [0, 1)");
  ExpectOneLineError("--models " + models_ + " --min-posterior 2", "--min-posterior");
  ExpectOneLineError("--models no_such_models.json", "no_such_models.json: --models: no such file");
  ExpectOneLineError("--models " + models_ + " --objects teapot", "teapot");
  ExpectOneLineError("--models " + models_ + " --distances -1", "--distances: must be positive");
  // Checked before any rendering, so that no report is printed without its file.
  const RunResult run =
      RunCogrec("evaluate --models " + models_ + " --json /no/such/folder/views.json");
  EXPECT_NE(run.status, 0);
  EXPECT_NE(run.stderr_text.find("--json: folder /no/such/folder does not exist"),
            std::string::npos)
      << run.stderr_text;
  EXPECT_TRUE(run.stdout_text.empty()) << run.stdout_text;
}

}  // namespace
}  // namespace cogrec
