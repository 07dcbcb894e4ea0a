#include "search/search_params.h"

#include <cmath>

#include "core/input_error.h"
#include "core/yaml_reader.h"

namespace cogrec::search {
namespace {

std::vector<double> DegreesToRadians(std::vector<double> degrees) {
  for (double& angle : degrees) angle *= M_PI / 180.0;
  return degrees;
}

}  // namespace

const std::vector<std::string>& PlannerNames() {
  static const std::vector<std::string> names = {"proposed", "random", "nearest", "coverage",
                                                 "occlusion_blind"};
  return names;
}

bool SearchParams::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = message;
    return false;
  };
  bool known = false;
  std::string valid;
  for (const auto& name : PlannerNames()) {
    known = known || name == planner;
    valid += (valid.empty() ? "" : ", ") + name;
  }
  if (!known) return fail("planner: unknown value '" + planner + "' (valid: " + valid + ")");
  if (!(initial_light >= 0.0 && initial_light <= 1.0)) return fail("initial_light: must be in [0, 1]");
  if (!(search_space.cell_size_m > 0.0)) return fail("search_space.cell_size_m: must be positive");
  if (!(search_space.height_m >= search_space.cell_size_m)) {
    return fail("search_space.height_m: must be at least one cell");
  }
  if (!(action_space.cell_size_m > 0.0)) return fail("action_space.cell_size_m: must be positive");
  if (action_space.pans_rad.empty()) return fail("action_space.pans_deg: must not be empty");
  if (action_space.tilts_rad.empty()) return fail("action_space.tilts_deg: must not be empty");
  if (occlusion.azimuth_sectors < 1) return fail("occlusion.azimuth_sectors: must be at least 1");
  if (!belief.IsValid(error)) return false;
  if (!(utility.travel_cost_per_m >= 0.0)) return fail("utility.travel_cost_per_m: must be >= 0");
  if (utility.coarse_stride < 1) return fail("utility.coarse_stride: must be at least 1");
  if (utility.refine_count < 1) return fail("utility.refine_count: must be at least 1");
  if (utility.fallback_count < 1) return fail("utility.fallback_count: must be at least 1");
  if (!(stop.confirmation_threshold > 0.0 && stop.confirmation_threshold <= 1.0)) {
    return fail("stop.confirmation_threshold: must be in (0, 1]");
  }
  if (!(stop.min_remaining_mass >= 0.0 && stop.min_remaining_mass < 1.0)) {
    return fail("stop.min_remaining_mass: must be in [0, 1)");
  }
  if (stop.max_poses < 1) return fail("stop.max_poses: must be at least 1");
  if (!(coverage.ring_radius_m > 0.0)) return fail("coverage.ring_radius_m: must be positive");
  if (coverage.ring_poses < 1) return fail("coverage.ring_poses: must be at least 1");
  return true;
}

SearchParams LoadSearchParams(const std::string& path) {
  return ReadSearchParams(YamlReader::LoadFile(path));
}

SearchParams ReadSearchParams(const YamlReader& top) {
  SearchParams params;
  params.planner = top.Choice("planner", PlannerNames(), params.planner);
  params.algorithm = top.String("algorithm", params.algorithm);
  params.initial_light = top.NonNegativeNumber("initial_light", params.initial_light);

  const YamlReader space = top.OptionalMap("search_space");
  params.search_space.cell_size_m =
      space.PositiveNumber("cell_size_m", params.search_space.cell_size_m);
  params.search_space.height_m = space.PositiveNumber("height_m", params.search_space.height_m);
  space.Finish();

  const YamlReader actions = top.OptionalMap("action_space");
  params.action_space.cell_size_m =
      actions.PositiveNumber("cell_size_m", params.action_space.cell_size_m);
  if (actions.Has("pans_deg")) {
    params.action_space.pans_rad = DegreesToRadians(actions.NumberList("pans_deg", {}));
  }
  if (actions.Has("tilts_deg")) {
    params.action_space.tilts_rad = DegreesToRadians(actions.NumberList("tilts_deg", {}));
  }
  actions.Finish();

  const YamlReader occlusion = top.OptionalMap("occlusion");
  params.occlusion.azimuth_sectors =
      occlusion.Integer("azimuth_sectors", params.occlusion.azimuth_sectors);
  occlusion.Finish();

  const YamlReader belief = top.OptionalMap("belief");
  params.belief.not_target_floor =
      belief.PositiveNumber("not_target_floor", params.belief.not_target_floor);
  belief.Finish();

  const YamlReader utility = top.OptionalMap("utility");
  params.utility.travel_cost_per_m =
      utility.NonNegativeNumber("travel_cost_per_m", params.utility.travel_cost_per_m);
  params.utility.coarse_stride = utility.Integer("coarse_stride", params.utility.coarse_stride);
  params.utility.refine_count = utility.Integer("refine_count", params.utility.refine_count);
  params.utility.fallback_count = utility.Integer("fallback_count", params.utility.fallback_count);
  utility.Finish();

  const YamlReader stop = top.OptionalMap("stop");
  params.stop.confirmation_threshold =
      stop.PositiveNumber("confirmation_threshold", params.stop.confirmation_threshold);
  params.stop.min_remaining_mass =
      stop.NonNegativeNumber("min_remaining_mass", params.stop.min_remaining_mass);
  params.stop.max_poses = stop.Integer("max_poses", params.stop.max_poses);
  stop.Finish();

  const YamlReader random = top.OptionalMap("random");
  const int seed = random.Integer("seed", static_cast<int>(params.random.seed));
  if (seed < 0) random.Fail("seed", "must be zero or positive");
  params.random.seed = static_cast<std::uint32_t>(seed);
  random.Finish();

  const YamlReader coverage = top.OptionalMap("coverage");
  params.coverage.ring_radius_m =
      coverage.PositiveNumber("ring_radius_m", params.coverage.ring_radius_m);
  params.coverage.ring_poses = coverage.Integer("ring_poses", params.coverage.ring_poses);
  coverage.Finish();
  top.Finish();

  std::string error;
  if (!params.IsValid(&error)) {
    // IsValid says "field.path: rule": the field joins this mapping's key path.
    const std::size_t colon = error.find(": ");
    if (colon == std::string::npos) top.Fail("", error);
    top.Fail(error.substr(0, colon), error.substr(colon + 2));
  }
  return params;
}

}  // namespace cogrec::search
