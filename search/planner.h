#pragma once

#include <memory>
#include <string>
#include <vector>

#include "search/action_space.h"
#include "search/camera_model.h"
#include "search/detection_model.h"
#include "search/navigation.h"
#include "search/occlusion.h"
#include "search/search_params.h"
#include "search/search_space.h"

namespace cogrec::search {

// Expected outcomes of planning and of the search as a whole (OMPL-style), never exceptions.
enum class PlanStatus {
  kPoseFound,           // action holds the next pose and path the way there
  kTargetConfirmed,     // a candidate's posterior reached the confirmation threshold
  kNoContextForTarget,  // the target's catalogue contexts are not in the world
  kEmptySearchSpace,    // Ω has no cell
  kNoReachablePose,     // Ψ is empty
  kAllPathsBlocked,     // every candidate pose's path is blocked
  kMassExhausted,       // too little probability left that the target is in Ω unseen
  kBudgetExhausted,     // the pose budget is spent
  kBaseFailed,          // the robot's base failed to move too many times (reported by the loop)
  kCameraFailed,        // the camera delivered no frame: timeout, device lost (by the loop)
  kRobotFailed,         // the robot cannot go on: no transform, middleware gone (by the loop)
};
const char* ToString(PlanStatus status);

// What a planner reads; all of it is owned by the caller (ObjectSearch).
struct PlanningContext {
  const SearchSpace* space = nullptr;
  const OcclusionMap* occlusion = nullptr;
  const DetectionModel* detection = nullptr;
  int algorithm = 0;
  double light = 1.0;
  const CameraModel* camera = nullptr;
  const OccupancyGrid2d* grid = nullptr;
  const ActionSpace* actions = nullptr;
  int robot_grid_cell = -1;
  std::vector<int> used_standing;  // indices into actions->cells() already looked from
  // Indices into actions->cells() the robot failed to reach (its goal aborted, rejected or timed
  // out), and those within 0.15 m of them (ObjectSearch): no planner picks them again.
  std::vector<int> unreachable_standing;
  const SearchParams* params = nullptr;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kNoReachablePose;
  std::string message;
  Action action;
  RigidTransform X_WC = RigidTransform::Identity();
  double utility = 0.0;  // the planner's score of the action (u(s) for proposed)
  GridPath path;
  int blocked_skipped = 0;  // better-ranked poses skipped because their path was blocked
};

// A next-best-pose planner (paper section 3.2 and baselines). Plan() checks the context, asks the
// implementation for ranked candidate actions and returns the first one whose path (A*) is free.
class SearchPlanner {
 public:
  virtual ~SearchPlanner() = default;
  virtual std::string name() const = 0;
  PlanResult Plan(const PlanningContext& context);

 protected:
  struct Candidate {
    Action action;
    double score = 0.0;
  };
  // Candidates best first; at most a few dozen.
  virtual std::vector<Candidate> DoRank(const PlanningContext& context) = 0;
};

// The planner named params.planner. Throws InputError listing the valid names when unknown.
std::unique_ptr<SearchPlanner> MakeSearchPlanner(const SearchParams& params);

// The proposed planner's search over all standing cells and head configurations, exposed for the
// benchmark and tests: the best `count` actions (distinct standing cells) by score, best first,
// leaving out context.unreachable_standing. `occlusion` null ignores occlusion.
std::vector<std::pair<Action, double>> RankByUtility(const PlanningContext& context,
                                                     const OcclusionMap* occlusion, int count);

}  // namespace cogrec::search
