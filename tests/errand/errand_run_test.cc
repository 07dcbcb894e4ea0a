// The errand loop end to end on the simulated robot (issue 5): the paper's case study, the cup in
// plain view, the cup absent, determinism. Each run renders every frame with the full Kinect model.
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "errand/scenario.h"
#include "errand/scenario_run.h"
#include "search/detection_model.h"
#include "sim/catalogue.h"
#include "sim/sim_backend.h"
#include "sim/test_bench.h"

namespace cogrec::errand {
namespace {

RunOutcome RunNamed(const std::string& scenario_file, const std::string& planner = "") {
  const std::string models = DefaultObjectModelsPath();
  if (!std::filesystem::is_regular_file(models)) {
    ADD_FAILURE() << models << " is missing: it is built by the object_models target";
  }
  RunOptions options;
  options.models_path = models;
  if (!planner.empty()) options.planner = planner;
  return RunScenario(LoadScenario(std::string(COGREC_SOURCE_DIR) + "/scenarios/" + scenario_file),
                     options);
}

TEST(CaseStudyTest, ProposedFindsTheCupBehindTheBoxesWithinThreePoses) {
  const RunOutcome run = RunNamed("paper_case_study.yaml");
  ASSERT_TRUE(run.result.found) << run.result.message;
  EXPECT_LE(run.result.steps.size(), 3u);
  ASSERT_GE(run.result.steps.size(), 2u);
  // The start corner does not see the cup: the first pose does not confirm it.
  EXPECT_LT(run.result.steps.front().target_posterior, 0.9);
  ASSERT_TRUE(run.error_m.has_value());
  EXPECT_LE(*run.error_m, 0.05);
  // The first look registers the boxes and finds occluded area behind them.
  EXPECT_GT(run.result.steps.front().objects, 0);
  EXPECT_GT(run.result.steps.front().occluded_cells, 0);
  RecordProperty("poses", static_cast<int>(run.result.steps.size()));
  RecordProperty("error_mm", static_cast<int>(*run.error_m * 1000));
}

TEST(CaseStudyTest, ReportGivesTheTargetInViewAndTheSegmentHoldingIt) {
  const RunOutcome run = RunNamed("paper_case_study.yaml");
  ASSERT_TRUE(run.result.found) << run.result.message;
  const nlohmann::json& steps = run.json["steps"];
  ASSERT_EQ(steps.size(), run.result.steps.size());
  for (const nlohmann::json& step : steps) {
    const nlohmann::json& truth = step["ground_truth"];
    ASSERT_TRUE(truth.is_object()) << step.dump();
    // Drawn alone the cup is in the frame of every look aimed at the table.
    EXPECT_GT(truth["target_unoccluded_pixels"].get<int>(), 100);
    EXPECT_LE(truth["target_pixels"].get<int>(), truth["target_unoccluded_pixels"].get<int>());
    EXPECT_GE(truth["target_in_view"].get<double>(), 0.0);
    EXPECT_LE(truth["target_in_view"].get<double>(), 1.0);
  }
  // The start corner does not see the cup behind the boxes.
  EXPECT_LT(steps.front()["ground_truth"]["target_in_view"].get<double>(), 0.25);
  // The confirming look sees most of it, and the confirmed segment is the one holding most of
  // its pixels, mostly the cup itself.
  const nlohmann::json& last = steps.back()["ground_truth"];
  EXPECT_GT(last["target_in_view"].get<double>(), 0.5);
  ASSERT_TRUE(last["holding_segment"].is_object()) << last.dump();
  ASSERT_TRUE(last["candidate_segment"].is_object()) << last.dump();
  EXPECT_EQ(last["holding_segment"]["id"], run.result.steps.back().target_object);
  EXPECT_EQ(last["candidate_segment"]["id"], last["holding_segment"]["id"]);
  EXPECT_GT(last["holding_segment"]["share_of_target"].get<double>(), 0.5);
  EXPECT_GT(last["holding_segment"]["target_fraction"].get<double>(), 0.5);
  EXPECT_EQ(last["holding_segment"]["best_match"], "yellow_cup");
}

TEST(ErrandScenarioTest, CupAbsentReportsNoGroundTruthTarget) {
  const RunOutcome run = RunNamed("cup_absent.yaml");
  for (const nlohmann::json& step : run.json["steps"]) {
    EXPECT_TRUE(step["ground_truth"].is_null()) << step.dump();
  }
}

TEST(CaseStudyTest, OcclusionBlindPlannerNeedsNoFewerPoses) {
  const RunOutcome proposed = RunNamed("paper_case_study.yaml");
  const RunOutcome blind = RunNamed("paper_case_study.yaml", "occlusion_blind");
  ASSERT_TRUE(proposed.result.found);
  RecordProperty("occlusion_blind",
                 std::string(blind.result.found ? "found" : "not found") + " after " +
                     std::to_string(blind.result.steps.size()) + " poses");
  std::printf("occlusion_blind: %s after %zu poses; proposed: found after %zu\n",
              blind.result.found ? "found" : "not found", blind.result.steps.size(),
              proposed.result.steps.size());
  // Not finding the cup counts as needing more poses than any budget.
  if (blind.result.found) {
    EXPECT_LE(proposed.result.steps.size(), blind.result.steps.size());
  }
}

TEST(ErrandScenarioTest, CupInPlainViewIsFoundAtTheFirstPose) {
  const RunOutcome run = RunNamed("cup_in_plain_view.yaml");
  ASSERT_TRUE(run.result.found) << run.result.message;
  EXPECT_EQ(run.result.steps.size(), 1u);
  EXPECT_EQ(run.result.path_length_m, 0.0);
  ASSERT_TRUE(run.error_m.has_value());
  EXPECT_LE(*run.error_m, 0.05);
}

TEST(ErrandScenarioTest, DimLightRunEndsWithinTheBudget) {
  const RunOutcome run = RunNamed("dim_light.yaml");
  EXPECT_NE(run.result.status, search::PlanStatus::kPoseFound);
  EXPECT_LE(run.result.steps.size(), 6u);
  RecordProperty("dim_light", std::string(run.result.found ? "found" : "not found") + " after " +
                                  std::to_string(run.result.steps.size()) + " poses");
  if (run.result.found) {
    EXPECT_LE(*run.error_m, 0.05);
  }
}

TEST(ErrandScenarioTest, CupAbsentEndsNotFoundWithinTheBudget) {
  const int budget =
      LoadScenario(std::string(COGREC_SOURCE_DIR) + "/scenarios/cup_absent.yaml")
          .search.stop.max_poses;
  const RunOutcome run = RunNamed("cup_absent.yaml");
  EXPECT_FALSE(run.result.found);
  EXPECT_FALSE(run.result.estimate_W.has_value());
  EXPECT_LE(static_cast<int>(run.result.steps.size()), budget);
  EXPECT_NE(run.result.status, search::PlanStatus::kPoseFound);
  EXPECT_NE(run.result.status, search::PlanStatus::kTargetConfirmed);
  EXPECT_FALSE(run.truth_W.has_value());
}

// A bench across the room between the robot and the table (issue 15, limits): no pose beyond it
// can be reached, so every look is taken from the near side, and the run ends within its budget,
// with the cup found there or not found, never with a pose it could not drive to.
TEST(ErrandScenarioTest, ATableBeyondTheBasesReachIsSearchedFromTheNearSideOnly) {
  const Scenario scenario =
      LoadScenario(std::string(COGREC_SOURCE_DIR) + "/scenarios/cup_behind_a_barrier.yaml");
  const RunOutcome run = RunNamed("cup_behind_a_barrier.yaml");
  ASSERT_FALSE(run.result.steps.empty());
  EXPECT_LE(static_cast<int>(run.result.steps.size()), scenario.search.stop.max_poses);
  EXPECT_NE(run.result.status, search::PlanStatus::kPoseFound) << run.result.message;
  EXPECT_NE(run.result.status, search::PlanStatus::kBaseFailed) << run.result.message;
  EXPECT_NE(run.result.status, search::PlanStatus::kAllPathsBlocked) << run.result.message;
  // The bench's near edge is at y = 0.85 m.
  for (const ErrandStep& step : run.result.steps) {
    EXPECT_LT(step.base.y_m, 0.85) << "pose " << step.pose;
  }
  if (run.result.found) {
    ASSERT_TRUE(run.error_m.has_value());
    EXPECT_LE(*run.error_m, 0.05);
  }
  RecordProperty("barrier", std::string(run.result.found ? "found" : "not found") + " after " +
                                std::to_string(run.result.steps.size()) + " poses");
}

TEST(ErrandScenarioTest, SameSeedSameResult) {
  RunOutcome a = RunNamed("paper_case_study.yaml");
  RunOutcome b = RunNamed("paper_case_study.yaml");
  for (RunOutcome* run : {&a, &b}) {
    run->json.erase("wall_time_s");
    for (auto& step : run->json["steps"]) {
      for (const char* key : {"capture_ms", "recognition_ms", "planning_ms"}) step.erase(key);
    }
  }
  EXPECT_EQ(a.json.dump(), b.json.dump());
}

// A robot whose base never moves: every look works, every motion stops where it stands.
class StuckBase : public RobotBackend {
 public:
  explicit StuckBase(RobotBackend* inner) : inner_(inner) {}

