// Planning-only trials (issue 15, limits): the search and its planners on looks synthesized from
// the true boxes, with the target recognised at the detection model's rate, in the paper's
// situation (a mug in the slot between two tall slabs, hidden from the robot's corner).
#include <gtest/gtest.h>

#include "core/input_error.h"
#include "study/planning_trial.h"
#include "tests/search/paper_scene.h"

namespace cogrec::study {
namespace {

using search::testing::MakeBox;
using search::testing::SlotBoxes;

// The paper room, the slot and a mug; the mug is box 3 of `boxes`.
PlanningTrialInputs PaperTrial(const search::Box3d& mug, double rate) {
  PlanningTrialInputs in;
  in.world = search::PaperRoom();
  in.target = {"mug", {{0, 1.0}}};
  in.detection = rate < 0.0 ? search::LoadDetectionModel("search/detection_model_provisional.yaml")
                            : search::DetectionModel::Constant(in.search.algorithm, rate);
  in.search.stop.max_poses = 8;
  in.start = {0.3, 0.3, 0.0};
  in.boxes = SlotBoxes();
  in.target_box = static_cast<int>(in.boxes.size());
  in.boxes.push_back(mug);
  in.seed = 7;
  return in;
}

const search::Box3d kMugInTheSlot = MakeBox(1.285, 1.335, 1.90, 1.95, 0.10);
const search::Box3d kMugInFront = MakeBox(0.85, 0.90, 1.55, 1.60, 0.10);

TEST(PlanningTrial, AMugInPlainViewIsConfirmedAtTheFirstLook) {
  const PlanningTrialResult r = RunPlanningTrial(PaperTrial(kMugInFront, 1.0));
  EXPECT_TRUE(r.found) << r.message;
  EXPECT_EQ(r.status, search::PlanStatus::kTargetConfirmed);
  EXPECT_EQ(r.poses, 1);
  EXPECT_EQ(r.path_length_m, 0.0);
  ASSERT_TRUE(r.estimate_W);
  EXPECT_LT((*r.estimate_W - kMugInFront.center_W).norm(), 1e-9);
}

TEST(PlanningTrial, AMugInTheSlotIsFoundOnlyFromWhereTheSlotIsOpen) {
  const PlanningTrialResult r = RunPlanningTrial(PaperTrial(kMugInTheSlot, 1.0));
  ASSERT_TRUE(r.found) << r.message;
  // The slabs hide it from the corner, whatever the detection rate.
  EXPECT_GE(r.poses, 2);
  EXPECT_LE(r.poses, 8);
  EXPECT_GT(r.path_length_m, 0.5);
  EXPECT_LT((*r.estimate_W - kMugInTheSlot.center_W).norm(), 1e-9);
}

TEST(PlanningTrial, AMugNeverRecognisedIsNeverFoundAndTheSearchEndsWithinItsBudget) {
  const PlanningTrialResult r = RunPlanningTrial(PaperTrial(kMugInFront, 0.0));
  EXPECT_FALSE(r.found);
  EXPECT_FALSE(r.estimate_W);
  EXPECT_NE(r.status, search::PlanStatus::kTargetConfirmed);
  EXPECT_GE(r.poses, 1);
  EXPECT_LE(r.poses, 8);
}

TEST(PlanningTrial, NoTargetInTheWorldIsNeverFound) {
  PlanningTrialInputs in = PaperTrial(kMugInFront, 1.0);
  in.boxes.pop_back();
  in.target_box = -1;
  const PlanningTrialResult r = RunPlanningTrial(in);
  EXPECT_FALSE(r.found);
  EXPECT_LE(r.poses, 8);
}

TEST(PlanningTrial, TheSameSeedGivesTheSameSearchAndEveryPlannerRuns) {
  for (const std::string& planner : search::PlannerNames()) {
    PlanningTrialInputs in = PaperTrial(kMugInTheSlot, -1.0);  // the provisional table's rates
    in.search.planner = planner;
    const PlanningTrialResult a = RunPlanningTrial(in), b = RunPlanningTrial(in);
    EXPECT_EQ(a.found, b.found) << planner;
    EXPECT_EQ(a.poses, b.poses) << planner;
    EXPECT_EQ(a.path_length_m, b.path_length_m) << planner;
    EXPECT_EQ(a.status, b.status) << planner;
    EXPECT_GE(a.poses, 1) << planner;
    EXPECT_LE(a.poses, 8) << planner;
  }
}

TEST(PlanningTrial, InvalidSearchParamsAreAnInputError) {
  PlanningTrialInputs in = PaperTrial(kMugInFront, 1.0);
  in.search.stop.max_poses = 0;
  EXPECT_THROW(RunPlanningTrial(in), InputError);
}

}  // namespace
}  // namespace cogrec::study
