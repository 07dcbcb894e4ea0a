#include "study/report_input.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include "core/input_error.h"
#include "study/trials_file.h"

namespace cogrec::study {
namespace {

using nlohmann::json;

// Reads typed keys of one JSON object; every error names `where` (the file, and the line of
// trials.jsonl) and the key.
class KeyReader {
 public:
  KeyReader(const json& object, std::string where) : object_(object), where_(std::move(where)) {}

  std::int64_t Int64(const char* key) const {
    const json& value = At(key);
    if (!value.is_number_integer()) Fail(key, "must be an integer", value);
    if (value.is_number_unsigned() &&
        value.get<std::uint64_t>() > std::uint64_t(std::numeric_limits<std::int64_t>::max())) {
      Fail(key, "is too large", value);
    }
    return value.get<std::int64_t>();
  }
  int Int(const char* key, int min) const {
    const std::int64_t value = Int64(key);
    if (value < min || value > std::numeric_limits<int>::max()) {
      Fail(key, "must be an integer >= " + std::to_string(min), At(key));
    }
    return static_cast<int>(value);
  }
  double Number(const char* key) const {
    const json& value = At(key);
    if (!value.is_number()) Fail(key, "must be a number", value);
    return value.get<double>();
  }
  bool Bool(const char* key) const {
    const json& value = At(key);
    if (!value.is_boolean()) Fail(key, "must be true or false", value);
    return value.get<bool>();
  }
  std::string String(const char* key) const {
    const json& value = At(key);
    if (!value.is_string()) Fail(key, "must be a string", value);
    return value.get<std::string>();
  }
  std::optional<std::string> StringOrNull(const char* key) const {
    if (At(key).is_null()) return std::nullopt;
    if (!At(key).is_string()) Fail(key, "must be a string or null", At(key));
    return At(key).get<std::string>();
  }
  void CheckNumberOrNull(const char* key) const {
    if (!At(key).is_null() && !At(key).is_number()) Fail(key, "must be a number or null", At(key));
  }
  void CheckObjectOrNull(const char* key) const {
    if (!At(key).is_null() && !At(key).is_object()) Fail(key, "must be an object or null", At(key));
  }
  // A non-empty list of distinct strings.
  std::vector<std::string> Names(const char* key) const {
    const json& value = At(key);
    if (!value.is_array() || value.empty()) Fail(key, "must be a non-empty list of names", value);
    std::vector<std::string> names;
    for (const json& name : value) {
      if (!name.is_string()) Fail(key, "must be a non-empty list of names", value);
      if (std::count(names.begin(), names.end(), name.get<std::string>()) > 0) {
        Fail(key, "names " + name.dump() + " twice", value);
      }
      names.push_back(name.get<std::string>());
    }
    return names;
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& rule) const {
    throw InputError(where_ + ": key \"" + key + "\": " + rule);
  }

 private:
  const json& At(const char* key) const {
    const auto it = object_.find(key);
    if (it == object_.end()) throw InputError(where_ + ": key \"" + key + "\" is missing");
    return *it;
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& rule, const json& value) const {
    std::string got = value.dump();
    if (got.size() > 40) got = got.substr(0, 37) + "...";
    Fail(key, rule + ", got " + got);
  }

