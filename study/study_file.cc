#include "study/study_file.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "core/input_error.h"
#include "core/yaml_reader.h"
#include "errand/scenario.h"
#include "search/search_params.h"

namespace cogrec::study {
namespace {

std::uint64_t Fnv1a64(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A list of distinct names.
std::vector<std::string> Names(const YamlReader& reader, const std::string& key) {
  const std::vector<std::string> names = reader.StringList(key, {});
  if (names.empty()) reader.Fail(key, "is required: a non-empty list of names");
  std::set<std::string> seen;
  for (const std::string& name : names) {
    if (!seen.insert(name).second) reader.Fail(key, "lists '" + name + "' twice");
  }
  return names;
}

}  // namespace

const char* ToString(StudyMode mode) {
  return mode == StudyMode::kPlanningOnly ? "planning_only" : "full";
}

std::uint32_t Fnv1a32(const std::string& text) {
  std::uint32_t h = 2166136261u;
  for (unsigned char c : text) h = (h ^ c) * 16777619u;
  return h;
}

WorldKey KeyOf(const StudyConfig& study, int world) {
  WorldKey key;
  key.world = world;
  key.run = world % study.trials;
  const int cell = world / study.trials;
  key.target = cell % static_cast<int>(study.targets.size());
  key.condition = cell / static_cast<int>(study.targets.size());
  // 31 bits: world and scenario files take seeds as whole numbers up to 2^31 - 1.
  key.seed = Fnv1a32(std::to_string(study.seed) + "/" + study.conditions[key.condition].name +
                     "/" + study.targets[key.target] + "/" + std::to_string(key.run)) &
             0x7fffffffu;
  return key;
}

StudyConfig LoadStudy(const std::string& path) {
  const YamlReader top = YamlReader::LoadFile(path);
  StudyConfig study;
  study.file = path;
  study.file_hash = Fnv1a64(ReadBytes(path));
  study.name = top.String("study", std::filesystem::path(path).stem().string());
  const int seed = top.Integer("seed", 1);
  if (seed < 0) top.Fail("seed", "must be a whole number >= 0");
  study.seed = static_cast<unsigned>(seed);
  const std::string mode = top.String("mode", ToString(StudyMode::kFull));
  if (mode == ToString(StudyMode::kPlanningOnly)) {
    study.mode = StudyMode::kPlanningOnly;
  } else if (mode != ToString(StudyMode::kFull)) {
    top.Fail("mode", "'" + mode + "' is not a mode (valid: full, planning_only)");
  }
  study.trials = top.Integer("trials", 1);
  if (study.trials < 1 || study.trials > 100000) top.Fail("trials", "must be in [1, 100000]");

  const YamlReader budget = top.OptionalMap("budget");
  study.max_poses = budget.Integer("max_poses", study.max_poses);
  if (study.max_poses < 1 || study.max_poses > 100) budget.Fail("max_poses", "must be in [1, 100]");
  study.confirmation_threshold =
      budget.PositiveNumber("confirmation_threshold", study.confirmation_threshold);
  if (study.confirmation_threshold >= 1.0) {
    budget.Fail("confirmation_threshold", "must be in (0, 1)");
  }
  budget.Finish();

  study.targets = Names(top, "targets");
  study.planners = Names(top, "planners");
  const std::vector<std::string>& known = search::PlannerNames();
  for (const std::string& planner : study.planners) {
    if (std::find(known.begin(), known.end(), planner) == known.end()) {
      std::string valid;
      for (const std::string& k : known) valid += (valid.empty() ? "" : ", ") + k;
      top.Fail("planners", "unknown planner '" + planner + "' (valid: " + valid + ")");
    }
  }

  const YamlReader findable = top.OptionalMap("findable");
  FindabilityParams& f = study.findable;
  f.min_visible_fraction = findable.PositiveNumber("min_visible_fraction", f.min_visible_fraction);
  f.min_visible_px = findable.Integer("min_visible_px", f.min_visible_px);
  f.max_poses_tried = findable.Integer("max_poses_tried", f.max_poses_tried);
  findable.Finish();
  std::string error;
  if (!f.IsValid(&error)) top.Fail("findable", error);
  study.wrong_object_m = top.PositiveNumber("wrong_object_m", study.wrong_object_m);
  if (top.Has("detection_model")) study.detection_model_path = top.ExistingPath("detection_model");

  const WorldDistribution worlds = ReadWorldDistribution(top.Map("worlds"), WorldDistribution{});
  std::set<std::string> names;
  for (const YamlReader& c : top.MapList("conditions")) {
    Condition condition;
    condition.name = c.String("name");
    if (condition.name.empty() || condition.name.find_first_of("/ \t") != std::string::npos) {
      c.Fail("name", "must be a non-empty name without spaces or '/'");
    }
    if (!names.insert(condition.name).second) c.Fail("name", "'" + condition.name + "' is used twice");
    condition.worlds = ReadWorldDistribution(c.OptionalMap("worlds"), worlds);
    c.Finish();
    study.conditions.push_back(std::move(condition));
  }
  if (study.conditions.empty()) study.conditions.push_back({"default", worlds});
  top.Finish();

  // Every target and model name against the catalogue, before any trial runs.
  for (const Condition& condition : study.conditions) {
    for (const std::string& target : study.targets) {
      try {
        const WorldGenerator generator(condition.worlds, target, &study.footprints);
      } catch (const InputError& e) {
        throw InputError(path + ": conditions '" + condition.name + "': " + e.what());
      }
    }
  }
  return study;
}

nlohmann::json StudyJson(const StudyConfig& study, int shard_index, int shard_count) {
  nlohmann::json conditions = nlohmann::json::array();
  for (const Condition& c : study.conditions) conditions.push_back(c.name);
  char hash[32];
  std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(study.file_hash));
  nlohmann::json json = {
      {"study", study.name},
      {"file", std::filesystem::absolute(study.file).lexically_normal().string()},
      {"file_hash", hash},
      {"seed", study.seed},
      {"max_poses", study.max_poses},
      {"confirmation_threshold", study.confirmation_threshold},
      {"planners", study.planners},
      {"conditions", conditions},
      {"targets", study.targets},
      {"trials_per_cell", study.trials},
      {"worlds", study.worlds()},
      {"trials", study.trial_count()},
      {"findable", {{"min_visible_fraction", study.findable.min_visible_fraction},
                    {"min_visible_px", study.findable.min_visible_px},
                    {"max_poses_tried", study.findable.max_poses_tried}}},
      {"wrong_object_m", study.wrong_object_m},
      {"shard", std::to_string(shard_index) + "/" + std::to_string(shard_count)},
  };
  // Written only when not full, so that study directories from before modes existed still resume
  // and merge with a run of today.
  if (study.mode != StudyMode::kFull) json["mode"] = ToString(study.mode);
  return json;
}

}  // namespace cogrec::study
