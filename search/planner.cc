#include "search/planner.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <random>

#include "core/input_error.h"
#include "search/utility.h"

namespace cogrec::search {
namespace {

BasePose2d BaseOf(const ActionSpace::Cell& cell) {
  return {cell.xy_W.x(), cell.xy_W.y(), cell.heading_rad};
}

Action Aimed(const PlanningContext& context, int standing, const Eigen::Vector3d& target_W) {
  Action action;
  action.standing = standing;
  action.base = BaseOf(context.actions->cells()[standing]);
  action.algorithm = context.params->algorithm;
  AimAt(*context.camera, action.base, target_W, &action.pan_rad, &action.tilt_rad);
  return action;
}

bool Used(const PlanningContext& context, int standing) {
  return std::find(context.used_standing.begin(), context.used_standing.end(), standing) !=
         context.used_standing.end();
}

// Uniform integer in [0, n) from one 32-bit draw (multiply-shift; identical on every platform).
std::size_t UniformIndex(std::mt19937& rng, std::size_t n) {
  return static_cast<std::size_t>((static_cast<std::uint64_t>(rng()) * n) >> 32);
}

class ProposedPlanner final : public SearchPlanner {
 public:
  explicit ProposedPlanner(bool use_occlusion) : use_occlusion_(use_occlusion) {}
  std::string name() const override { return use_occlusion_ ? "proposed" : "occlusion_blind"; }

 protected:
  std::vector<Candidate> DoRank(const PlanningContext& context) override {
    std::vector<Candidate> out;
    for (auto& [action, score] :
         RankByUtility(context, use_occlusion_ ? context.occlusion : nullptr,
                       context.params->utility.fallback_count)) {
      out.push_back({action, score});
    }
    return out;
  }

 private:
  bool use_occlusion_;
};

class RandomPlanner final : public SearchPlanner {
 public:
  explicit RandomPlanner(std::uint32_t seed) : rng_(seed) {}
  std::string name() const override { return "random"; }

 protected:
  std::vector<Candidate> DoRank(const PlanningContext& context) override {
    std::vector<Candidate> out;
    const std::size_t n = context.actions->cells().size();
    const int count = context.params->utility.fallback_count;
    for (int i = 0; i < count; ++i) {
      const int standing = static_cast<int>(UniformIndex(rng_, n));
      out.push_back({Aimed(context, standing, context.space->Center()), 0.0});
    }
    return out;
  }

 private:
  std::mt19937 rng_;
};

class NearestPlanner final : public SearchPlanner {
 public:
  std::string name() const override { return "nearest"; }

 protected:
  std::vector<Candidate> DoRank(const PlanningContext& context) override {
    const auto& cells = context.actions->cells();
    std::vector<int> order;
    for (int i = 0; i < static_cast<int>(cells.size()); ++i) {
      if (!Used(context, i)) order.push_back(i);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return cells[a].travel_m < cells[b].travel_m; });
    const Eigen::Vector3d target = context.space->CellCenter(context.space->MostLikelyCell());
    std::vector<Candidate> out;
    for (std::size_t i = 0; i < order.size() && i < 20; ++i) {
      out.push_back({Aimed(context, order[i], target), -cells[order[i]].travel_m});
    }
    return out;
  }
};

class CoveragePlanner final : public SearchPlanner {
 public:
  explicit CoveragePlanner(const CoveragePlannerParams& params) : params_(params) {}
  std::string name() const override { return "coverage"; }

 protected:
  std::vector<Candidate> DoRank(const PlanningContext& context) override {
    const auto& cells = context.actions->cells();
    const Eigen::Vector3d center = context.space->Center();
    std::vector<Candidate> out;
    for (int i = 0; i < params_.ring_poses; ++i) {
      const double angle = 2.0 * M_PI * i / params_.ring_poses;
      const Eigen::Vector2d ring =
          center.head<2>() + params_.ring_radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      // The nearest standing cell to the ring point.
      int best = -1;
      double best_d = 1e9;
      for (int s = 0; s < static_cast<int>(cells.size()); ++s) {
        const double d = (cells[s].xy_W - ring).squaredNorm();
        if (d < best_d) best_d = d, best = s;
      }
      if (best < 0 || Used(context, best)) continue;
      if (std::any_of(out.begin(), out.end(),
                      [&](const Candidate& c) { return c.action.standing == best; })) {
        continue;
      }
      out.push_back({Aimed(context, best, center), -static_cast<double>(i)});
    }
    return out;
  }

