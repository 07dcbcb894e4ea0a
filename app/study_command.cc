#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/input_error.h"
#include "errand/scenario.h"
#include "study/study_file.h"
#include "study/study_runner.h"

namespace cogrec::app {
namespace {

struct StudyFlags {
  std::string study;
  std::string out;
  int jobs = 1;
  std::string shard = "1/1";
  bool resume = false;
  std::string context = "osmesa";
  std::string models = errand::DefaultObjectModelsPath();
  bool quiet = false;
};

struct MergeFlags {
  std::vector<std::string> dirs;
  std::string out;
};

// "I/N" with 1 <= I <= N.
void ParseShard(const std::string& text, int* index, int* count) {
  int i = 0, n = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &rest) != 2 || n < 1 || i < 1 || i > n) {
    throw InputError("--shard: must be I/N with 1 <= I <= N (the I-th of N slices), got '" +
                     text + "'");
  }
  *index = i;
  *count = n;
}

int RunStudyCommand(const StudyFlags& flags) {
  study::StudyRunOptions options;
  ParseShard(flags.shard, &options.shard_index, &options.shard_count);
  options.out_dir = flags.out;
  options.jobs = flags.jobs;
  options.resume = flags.resume;
  options.models_path = flags.models;
  options.context = sim::ParseGlContextKind(flags.context, "--context");
  options.progress = !flags.quiet;
  const study::StudyConfig study = study::LoadStudy(flags.study);
  const study::StudyRunSummary summary = study::RunStudy(study, options);
  std::printf("study %s, shard %s: %d trials, %d done before, %d run now (%d could not run) in "
              "%.1f s; trials: %s/trials.jsonl\n",
              study.name.c_str(), flags.shard.c_str(), summary.trials, summary.already_done,
              summary.ran, summary.errors, summary.wall_time_s, flags.out.c_str());
  return 0;
}

}  // namespace

Action AddStudyCommand(CLI::App* study) {
  auto flags = std::make_shared<StudyFlags>();
  auto merge_flags = std::make_shared<MergeFlags>();
  study->add_option("study", flags->study, "Study file, e.g. scenarios/fig10.yaml");
  study->add_option("--out", flags->out, "Study directory: study.json, trials.jsonl, worlds/");
  study->add_option("--jobs", flags->jobs, "Worker processes running trials in parallel")
      ->capture_default_str();
  study->add_option("--shard", flags->shard,
                    "Run the I-th of N disjoint slices of the worlds (I/N, 1 <= I <= N)")
      ->capture_default_str();
  study->add_flag("--resume", flags->resume,
                  "Continue --out: run only the trials missing from its trials.jsonl");
  study->add_option("--context", flags->context, "Offscreen GL context: osmesa or egl")
      ->capture_default_str();
  study->add_option("--models", flags->models, "Object models from `cogrec train`")
      ->capture_default_str();
  study->add_flag("--quiet", flags->quiet, "No progress on stderr");
  study->footer(
      "Runs a randomized study (docs/studies.md): every world of the study file is drawn from "
      "its seed and every planner runs on it. Each finished trial is appended to "
      "DIR/trials.jsonl at once, so a killed study loses only the trials in flight; --resume "
      "runs the rest. Each world's files are in DIR/worlds/wNNNNN/ (`cogrec run "
      "DIR/worlds/wNNNNN/scenario.yaml --planner P --out RUN` reruns one trial).\n\n"
      "  cogrec study merge DIR... --out DIR   joins the shards of a study\n"
      "  cogrec study report DIR               writes its summary and plots");

  CLI::App* merge = study->add_subcommand("merge", "Join study directories (the shards of a study)");
  merge->add_option("dirs", merge_flags->dirs, "Study directories")->required();
  merge->add_option("--out", merge_flags->out, "New directory for the merged study")->required();

  return [study, merge, flags, merge_flags]() -> int {
    if (merge->parsed()) {
      const int trials = study::MergeStudies(merge_flags->dirs, merge_flags->out);
      std::printf("merged %zu directories: %d trials in %s/trials.jsonl\n",
                  merge_flags->dirs.size(), trials, merge_flags->out.c_str());
      return 0;
    }
    if (flags->study.empty()) {
      throw InputError("cogrec study: give a study file (cogrec study STUDY.yaml --out DIR), or "
                       "a subcommand: merge, report (see cogrec study --help)");
    }
    if (flags->out.empty()) throw InputError("cogrec study: --out DIR is required");
    return RunStudyCommand(*flags);
  };
}

}  // namespace cogrec::app
