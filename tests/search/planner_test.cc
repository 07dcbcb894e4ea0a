// The paper's situation, the planners behind one interface, and bad input as status values.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "search/object_search.h"
#include "search/utility.h"
#include "tests/search/paper_scene.h"

namespace cogrec::search {
namespace {

using testing::InSlot;
using testing::SlotBoxes;

const TargetPrior kTarget{"mug", {{0, 1.0}}};
const BasePose2d kCorner{0.3, 0.3, 0.0};

DetectionModel Provisional() {
  return LoadDetectionModel("search/detection_model_provisional.yaml");
}

// The first look: from the corner, aimed at the table.
RigidTransform FirstLook(const CameraModel& camera, Action* action) {
  action->base = {kCorner.x_m, kCorner.y_m, std::atan2(1.8 - 0.3, 1.1 - 0.3)};
  AimAt(camera, action->base, {1.1, 1.8, 0.85}, &action->pan_rad, &action->tilt_rad);
  return CameraPoseInWorld(camera, action->base, action->pan_rad, action->tilt_rad);
}

class SearchPaperSituationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    search_ = std::make_unique<ObjectSearch>(PaperRoom(), kTarget, camera_, Provisional(),
                                             SearchParams{}, kCorner);
    ASSERT_EQ(search_->status(), PlanStatus::kPoseFound) << search_->message();
    Action first;
    const RigidTransform X_WC = FirstLook(camera_, &first);
    look_ = SynthesizeObservation(PaperRoom(), SlotBoxes(), camera_, X_WC);
    search_->Update(first, look_);
  }

  CameraModel camera_;
  std::unique_ptr<ObjectSearch> search_;
  SceneObservation look_;
};

TEST_F(SearchPaperSituationTest, FirstLookLeavesTheSlotMostProbable) {
  const SearchSpace& space = search_->space();
  EXPECT_EQ(search_->registry().entries().size(), 3u);
  const double best = space.p(space.MostLikelyCell());
  // Every cell of the slot is at the maximum; the few other cells there are hidden slivers
  // beside the boxes.
  int slot_cells = 0, other_maximal = 0;
  for (int c = 0; c < space.cell_count(); ++c) {
    const Eigen::Vector3d q = space.CellCenter(c);
    if (!InSlot(q)) {
      other_maximal += !InSlot(q, 1.05) && space.p(c) >= best * (1.0 - 1e-9);
      continue;
    }
    ++slot_cells;
    EXPECT_GE(space.p(c), best * (1.0 - 1e-9)) << q.transpose();
  }
  EXPECT_GT(slot_cells, 20);
  EXPECT_LT(other_maximal, slot_cells) << other_maximal;
  // Open table in front of the boxes lost most of its probability.
  EXPECT_LT(space.p(space.CellAt({0.95, 1.6, 0.8})), 0.3 * best);
}

TEST_F(SearchPaperSituationTest, NextBestPoseLooksIntoTheSlotFromItsOpenSide) {
  const PlanResult plan = search_->PlanNextPose();
  ASSERT_EQ(plan.status, PlanStatus::kPoseFound) << plan.message;
  const Eigen::Vector2d xy(plan.action.base.x_m, plan.action.base.y_m);
  EXPECT_GT(xy.y(), 2.3) << xy.transpose();
  EXPECT_LT(std::abs(xy.x() - 1.31), 0.35) << xy.transpose();
  EXPECT_GT(plan.path.length_m, 2.0);
  // The chosen view sees the slot's cells.
  const std::vector<double> d =
      DetectionProbabilities(search_->space(), &search_->occlusion(), Provisional(), 0, 1.0,
                             camera_, plan.X_WC);
  int seen_slot = 0;
  for (int c = 0; c < search_->space().cell_count(); ++c) {
    seen_slot += InSlot(search_->space().CellCenter(c)) && d[c] > 0.0;
  }
  EXPECT_GT(seen_slot, 10);
  // Fast utility agrees with the cell-by-cell reference.
  const double reference = UtilityReference(search_->space(), &search_->occlusion(),
                                            Provisional(), 0, 1.0, camera_, plan.X_WC);
  EXPECT_NEAR(plan.utility, reference, 0.1 * reference);

  // u(s) is higher than for every pose facing the boxes' broad sides, whatever the head does.
  const SearchParams& params = search_->params();
  const UtilityEvaluator evaluator(search_->space(), &search_->occlusion(), Provisional(), 0, 1.0,
                                   camera_, params.action_space.pans_rad,
                                   params.action_space.tilts_rad);
  std::vector<double> u;
  int facing = 0;
  for (const ActionSpace::Cell& cell : search_->actions().cells()) {
    if (cell.xy_W.y() < 1.5 || cell.xy_W.y() > 2.1) continue;
    if (cell.xy_W.x() > 0.55 && cell.xy_W.x() < 1.65) continue;
    ++facing;
    evaluator.Evaluate(cell, &u);
    for (double v : u) EXPECT_LT(v, plan.utility) << cell.xy_W.transpose();
  }
  EXPECT_GT(facing, 20);
}