 private:
  CoveragePlannerParams params_;
};

}  // namespace

const char* ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kPoseFound: return "pose found";
    case PlanStatus::kTargetConfirmed: return "target confirmed";
    case PlanStatus::kNoContextForTarget: return "no context for the target in the world";
    case PlanStatus::kEmptySearchSpace: return "empty search space";
    case PlanStatus::kNoReachablePose: return "no reachable standing cell";
    case PlanStatus::kAllPathsBlocked: return "every candidate pose's path is blocked";
    case PlanStatus::kMassExhausted: return "remaining probability mass exhausted";
    case PlanStatus::kBudgetExhausted: return "pose budget exhausted";
    case PlanStatus::kBaseFailed: return "the base failed to move";
    case PlanStatus::kCameraFailed: return "the camera delivered no frame";
    case PlanStatus::kRobotFailed: return "the robot failed";
  }
  return "unknown";
}

PlanResult SearchPlanner::Plan(const PlanningContext& context) {
  COGREC_CHECK(context.space && context.occlusion && context.detection && context.camera &&
                   context.grid && context.actions && context.params,
               "SearchPlanner::Plan: incomplete context");
  PlanResult result;
  if (context.space->empty()) {
    result.status = PlanStatus::kEmptySearchSpace;
    result.message = "the search space has no cell";
    return result;
  }
  if (context.actions->empty()) {
    result.status = PlanStatus::kNoReachablePose;
    result.message = "no standing cell is free, reachable and within range of the search space";
    return result;
  }
  const std::vector<Candidate> candidates = DoRank(context);
  int unreachable_skipped = 0;
  for (const Candidate& candidate : candidates) {
    if (std::find(context.unreachable_standing.begin(), context.unreachable_standing.end(),
                  candidate.action.standing) != context.unreachable_standing.end()) {
      ++unreachable_skipped;
      continue;
    }
    const ActionSpace::Cell& cell = context.actions->cells()[candidate.action.standing];
    GridPath path = FindPath(*context.grid, context.robot_grid_cell, cell.grid_cell);
    if (!path.found) {
      ++result.blocked_skipped;
      continue;
    }
    result.status = PlanStatus::kPoseFound;
    result.action = candidate.action;
    result.utility = candidate.score;
    result.path = std::move(path);
    result.X_WC = CameraPoseInWorld(*context.camera, result.action.base, result.action.pan_rad,
                                    result.action.tilt_rad);
    result.message = name() + ": pose found, path " + std::to_string(result.path.length_m) + " m";
    return result;
  }
  // Paths blocked only when a path was looked for: candidates that all stand where the base
  // failed to go leave no reachable pose.
  result.status = result.blocked_skipped == 0 ? PlanStatus::kNoReachablePose
                                              : PlanStatus::kAllPathsBlocked;
  result.message = name() + ": " + ToString(result.status);
  if (unreachable_skipped > 0) {
    result.message += " (" + std::to_string(unreachable_skipped) +
                      " candidates stand where the base failed to go)";
  }
  return result;
}