 private:
  CaptureResult DoCapture(const CaptureRequest& request) override {
    return inner_->Capture(request);
  }
  MoveResult DoMoveBase(const MoveGoal&) override {
    ++moves;
    MoveResult result;
    result.status = MoveResult::Status::kAborted;
    result.final_pose = inner_->base_pose();
    result.message = "the bumper is pressed";
    return result;
  }
  HeadResult DoSetPanTilt(double pan_rad, double tilt_rad, double timeout_s) override {
    return inner_->SetPanTilt(pan_rad, tilt_rad, timeout_s);
  }
  BasePose2d DoGetBasePose() const override { return inner_->base_pose(); }
  HeadLimits DoGetHeadLimits() const override { return inner_->head_limits(); }
  CameraCalibration DoGetCameraCalibration() const override {
    return inner_->camera_calibration();
  }
  double DoGetTime() const override { return inner_->now_s(); }

  RobotBackend* inner_;

 public:
  int moves = 0;
};

TEST(ErrandScenarioTest, ABaseThatCannotMoveEndsTheRunAsSuchNotAsBlockedPaths) {
  const Scenario scenario =
      LoadScenario(std::string(COGREC_SOURCE_DIR) + "/scenarios/paper_case_study.yaml");
  const recognition::Recognizer recognizer(
      scenario.recognition, recognition::ReadObjectModels(DefaultObjectModelsPath()),
      scenario.target);
  sim::TestBench bench(scenario.world, sim::TestBenchOptions{});
  sim::SimBackend sim_robot(&bench);
  StuckBase robot(&sim_robot);
  ErrandInputs inputs;
  inputs.search = scenario.search;
  inputs.detection = search::LoadDetectionModel(scenario.detection_model_path);
  inputs.world = SearchWorldOf(scenario.world);
  inputs.target = TargetPriorOf(scenario.world, sim::LoadCatalogue(scenario.world.catalogue_path),
                                scenario.target);
  inputs.camera = CameraModelOf(bench.robot(), robot);
  ErrandParams params;
  const ErrandResult result = RunErrand(robot, recognizer, inputs, params);
  EXPECT_FALSE(result.found);
  EXPECT_EQ(result.status, search::PlanStatus::kBaseFailed) << result.message;
  EXPECT_NE(result.message.find("the bumper is pressed"), std::string::npos) << result.message;
  EXPECT_EQ(robot.moves, params.max_motion_failures);
  EXPECT_EQ(result.path_length_m, 0.0);
}

}  // namespace
}  // namespace cogrec::errand