// EvaluateBest is Evaluate's first largest value, bit for bit, for every 7th standing cell, with
// the occlusion ranges and without; with a floor it leaves out exactly the cells whose best is
// below it, and of the rest still gives the best (its tile bounds prune, they never change the
// answer). That Evaluate's values are those of the full evaluation before the bounds is
// PlannerRegressionTest's.
TEST_F(SearchPaperSituationTest, BestConfigurationIsEvaluatesFirstLargest) {
  const SearchParams& params = search_->params();
  const OcclusionMap* const with_and_without[] = {&search_->occlusion(), nullptr};
  for (const OcclusionMap* occlusion : with_and_without) {
    const UtilityEvaluator evaluator(search_->space(), occlusion, Provisional(), 0, 1.0, camera_,
                                     params.action_space.pans_rad, params.action_space.tilts_rad);
    std::vector<double> u;
    std::vector<double> maxima;
    int cells = 0;
    for (const ActionSpace::Cell& cell : search_->actions().cells()) {
      if (cells++ % 7 != 0) continue;
      evaluator.Evaluate(cell, &u);
      const int first = static_cast<int>(std::max_element(u.begin(), u.end()) - u.begin());
      const UtilityEvaluator::Best best =
          evaluator.EvaluateBest(cell, -std::numeric_limits<double>::infinity());
      ASSERT_EQ(best.configuration, first) << cell.xy_W.transpose();
      ASSERT_EQ(best.utility, u[first]) << cell.xy_W.transpose();
      maxima.push_back(u[first]);
    }
    ASSERT_GT(maxima.size(), 100u);
    // A floor at the median best: about half the cells are left out, the others keep their best.
    std::vector<double> sorted = maxima;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double floor = sorted[sorted.size() / 2];
    ASSERT_GT(floor, 0.0);
    int index = 0, left_out = 0;
    cells = 0;
    for (const ActionSpace::Cell& cell : search_->actions().cells()) {
      if (cells++ % 7 != 0) continue;
      const double expected = maxima[index++];
      const UtilityEvaluator::Best best = evaluator.EvaluateBest(cell, floor);
      if (expected < floor) {
        EXPECT_EQ(best.configuration, -1) << cell.xy_W.transpose();
        ++left_out;
      } else {
        EXPECT_EQ(best.utility, expected) << cell.xy_W.transpose();
      }
    }
    EXPECT_GT(left_out, 0);
  }
}

// A goal the base failed to reach rules out the standing cells within 0.15 m of it, and the
// planner still offers a pose after more such failures than it ranks candidates (20): the
// ranking leaves the ruled-out cells out instead of ranking them and skipping them after.
TEST_F(SearchPaperSituationTest, GoalsTheBaseFailedToReachRuleOutTheCellsAroundThem) {
  std::vector<Eigen::Vector2d> failed;
  for (int k = 0; k < 25; ++k) {
    const PlanResult plan = search_->PlanNextPose();
    ASSERT_EQ(plan.status, PlanStatus::kPoseFound) << "after " << k << ": " << plan.message;
    const Eigen::Vector2d xy(plan.action.base.x_m, plan.action.base.y_m);
    for (const Eigen::Vector2d& f : failed) {
      EXPECT_GT((xy - f).norm(), 0.15) << "failure " << k << " at " << xy.transpose();
    }
    failed.push_back(xy);
    search_->ExcludeStanding(plan.action);
  }
}

TEST_F(SearchPaperSituationTest, OcclusionBlindAblationChoosesAWorseView) {
  const PlanResult proposed = search_->PlanNextPose();
  SearchParams blind_params;
  blind_params.planner = "occlusion_blind";
  PlanningContext context = search_->Context();
  context.params = &blind_params;
  const PlanResult blind = MakeSearchPlanner(blind_params)->Plan(context);
  ASSERT_EQ(blind.status, PlanStatus::kPoseFound);
  auto true_utility = [&](const PlanResult& plan) {
    return UtilityReference(search_->space(), &search_->occlusion(), Provisional(), 0, 1.0,
                            camera_, plan.X_WC);
  };
  EXPECT_GE(true_utility(proposed), true_utility(blind));
}

