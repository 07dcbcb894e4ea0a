// The ROS 1 backend against a real master on loopback and the test robot node (label `ros`):
// the case study through ROS finds the cup as the sim does; a camera that stops, an aborted goal
// and missing TF. Every process started here is stopped by its pid.
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_cogrec.h"
#include "tests/hw/ros/ros_test_robot.h"

namespace cogrec {
namespace {

namespace fs = std::filesystem;

class RosBackendTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!testing::RosmasterInstalled()) {
      GTEST_SKIP() << "rosmaster is not installed (python3-rosmaster)";
    }
    dir_ = fs::temp_directory_path() /
           ("cogrec_ros_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    master_ = std::make_unique<testing::RosMaster>(dir_);
  }

  void TearDown() override {
    robot_.reset();
    master_.reset();
    if (!HasFailure()) fs::remove_all(dir_);
  }

  void StartRobot(const std::vector<std::string>& extra) {
    robot_ = std::make_unique<testing::TestRobotNode>(dir_, extra);
  }

  testing::RunResult RunCaseStudy(const std::string& scenario = "case_study_ros.yaml") {
    return testing::RunCogrec("run tests/hw/data/" + scenario + " --quiet --out " +
                              (dir_ / "report").string());
  }

  nlohmann::json Report() {
    std::ifstream in(dir_ / "report" / "result.json");
    return nlohmann::json::parse(in);
  }

  fs::path dir_;
  std::unique_ptr<testing::RosMaster> master_;
  std::unique_ptr<testing::TestRobotNode> robot_;
};

TEST_F(RosBackendTest, TheCaseStudyThroughRosFindsTheCupAsTheSimDoes) {
  StartRobot({});
  const testing::RunResult run = RunCaseStudy();
  ASSERT_EQ(run.status, 0) << run.stderr_text << run.stdout_text;
  const nlohmann::json result = Report();
  EXPECT_TRUE(result["found"].get<bool>()) << result["message"];
  EXPECT_EQ(result["poses"], 2) << "the sim finds it at pose 2";
  EXPECT_EQ(result["backend"], "hw");
  EXPECT_TRUE(result["truth_m"].is_null()) << "no ground truth on the robot";
  // The cup's estimate within 1 cm of where the sim's own run of the case study puts it (the
  // README's printout); the last digits move with the models, the tolerance does not.
  const nlohmann::json& estimate = result["estimate_m"];
  EXPECT_NEAR(estimate[0].get<double>(), 1.100, 0.01);
  EXPECT_NEAR(estimate[1].get<double>(), 1.798, 0.01);
  EXPECT_EQ(result["steps"][1]["motion"], "reached");
  // Frames come with ROS times, after the motion to them.
  EXPECT_GT(result["steps"][1]["robot_time_s"].get<double>(),
            result["steps"][0]["robot_time_s"].get<double>() +
                result["steps"][1]["motion_s"].get<double>());
}

TEST_F(RosBackendTest, ACameraThatStopsEndsTheRunWithAClearErrorAndKeepsTheReport) {
  StartRobot({"--camera-stops-after", "1"});
  const auto start = std::chrono::steady_clock::now();
  const testing::RunResult run = RunCaseStudy();
  EXPECT_EQ(run.status, 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("camera: timeout: no RGB and depth images"), std::string::npos)
      << run.stderr_text;
  const nlohmann::json result = Report();
  EXPECT_FALSE(result["found"].get<bool>());
  EXPECT_EQ(result["status"], "the camera delivered no frame");
  EXPECT_EQ(result["poses"], 1) << "the first look is kept";
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 120.0);
}

TEST_F(RosBackendTest, AnAbortedGoalMakesTheSearchTakeTheNextPose) {
  StartRobot({"--abort-goals", "1"});
  const testing::RunResult run = RunCaseStudy();
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const nlohmann::json result = Report();
  ASSERT_GE(result["poses"].get<int>(), 2) << result["message"];
  // The second look is from another pose than the aborted one, reached on the second goal.
  const std::string motion = result["steps"][1]["motion"];
  EXPECT_EQ(motion.rfind("reached after a goal aborted (move_base: test robot: goal aborted)", 0),
            0u)
      << motion;
  EXPECT_NE(result["status"], "the base failed to move");
  // The robot got the aborted goal, then another pose, where the second look was taken.
  std::ifstream log(robot_->log());
  std::vector<std::array<double, 2>> goals;
  std::vector<std::string> outcomes;
  for (std::string word; log >> word;) {
    if (word != "goal") continue;
    std::array<double, 3> pose{};
    std::string outcome;
    log >> pose[0] >> pose[1] >> pose[2] >> outcome;
    goals.push_back({pose[0], pose[1]});
    outcomes.push_back(outcome);
  }
  ASSERT_GE(goals.size(), 2u);
  EXPECT_EQ(outcomes[0], "aborted");
  EXPECT_EQ(outcomes[1], "served");
  const nlohmann::json& second = result["steps"][1]["robot"];
  EXPECT_GT(std::hypot(goals[0][0] - goals[1][0], goals[0][1] - goals[1][1]), 0.05);
  EXPECT_NEAR(second["x_m"].get<double>(), goals[1][0], 1e-3);
  EXPECT_NEAR(second["y_m"].get<double>(), goals[1][1], 1e-3);
}

// A head that settles 0.1 rad short of its commands: each look is taken where it stopped (the
// search credits the view the frame's camera pose saw) and the report says where that was.
TEST_F(RosBackendTest, AHeadThatStopsShortLooksFromWhereItStopped) {
  StartRobot({"--head-stops-short", "0.1"});
  const testing::RunResult run = RunCaseStudy("case_study_ros_head_1s.yaml");
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const nlohmann::json result = Report();
  ASSERT_GE(result["poses"].get<int>(), 2) << "the run goes on: " << result["message"];
  int short_looks = 0;
  for (const nlohmann::json& step : result["steps"]) {
    const std::string head = step["head"];
    if (head == "reached") continue;
    ++short_looks;
    // The step's angles are those the head reported, not the command.
    char stopped[96];
    std::snprintf(stopped, sizeof(stopped), "the head stopped at pan %.1f deg, tilt %.1f deg for",
                  step["pan_deg"].get<double>(), step["tilt_deg"].get<double>());
    EXPECT_EQ(head.rfind(stopped, 0), 0u) << head;
    EXPECT_NE(head.find("within 1.0 s"), std::string::npos) << head;
  }
  EXPECT_GE(short_looks, 1);
}

TEST_F(RosBackendTest, WithoutTransformsTheRunStopsWithAClearError) {
  StartRobot({"--no-tf"});
  const testing::RunResult run = RunCaseStudy();
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.stderr_text.find("no transform map -> base_link"), std::string::npos)
      << run.stderr_text;
  EXPECT_EQ(run.stderr_text.find('\n'), run.stderr_text.size() - 1) << "one line";
}

}  // namespace
}  // namespace cogrec