std::vector<std::pair<Action, double>> RankByUtility(const PlanningContext& context,
                                                     const OcclusionMap* occlusion, int count) {
  const SearchParams& params = *context.params;
  const UtilityEvaluator evaluator(*context.space, occlusion, *context.detection,
                                   context.algorithm, context.light, *context.camera,
                                   params.action_space.pans_rad, params.action_space.tilts_rad);
  const auto& cells = context.actions->cells();
  const OccupancyGrid2d& grid = *context.grid;
  const int stride = params.utility.coarse_stride;
  const double travel_cost = params.utility.travel_cost_per_m;
  std::vector<double> best_score(cells.size(), -1e300);
  std::vector<int> best_configuration(cells.size(), -1);
  // Standing cells the base failed to reach are not ranked: the `count` best are all candidates.
  std::vector<bool> unreachable(cells.size(), false);
  for (int s : context.unreachable_standing) unreachable[s] = true;
  // A cell is scored once; one that cannot reach the floor below is left unscored.
  std::vector<bool> tried(cells.size(), false);
  // The floor: the keep-th best score so far. A cell below it can neither be among the `count`
  // best at the end nor among the refine_count best coarse cells, so its exact score is not
  // needed (EvaluateBest bounds it instead).
  const auto keep_best = static_cast<std::size_t>(std::max(count, params.utility.refine_count));
  std::priority_queue<double, std::vector<double>, std::greater<>> kept;
  auto floor = [&] {
    return kept.size() < keep_best ? -std::numeric_limits<double>::infinity() : kept.top();
  };
  auto evaluate = [&](int s) {
    if (tried[s] || unreachable[s]) return;
    tried[s] = true;
    const double travel = travel_cost * cells[s].travel_m;
    const UtilityEvaluator::Best best = evaluator.EvaluateBest(cells[s], floor() + travel);
    if (best.configuration < 0) return;
    best_configuration[s] = best.configuration;
    best_score[s] = best.utility - travel;
    kept.push(best_score[s]);
    if (kept.size() > keep_best) kept.pop();
  };
  // Higher score first; equal scores in cell order, so that the ranking does not depend on which
  // cells were left unscored.
  auto higher = [&](int a, int b) {
    return best_score[a] > best_score[b] || (best_score[a] == best_score[b] && a < b);
  };
  // Coarse pass, then full resolution around the best coarse cells.
  std::vector<int> coarse;
  for (int s = 0; s < static_cast<int>(cells.size()); ++s) {
    const int ix = cells[s].grid_cell % grid.nx(), iy = cells[s].grid_cell / grid.nx();
    if (ix % stride == 0 && iy % stride == 0 && !unreachable[s]) {
      evaluate(s);
      if (best_configuration[s] >= 0) coarse.push_back(s);
    }
  }
  if (stride > 1) {
    std::sort(coarse.begin(), coarse.end(), higher);
    const int refine = std::min<int>(params.utility.refine_count, coarse.size());
    for (int i = 0; i < refine; ++i) {
      const int g = cells[coarse[i]].grid_cell;
      const int gx = g % grid.nx(), gy = g / grid.nx();
      for (int dy = -stride + 1; dy < stride; ++dy) {
        for (int dx = -stride + 1; dx < stride; ++dx) {
          const int x = gx + dx, y = gy + dy;
          if (x < 0 || y < 0 || x >= grid.nx() || y >= grid.ny()) continue;
          const int s = context.actions->FindGridCell(grid.Index(x, y));
          if (s >= 0) evaluate(s);
        }
      }
    }
  }
  std::vector<int> order;
  for (int s = 0; s < static_cast<int>(cells.size()); ++s) {
    if (best_configuration[s] >= 0) order.push_back(s);
  }
  const int keep = std::min<int>(count, order.size());
  std::partial_sort(order.begin(), order.begin() + keep, order.end(), higher);
  std::vector<std::pair<Action, double>> out;
  for (int i = 0; i < keep; ++i) {
    const int s = order[i];
    Action action;
    action.standing = s;
    action.base = BaseOf(cells[s]);
    action.pan_rad = evaluator.pan_rad(best_configuration[s]);
    action.tilt_rad = evaluator.tilt_rad(best_configuration[s]);
    action.algorithm = params.algorithm;
    out.push_back({action, best_score[s]});
  }
  return out;
}

std::unique_ptr<SearchPlanner> MakeSearchPlanner(const SearchParams& params) {
  if (params.planner == "proposed") return std::make_unique<ProposedPlanner>(true);
  if (params.planner == "occlusion_blind") return std::make_unique<ProposedPlanner>(false);
  if (params.planner == "random") return std::make_unique<RandomPlanner>(params.random.seed);
  if (params.planner == "nearest") return std::make_unique<NearestPlanner>();
  if (params.planner == "coverage") return std::make_unique<CoveragePlanner>(params.coverage);
  std::string valid;
  for (const auto& name : PlannerNames()) valid += (valid.empty() ? "" : ", ") + name;
  throw InputError("planner: unknown value '" + params.planner + "' (valid: " + valid + ")");
}

}  // namespace cogrec::search
