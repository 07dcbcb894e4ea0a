#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "search/action_space.h"
#include "search/belief_update.h"
#include "search/occlusion.h"
#include "search/search_space.h"

namespace cogrec {
// core/yaml_reader.h (cogrec_yaml), which search links privately: its headers need no yaml-cpp.
class YamlReader;
}  // namespace cogrec

namespace cogrec::search {

// The planners MakeSearchPlanner knows, by YAML name.
const std::vector<std::string>& PlannerNames();

struct UtilityParams {
  // Score = u(s) - travel_cost_per_m * path length [1/m]; 0 ranks by utility alone (the paper).
  double travel_cost_per_m = 0.0;
  // Standing cells are first scored on every coarse_stride-th floor cell in x and y, then the
  // best refine_count of those are refined at full resolution. 1 scores every cell.
  int coarse_stride = 3;
  int refine_count = 4;
  // Best standing cells kept as fallbacks when the path to a better one is blocked.
  int fallback_count = 20;
};

struct StopParams {
  double confirmation_threshold = 0.9;  // a candidate's target posterior that ends the search
  // Stop when P(target in Ω and not yet missed) plus the best unconfirmed candidate's target
  // posterior of the last look falls below this.
  double min_remaining_mass = 0.05;
  int max_poses = 10;                   // looks before the budget is exhausted
};

struct RandomPlannerParams {
  std::uint32_t seed = 1;
};

struct CoveragePlannerParams {
  double ring_radius_m = 1.2;  // around Ω's centre
  int ring_poses = 8;
};

struct SearchParams {
  std::string planner = "proposed";  // one of PlannerNames()
  std::string algorithm = "sift";    // recognition algorithm of the detection table
  double initial_light = 1.0;        // illumination assumed before the first look, 0..1
  SearchSpaceParams search_space;
  ActionSpaceParams action_space;
  OcclusionParams occlusion;
  BeliefParams belief;
  UtilityParams utility;
  StopParams stop;
  RandomPlannerParams random;
  CoveragePlannerParams coverage;

  // Checks every field; false with "key: rule" in *error for the first that is wrong.
  bool IsValid(std::string* error) const;
};

// Loads SearchParams from a YAML file; absent keys keep their defaults. Angles in the file are in
// degrees (pans_deg, tilts_deg). Throws InputError "file: key.path: rule" for unknown keys, an
// unknown planner name (listing the valid ones) or a value out of range.
SearchParams LoadSearchParams(const std::string& path);
// The same from a mapping inside another file (a scenario's `planner:` section).
SearchParams ReadSearchParams(const YamlReader& reader);

}  // namespace cogrec::search