// Runs a whole search with synthetic looks: the target is a small box in the slot, confirmed
// when its centre is seen.
PlanStatus RunSearch(const std::string& planner, int* looks) {
  const CameraModel camera;
  SearchParams params;
  params.planner = planner;
  params.stop.max_poses = 6;
  ObjectSearch search(PaperRoom(), kTarget, camera, Provisional(), params, kCorner);
  std::vector<Box3d> boxes = SlotBoxes();
  boxes.push_back(testing::MakeBox(1.29, 1.33, 1.86, 1.90, 0.08));
  for (int i = 0; i < 100; ++i) {
    const PlanResult plan = search.PlanNextPose();
    if (plan.status != PlanStatus::kPoseFound) {
      *looks = search.looks();
      return plan.status;
    }
    search.SetRobotPose(plan.action.base);
    SceneObservation look = SynthesizeObservation(PaperRoom(), boxes, camera, plan.X_WC);
    for (ObservedObject& o : look.objects) {
      if (o.id == static_cast<int>(boxes.size())) {
        o.target_posterior = 0.95;
        o.candidate = true;
      }
    }
    search.Update(plan.action, look);
  }
  ADD_FAILURE() << "the search did not stop";
  return PlanStatus::kPoseFound;
}

TEST(SearchLoopTest, ProposedFindsTheTargetInTheSlot) {
  int looks = 0;
  EXPECT_EQ(RunSearch("proposed", &looks), PlanStatus::kTargetConfirmed);
  EXPECT_LE(looks, 2);
}

TEST(SearchLoopTest, EveryPlannerStopsWithAStatus) {
  for (const std::string& name : PlannerNames()) {
    int looks = 0;
    const PlanStatus status = RunSearch(name, &looks);
    EXPECT_NE(status, PlanStatus::kPoseFound) << name;
    EXPECT_LE(looks, 6) << name;
    RecordProperty(name, std::string(ToString(status)) + " after " + std::to_string(looks));
  }
}

// Too little unseen probability ends the search, unless the look holds a candidate not yet
// confirmed: that is where the target most probably is.
TEST(SearchLoopTest, AnUnconfirmedCandidateKeepsTheSearchGoing) {
  const CameraModel camera;
  SearchParams params;
  params.stop.min_remaining_mass = 0.6;  // the first look leaves about 0.2 unseen
  for (const double candidate : {0.0, 0.5}) {
    SCOPED_TRACE("candidate posterior " + std::to_string(candidate));
    ObjectSearch search(PaperRoom(), kTarget, camera, Provisional(), params, kCorner);
    Action first;
    SceneObservation look =
        SynthesizeObservation(PaperRoom(), SlotBoxes(), camera, FirstLook(camera, &first));
    ASSERT_FALSE(look.objects.empty());
    look.objects.front().target_posterior = candidate;
    look.objects.front().candidate = candidate > 0.0;
    search.Update(first, look);
    // Too little unseen mass by itself; with the candidate's 0.5 enough.
    ASSERT_LT(search.remaining_mass(), 0.6);
    ASSERT_GE(search.remaining_mass() + 0.5, 0.6);
    if (candidate > 0.0) {
      EXPECT_EQ(search.status(), PlanStatus::kPoseFound) << search.message();
    } else {
      EXPECT_EQ(search.status(), PlanStatus::kMassExhausted) << search.message();
    }
  }
}

TEST(SearchLoopTest, RandomPlannerIsDeterministicForASeed) {
  SearchParams params;
  params.planner = "random";
  const CameraModel camera;
  ObjectSearch a(PaperRoom(), kTarget, camera, Provisional(), params, kCorner);
  ObjectSearch b(PaperRoom(), kTarget, camera, Provisional(), params, kCorner);
  for (int i = 0; i < 3; ++i) {
    const PlanResult pa = a.PlanNextPose(), pb = b.PlanNextPose();
    EXPECT_EQ(pa.action.standing, pb.action.standing);
    EXPECT_EQ(pa.action.pan_rad, pb.action.pan_rad);
  }
}

TEST(SearchBadInputTest, TargetWithNoContextInTheWorld) {
  ObjectSearch search(PaperRoom(), {"mug", {{42, 1.0}}}, CameraModel{}, Provisional(),
                      SearchParams{}, kCorner);
  EXPECT_EQ(search.status(), PlanStatus::kNoContextForTarget);
  EXPECT_EQ(search.PlanNextPose().status, PlanStatus::kNoContextForTarget);
  EXPECT_NE(search.message().find("mug"), std::string::npos);
}

TEST(SearchBadInputTest, EmptySearchSpace) {
  SearchWorld world = PaperRoom();
  world.tables[0].size_xy_m = {0.01, 0.01};
  ObjectSearch search(world, kTarget, CameraModel{}, Provisional(), SearchParams{}, kCorner);
  EXPECT_EQ(search.status(), PlanStatus::kEmptySearchSpace);
  EXPECT_EQ(search.PlanNextPose().status, PlanStatus::kEmptySearchSpace);
}

