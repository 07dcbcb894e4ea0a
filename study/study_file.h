#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/findability.h"
#include "study/world_generator.h"

namespace cogrec::study {

// One condition of a study: its name and the world distribution under it (the study's, with the
// condition's `worlds:` keys over it).
struct Condition {
  std::string name;
  WorldDistribution worlds;
};

// How a study's trials look (docs/studies.md, "Planning only").
enum class StudyMode {
  kFull,          // every look rendered by the bench and recognised
  kPlanningOnly,  // looks synthesized from the true boxes; the target recognised at the detection
                  // model's rate (study/planning_trial.h)
};
const char* ToString(StudyMode mode);

// A study file (docs/studies.md, "Study files"), loaded and validated.
struct StudyConfig {
  std::string file;
  std::string name;
  std::uint64_t file_hash = 0;  // FNV-1a of the file's bytes: a resumed study must be the same
  unsigned seed = 1;
  StudyMode mode = StudyMode::kFull;
  int trials = 1;  // worlds per (condition, target)
  int max_poses = 10;
  double confirmation_threshold = 0.9;
  std::vector<std::string> targets;
  std::vector<std::string> planners;
  std::vector<Condition> conditions;
  FindabilityParams findable;
  // A confirmed estimate farther than this from the target's centre is the wrong object [m].
  double wrong_object_m = 0.1;
  std::string detection_model_path;  // empty: the scenarios' default table
  // The footprints of the base worlds' catalogues, measured once by LoadStudy for every world
  // generator of the study (forked workers inherit them).
  FootprintCache footprints;

  int worlds() const {
    return static_cast<int>(conditions.size() * targets.size()) * trials;
  }
  int trial_count() const { return worlds() * static_cast<int>(planners.size()); }
};

// A world of the study: its cell and its seed (docs/studies.md, "The design").
struct WorldKey {
  int world = 0;
  int condition = 0, target = 0, run = 0;
  std::uint32_t seed = 0;
};
WorldKey KeyOf(const StudyConfig& study, int world);

// FNV-1a, 32 bits.
std::uint32_t Fnv1a32(const std::string& text);

// Loads and validates a study file and every world distribution in it (base worlds, catalogue
// names, planners). Throws InputError "file: key.path: rule".
StudyConfig LoadStudy(const std::string& path);

// study.json: what a study directory holds the trials of.
nlohmann::json StudyJson(const StudyConfig& study, int shard_index, int shard_count);

}  // namespace cogrec::study
