#pragma once

#include <string>
#include <vector>

namespace cogrec::study {

// scripts/plot-study of the source tree this library was built from.
std::string DefaultPlotScript();

struct ReportOptions {
  bool plots = true;  // run the plot script for DIR/plots/*.png
  // Run as `plot_script SUMMARY_JSON OUT_DIR`; it must be executable.
  std::string plot_script = DefaultPlotScript();
};

struct ReportFiles {
  std::vector<std::string> written;  // the paths written, in the order written
};

// The report of a study directory (docs/studies.md, "The report"): reads DIR/study.json and
// DIR/trials.jsonl, which may hold only part of the study's trials, and writes DIR/summary.json,
// DIR/summary.csv and DIR/fig10.md, then with `plots` DIR/plots/*.png by running the plot script
// on summary.json. Each file is written whole or not at all; plots/ is replaced whole.
// Throws InputError, one line naming the file (and the line of trials.jsonl) and the problem, for
// a missing directory or file, a file that is not JSON, a trial line with a missing or wrongly
// typed key or indices that disagree with study.json, a repeated trial index, and a plot script
// that fails (its last line of output is in the message; the summaries are written by then).
ReportFiles WriteStudyReport(const std::string& dir, const ReportOptions& options = {});

}  // namespace cogrec::study
