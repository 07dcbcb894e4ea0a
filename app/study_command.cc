#include <cstdio>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "app/commands.h"
#include "core/input_error.h"
#include "errand/scenario.h"
#include "study/report.h"
#include "study/study_file.h"
#include "study/study_runner.h"

namespace cogrec::app {
namespace {

struct StudyFlags {
  std::string study;
  study::StudyRunOptions run;  // --out, --jobs, --shard, --resume, --context, --models
  std::pair<int, int> shard{1, 1};  // --shard I/N
  bool quiet = false;
};

struct MergeFlags {
  std::vector<std::string> dirs;
  std::string out;
};

struct ReportFlags {
  std::string dir;
  bool no_plots = false;
};

// The shard "I/N", 1 <= I <= N, as (I, N).
std::pair<int, int> ParseShard(const std::string& text, const std::string& flag) {
  int i = 0, n = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &rest) != 2 || n < 1 || i < 1 || i > n) {
    throw InputError(flag + ": must be I/N with 1 <= I <= N (the I-th of N slices), got '" +
                     text + "'");
  }
  return {i, n};
}

int RunStudyCommand(const StudyFlags& flags) {
  study::StudyRunOptions options = flags.run;
  std::tie(options.shard_index, options.shard_count) = flags.shard;
  options.progress = !flags.quiet;
  const study::StudyConfig study = study::LoadStudy(flags.study);
  const study::StudyRunSummary summary = study::RunStudy(study, options);
  std::printf("study %s, shard %d/%d: %d trials, %d done before, %d run now (%d could not run) in "
              "%.1f s; trials: %s/trials.jsonl\n",
              study.name.c_str(), options.shard_index, options.shard_count, summary.trials, summary.already_done,
              summary.ran, summary.errors, summary.wall_time_s, flags.run.out_dir.c_str());
  return 0;
}

}  // namespace

Action AddStudyCommand(CLI::App* study) {
  auto flags = std::make_shared<StudyFlags>();
  auto merge_flags = std::make_shared<MergeFlags>();
  auto report_flags = std::make_shared<ReportFlags>();
  auto options = std::make_shared<CommandOptions>(study);
  study::StudyRunOptions& run = flags->run;
  run.models_path = errand::DefaultObjectModelsPath();
  options->Value("study", &flags->study, "Study file, e.g. scenarios/fig10.yaml");
  options->Value("--out", &run.out_dir, "Study directory: study.json, trials.jsonl, worlds/");
  options->Value("--jobs", &run.jobs, "Worker processes running trials in parallel")
      .ShowDefault();
  options->Parsed<std::pair<int, int>>(
      "--shard", &flags->shard, "1/1", ParseShard,
      "Run the I-th of N disjoint slices of the worlds (I/N, 1 <= I <= N)");
  options->Switch("--resume", &run.resume,
                  "Continue --out: run only the trials missing from its trials.jsonl");
  options->GlContext(&run.context);
  options->Value("--models", &run.models_path, "Object models from `cogrec train`").ShowDefault();
  options->Switch("--quiet", &flags->quiet, "No progress on stderr");
  study->footer(
      "Runs a randomized study (docs/studies.md): every world of the study file is drawn from "
      "its seed and every planner runs on it. Each finished trial is appended to "
      "DIR/trials.jsonl at once, so a killed study loses only the trials in flight; --resume "
      "runs the rest. Each world's files are in DIR/worlds/wNNNNN/ (`cogrec run "
      "DIR/worlds/wNNNNN/scenario.yaml --planner P --out RUN` reruns one trial).\n\n"
      "  cogrec study merge DIR... --out DIR   joins the shards of a study\n"
      "  cogrec study report DIR               writes its summary and plots");

  CLI::App* merge = study->add_subcommand("merge", "Join study directories (the shards of a study)");
  auto merge_options = std::make_shared<CommandOptions>(merge);
  merge_options->Repeated("dirs", &merge_flags->dirs, "Study directories").Required();
  merge_options->Value("--out", &merge_flags->out, "New directory for the merged study").Required();

  CLI::App* report = study->add_subcommand(
      "report", "Summarise a study directory: summary.json, summary.csv, fig10.md, plots/*.png");
  auto report_options = std::make_shared<CommandOptions>(report);
  report_options->Value("dir", &report_flags->dir, "Study directory").Required();
  report_options->Switch("--no-plots", &report_flags->no_plots, "Only the summaries, no PNG plots");
  report->footer(
      "Per planner x condition: trials, success among findable trials with its 95 % Wilson "
      "interval, poses (mean, median, maximum) and path length; the paired difference in poses "
      "between proposed and each baseline with a 95 % interval (a miss counts as the budget plus "
      "one); the Fig. 10 table; plots by scripts/plot-study (Debian's python3-matplotlib).");

  return [=]() -> int {
    if (report->parsed()) {
      report_options->Check();
      study::ReportOptions options;
      options.plots = !report_flags->no_plots;
      const study::ReportFiles files = study::WriteStudyReport(report_flags->dir, options);
      for (const std::string& file : files.written) std::printf("wrote %s\n", file.c_str());
      return 0;
    }
    if (merge->parsed()) {
      merge_options->Check();
      const study::MergeSummary merged = study::MergeStudies(merge_flags->dirs, merge_flags->out);
      std::printf("merged %zu directories: %d of the study's %d trials in %s/trials.jsonl%s\n",
                  merge_flags->dirs.size(), merged.trials, merged.expected,
                  merge_flags->out.c_str(),
                  merged.trials < merged.expected ? " (not all: a shard is missing or unfinished)"
                                                  : "");
      return 0;
    }
    if (flags->study.empty()) {
      throw InputError("cogrec study: give a study file (cogrec study STUDY.yaml --out DIR), or "
                       "a subcommand: merge, report (see cogrec study --help)");
    }
    if (flags->run.out_dir.empty()) throw InputError("cogrec study: --out DIR is required");
    options->Check();
    return RunStudyCommand(*flags);
  };
}

}  // namespace cogrec::app
