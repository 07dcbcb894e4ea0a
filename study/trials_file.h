#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cogrec::study {

// A study directory's trials.jsonl (docs/studies.md): one JSON object a line, each with an
// integer "trial" that no other line has. The one reader of the runner (--resume, merge) and the
// report.
struct TrialLine {
  int line = 0;  // 1-based
  nlohmann::json trial;
};

struct TrialLines {
  std::vector<TrialLine> lines;  // every complete line, in file order
  // The text ends in a line without its newline (the study was killed while writing it), which is
  // not read: the runner cuts it off on --resume.
  bool partial_last_line = false;
  std::size_t complete_size = 0;  // bytes up to and with the last newline
};

// Parses the text of a trials.jsonl; `where` names it in errors. Throws InputError
// "WHERE:N: not valid JSON (syntax error at byte B)", "WHERE:N: not a trial (a JSON object with
// an integer \"trial\")" or "WHERE:N: trial T appears again (first at line M)".
TrialLines ParseTrialLines(const std::string& text, const std::string& where);

}  // namespace cogrec::study
