#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cogrec::study {

// What a study directory's study.json says was run (docs/studies.md).
struct StudyInfo {
  std::string name;
  std::string file;  // the study file it came from
  std::int64_t seed = 0;
  // "full", or "planning_only" (looks synthesized, the target recognised at the detection
  // table's rate: docs/studies.md); study.json names it only when not full.
  std::string mode = "full";
  int max_poses = 0;  // the pose budget of every trial
  std::vector<std::string> planners;
  std::vector<std::string> conditions;
  std::vector<std::string> targets;
  int trials_per_cell = 0;
  int worlds = 0;  // conditions x targets x trials_per_cell
  int trials = 0;  // worlds x planners
};

// The keys of one trials.jsonl line that the report reads.
struct TrialRecord {
  int trial = 0;
  int world = 0;
  int run = 0;
  std::string condition;
  std::string target;
  std::string planner;
  bool findable = false;
  bool found = false;
  bool wrong_object = false;
  int poses = 0;
  int max_poses = 0;
  double path_length_m = 0.0;
  std::string status;
  std::optional<std::string> error;  // set when the trial could not run
  double wall_time_s = 0.0;

  bool Ran() const { return !error.has_value(); }
};

struct TrialsFile {
  std::vector<TrialRecord> trials;  // sorted by trial index
  // The file ended in a line without its newline (a study killed mid-write), which is skipped.
  bool partial_last_line = false;
};

// Throws InputError, one line naming the file and the key, when study.json is missing, is not
// JSON, lacks a key or holds a value of the wrong type, or its counts do not add up.
StudyInfo ReadStudyInfo(const std::string& path);

// Throws InputError naming the file and the line when trials.jsonl is missing, a line is not a
// JSON object, lacks a key of docs/studies.md or holds it with the wrong type, names a planner,
// condition or target the study does not have, has indices that disagree with each other, or
// repeats a trial index.
TrialsFile ReadTrials(const std::string& path, const StudyInfo& study);

}  // namespace cogrec::study