TEST(SearchBadInputTest, NoReachableStandingCell) {
  ObjectSearch search(PaperRoom(), kTarget, CameraModel{}, Provisional(), SearchParams{}, kCorner);
  // A ring of obstacles around the robot.
  std::vector<Eigen::Vector2d> ring;
  for (int i = 0; i < 200; ++i) {
    const double a = 2.0 * M_PI * i / 200;
    ring.push_back({0.3 + 0.03 * std::cos(a), 0.3 + 0.03 * std::sin(a)});
  }
  search.AddFloorObstacles(ring);
  EXPECT_EQ(search.status(), PlanStatus::kNoReachablePose);
  EXPECT_EQ(search.PlanNextPose().status, PlanStatus::kNoReachablePose);
}

TEST(SearchBadInputTest, BudgetRunsOut) {
  SearchParams params;
  params.stop.max_poses = 2;
  params.stop.min_remaining_mass = 0.0;
  const CameraModel camera;
  ObjectSearch search(PaperRoom(), kTarget, camera, Provisional(), params, kCorner);
  for (int i = 0; i < 2; ++i) {
    const PlanResult plan = search.PlanNextPose();
    ASSERT_EQ(plan.status, PlanStatus::kPoseFound);
    search.Update(plan.action, SynthesizeObservation(PaperRoom(), SlotBoxes(), camera, plan.X_WC));
  }
  EXPECT_EQ(search.PlanNextPose().status, PlanStatus::kBudgetExhausted);
}

TEST(SearchBadInputTest, UnknownPlannerListsTheValidOnes) {
  SearchParams params;
  params.planner = "greedy";
  try {
    MakeSearchPlanner(params);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("proposed, random, nearest, coverage, occlusion_blind"),
              std::string::npos);
  }
}

TEST(SearchParamsTest, LoadsAndRejectsUnknownKeysAndNames) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string good = dir + "/cogrec_search_params.yaml";
  std::ofstream(good) << "planner: coverage\naction_space:\n  pans_deg: [-10, 10]\n"
                         "  tilts_deg: [-20]\nutility:\n  travel_cost_per_m: 0.1\n";
  const SearchParams params = LoadSearchParams(good);
  EXPECT_EQ(params.planner, "coverage");
  ASSERT_EQ(params.action_space.pans_rad.size(), 2u);
  EXPECT_NEAR(params.action_space.tilts_rad[0], -20 * M_PI / 180, 1e-12);
  EXPECT_NEAR(params.utility.travel_cost_per_m, 0.1, 1e-12);

  const std::string bad_name = dir + "/cogrec_search_params_bad.yaml";
  std::ofstream(bad_name) << "planner: greedy\n";
  EXPECT_THROW(
      {
        try {
          LoadSearchParams(bad_name);
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("planner: unknown value 'greedy' (valid: proposed"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      InputError);
  const std::string bad_key = dir + "/cogrec_search_params_key.yaml";
  std::ofstream(bad_key) << "stop:\n  max_looks: 3\n";
  EXPECT_THROW(
      {
        try {
          LoadSearchParams(bad_key);
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("stop.max_looks: unknown key"), std::string::npos)
              << e.what();
          throw;
        }
      },
      InputError);
}

}  // namespace
}  // namespace cogrec::search

namespace cogrec::search {
namespace {

// Item 9: floor obstacles reported with a look are avoided from then on.
TEST(SearchFloorObstacles, ALookWithFloorObstaclesRemovesStandingCellsAroundThem) {
  ObjectSearch search(PaperRoom(), kTarget, CameraModel{}, Provisional(), SearchParams{}, kCorner);
  const PlanResult plan = search.PlanNextPose();
  ASSERT_EQ(plan.status, PlanStatus::kPoseFound);
  // A bin on the floor right where the planner wanted to stand.
  const Eigen::Vector2d bin(plan.action.base.x_m, plan.action.base.y_m);
  SceneObservation look = SynthesizeObservation(PaperRoom(), SlotBoxes(), CameraModel{}, plan.X_WC);
  for (double dx : {-0.05, 0.0, 0.05}) {
    for (double dy : {-0.05, 0.0, 0.05}) {
      look.floor_obstacles_xy_W.push_back(bin + Eigen::Vector2d(dx, dy));
    }
  }
  search.Update(plan.action, look);
  for (const ActionSpace::Cell& cell : search.actions().cells()) {
    EXPECT_GT((cell.xy_W - bin).norm(), CameraModel{}.base_radius_m)
        << "standing cell at " << cell.xy_W.transpose() << " overlaps the reported obstacle";
  }
}

}  // namespace
}  // namespace cogrec::search