  const json& object_;
  std::string where_;
};

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": missing or unreadable");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// One JSON object, or an InputError naming `where`.
json ParseObject(const std::string& text, const std::string& where) {
  json value;
  try {
    value = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(where + ": not valid JSON (syntax error at byte " + std::to_string(e.byte) +
                     ")");
  }
  if (!value.is_object()) throw InputError(where + ": not a JSON object");
  return value;
}

int IndexOf(const std::vector<std::string>& names, const std::string& name) {
  return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
}

// The name must be one of `names`; returns its index.
int CheckedIndex(const KeyReader& keys, const char* key, const std::string& name,
                 const std::vector<std::string>& names) {
  const int index = IndexOf(names, name);
  if (index == static_cast<int>(names.size())) {
    std::string list;
    for (const std::string& known : names) list += (list.empty() ? "" : ", ") + known;
    keys.Fail(key, "\"" + name + "\" is not one of the study's (" + list + ")");
  }
  return index;
}

// The indices of docs/studies.md: world from condition, target and run; trial from world and
// planner; the budget is the study's.
void CheckIndices(const TrialRecord& r, const KeyReader& keys, const StudyInfo& study) {
  const int condition = CheckedIndex(keys, "condition", r.condition, study.conditions);
  const int target = CheckedIndex(keys, "target", r.target, study.targets);
  const int planner = CheckedIndex(keys, "planner", r.planner, study.planners);
  if (r.run >= study.trials_per_cell) {
    keys.Fail("run", std::to_string(r.run) + " is not below the study's trials per cell (" +
                         std::to_string(study.trials_per_cell) + ")");
  }
  const int world =
      (condition * static_cast<int>(study.targets.size()) + target) * study.trials_per_cell + r.run;
  if (r.world != world) {
    keys.Fail("world", std::to_string(r.world) + " differs from " + std::to_string(world) +
                           ", the index of its condition, target and run");
  }
  const int trial = world * static_cast<int>(study.planners.size()) + planner;
  if (r.trial != trial) {
    keys.Fail("trial", std::to_string(r.trial) + " differs from " + std::to_string(trial) +
                           " = world x planners + planner index");
  }
  if (r.max_poses != study.max_poses) {
    keys.Fail("max_poses", std::to_string(r.max_poses) + " differs from study.json's " +
                               std::to_string(study.max_poses));
  }
}

TrialRecord ParseTrial(const json& line, const std::string& where, const StudyInfo& study) {
  const KeyReader keys(line, where);
  const std::string name = keys.String("study");
  if (name != study.name) {
    keys.Fail("study", "\"" + name + "\" differs from study.json's \"" + study.name + "\"");
  }
  keys.Int64("seed");
  keys.CheckObjectOrNull("best_view");
  keys.CheckNumberOrNull("error_m");
  TrialRecord r;
  r.trial = keys.Int("trial", 0);
  r.world = keys.Int("world", 0);
  r.run = keys.Int("run", 0);
  r.condition = keys.String("condition");
  r.target = keys.String("target");
  r.planner = keys.String("planner");
  r.findable = keys.Bool("findable");
  r.found = keys.Bool("found");
  r.wrong_object = keys.Bool("wrong_object");
  r.poses = keys.Int("poses", 0);
  r.max_poses = keys.Int("max_poses", 1);
  r.path_length_m = keys.Number("path_length_m");
  r.status = keys.String("status");
  r.error = keys.StringOrNull("error");
  r.wall_time_s = keys.Number("wall_time_s");
  CheckIndices(r, keys, study);
  return r;
}

// The conditions x targets x trials_per_cell worlds and worlds x planners trials of the design.
void CheckCounts(const StudyInfo& s, const KeyReader& keys) {
  const long long worlds =
      static_cast<long long>(s.conditions.size()) * s.targets.size() * s.trials_per_cell;
  if (s.worlds != worlds) {
    keys.Fail("worlds", std::to_string(s.worlds) + " differs from conditions x targets x " +
                            "trials_per_cell = " + std::to_string(worlds));
  }
  const long long trials = worlds * static_cast<long long>(s.planners.size());
  if (s.trials != trials) {
    keys.Fail("trials", std::to_string(s.trials) + " differs from worlds x planners = " +
                            std::to_string(trials));
  }
}

}  // namespace

StudyInfo ReadStudyInfo(const std::string& path) {
  const json root = ParseObject(ReadWholeFile(path), path);
  const KeyReader keys(root, path);
  StudyInfo study;
  study.name = keys.String("study");
  study.file = keys.String("file");
  study.seed = keys.Int64("seed");
  if (root.contains("mode")) {
    study.mode = keys.String("mode");
    if (study.mode != "full" && study.mode != "planning_only") {
      keys.Fail("mode", "must be full or planning_only, got \"" + study.mode + "\"");
    }
  }
  study.max_poses = keys.Int("max_poses", 1);
  study.planners = keys.Names("planners");
  study.conditions = keys.Names("conditions");
  study.targets = keys.Names("targets");
  study.trials_per_cell = keys.Int("trials_per_cell", 1);
  study.worlds = keys.Int("worlds", 1);
  study.trials = keys.Int("trials", 1);
  CheckCounts(study, keys);
  return study;
}

TrialsFile ReadTrials(const std::string& path, const StudyInfo& study) {
  const TrialLines lines = ParseTrialLines(ReadWholeFile(path), path);
  TrialsFile file;
  file.partial_last_line = lines.partial_last_line;
  for (const TrialLine& line : lines.lines) {
    file.trials.push_back(ParseTrial(line.trial, path + ":" + std::to_string(line.line), study));
  }
  std::sort(file.trials.begin(), file.trials.end(),
            [](const TrialRecord& a, const TrialRecord& b) { return a.trial < b.trial; });
  return file;
}

}  // namespace cogrec::study
