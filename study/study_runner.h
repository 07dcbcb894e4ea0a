#pragma once

#include <string>
#include <vector>

#include "sim/gl/gl_context.h"
#include "study/study_file.h"

namespace cogrec::study {

struct StudyRunOptions {
  std::string out_dir;
  int jobs = 1;  // worker processes
  // This run's slice: the worlds with world % shard_count == shard_index - 1.
  int shard_index = 1, shard_count = 1;
  // Continue a study directory: run only the trials missing from its trials.jsonl.
  bool resume = false;
  std::string models_path;
  sim::GlContextKind context = sim::GlContextKind::kOsmesa;
  // A progress bar on stderr when it is a terminal; a line every 5 % otherwise.
  bool progress = true;
};

struct StudyRunSummary {
  int trials = 0;        // in this run's slice
  int already_done = 0;  // found in trials.jsonl when resuming
  int ran = 0;
  int errors = 0;  // trials that could not run (their "error")
  double wall_time_s = 0.0;
};

// Runs a study into options.out_dir (docs/studies.md): study.json first, then one line of
// trials.jsonl per finished trial, appended as it ends, from `jobs` worker processes that each
// read the object models once. Throws InputError for bad options, an --out that is not this
// study's directory, or files that cannot be written.
StudyRunSummary RunStudy(const StudyConfig& study, const StudyRunOptions& options);

// Reads a study directory's trials.jsonl: every complete line, in file order. A last line
// without its newline (the study was killed while writing it) is left out; with `repair` the file
// is cut back to its last complete line. Throws InputError naming the file and line for a line
// that is not a JSON object with an integer "trial", or a trial that appears twice.
std::vector<nlohmann::json> ReadTrialLines(const std::string& dir, bool repair = false);

// Joins study directories of one study (the shards of a study, or runs of disjoint parts) into
// out_dir: their study.json must agree apart from the shard, no trial may appear twice; the
// trials are written sorted by trial index, and the worlds' files are copied. Throws InputError
// naming the directory at fault.
struct MergeSummary {
  int trials = 0;    // merged
  int expected = 0;  // the study's, from study.json
};
MergeSummary MergeStudies(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace cogrec::study
