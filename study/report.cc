#include "study/report.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include <nlohmann/json.hpp>

#include "core/atomic_output.h"
#include "core/input_error.h"
#include "study/report_input.h"
#include "study/report_summary.h"

namespace cogrec::study {
namespace {

namespace fs = std::filesystem;
// Keys in the order written, so summary.json reads like summary.csv.
using json = nlohmann::ordered_json;

// What the paired comparison charges a trial that did not find the target.
constexpr char kMissCountsAs[] = "max_poses + 1";
// The files the plot script writes into its OUT_DIR.
const char* const kPlotFiles[] = {"fig10.png", "poses.png", "success.png"};

template <typename T>
json OrNull(const std::optional<T>& value) {
  return value ? json(*value) : json(nullptr);
}

json IntervalJson(const std::optional<Interval>& interval) {
  if (!interval) return nullptr;
  return {{"lower", interval->lower}, {"upper", interval->upper}};
}

// A cell's scalar fields, in the order of summary.csv's columns; summary.json's cells hold the
// same keys.
struct Column {
  const char* name;
  std::function<json(const CellSummary&)> value;
};

const std::vector<Column>& CellColumns() {
  using C = const CellSummary&;
  static const std::vector<Column> columns = {
      {"planner", [](C c) { return json(c.planner); }},
      {"condition", [](C c) { return json(c.condition); }},
      {"trials", [](C c) { return json(c.trials); }},
      {"errors", [](C c) { return json(c.errors); }},
      {"findable", [](C c) { return json(c.findable); }},
      {"found_findable", [](C c) { return json(c.found_findable); }},
      {"success_rate", [](C c) { return OrNull(c.success_rate); }},
      {"success_wilson95_lower",
       [](C c) { return c.success_wilson95 ? json(c.success_wilson95->lower) : json(nullptr); }},
      {"success_wilson95_upper",
       [](C c) { return c.success_wilson95 ? json(c.success_wilson95->upper) : json(nullptr); }},
      {"wrong_object", [](C c) { return json(c.wrong_object); }},
      {"not_findable", [](C c) { return json(c.not_findable); }},
      {"not_findable_found", [](C c) { return json(c.not_findable_found); }},
      {"poses_mean", [](C c) { return OrNull(c.poses_mean); }},
      {"poses_median", [](C c) { return OrNull(c.poses_median); }},
      {"poses_max", [](C c) { return OrNull(c.poses_max); }},
      {"path_length_m_mean", [](C c) { return OrNull(c.path_length_m_mean); }},
      {"wall_time_s_mean", [](C c) { return OrNull(c.wall_time_s_mean); }},
  };
  return columns;
}

json CellJson(const CellSummary& cell) {
  json object;
  for (const Column& column : CellColumns()) object[column.name] = column.value(cell);
  object["poses"] = {{"found", cell.found_poses}, {"misses", cell.misses}};
  return object;
}

json DifferenceJson(const PairedDifference& d) {
  return {{"n", d.difference.n},
          {"mean", OrNull(d.difference.mean)},
          {"interval95", IntervalJson(d.difference.interval95)},
          {"proposed_fewer", d.proposed_fewer},
          {"equal", d.equal},
          {"proposed_more", d.proposed_more}};
}

json PairedJson(const PairedComparison& p) {
  return {{"planner", p.planner},
          {"reference", kProposedPlanner},
          {"condition", p.condition},
          {"difference", std::string("poses(") + kProposedPlanner + ") - poses(planner)"},
          {"findable", DifferenceJson(p.findable)},
          {"both_found", DifferenceJson(p.both_found)}};
}

json Fig10Json(const Fig10Table& table) {
  json rows = json::array();
  for (std::size_t t = 0; t < table.targets.size(); ++t) {
    json cells = json::array();
    for (std::size_t c = 0; c < table.conditions.size(); ++c) {
      const Fig10Cell& cell = table.cells[t][c];
      cells.push_back({{"condition", table.conditions[c]},
                       {"max_poses", OrNull(cell.max_poses)},
                       {"found", cell.found},
                       {"ran", cell.ran}});
    }
    rows.push_back({{"target", table.targets[t]}, {"cells", cells}});
  }
  return {{"planner", table.planner},
          {"statistic", "maximum poses over the trials that found the target"},
          {"paper", "chart only"},
          {"conditions", table.conditions},
          {"rows", rows}};
}

json SummaryJson(const StudyInfo& study, const TrialsFile& file, const StudySummary& summary) {
  json cells = json::array(), paired = json::array();
  for (const CellSummary& cell : summary.cells) cells.push_back(CellJson(cell));
  for (const PairedComparison& p : summary.paired) paired.push_back(PairedJson(p));
  const int present = static_cast<int>(file.trials.size());
  return {{"study", study.name},
          {"file", study.file},
          {"seed", study.seed},
          {"mode", study.mode},
          {"max_poses", study.max_poses},
          {"planners", study.planners},
          {"conditions", study.conditions},
          {"targets", study.targets},
          {"trials", present},
          {"trials_expected", study.trials},
          {"complete", present == study.trials},
          {"partial_last_line", file.partial_last_line},
          {"miss_counts_as", kMissCountsAs},
          {"cells", cells},
          {"paired", paired},
          {"fig10", Fig10Json(summary.fig10)}};
}

// A CSV field: numbers plain, null empty, text quoted where it holds a comma, quote or newline.
std::string CsvField(const json& value) {
  if (value.is_null()) return "";
  if (value.is_number_float()) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.6g", value.get<double>());
    return text;
  }
  if (!value.is_string()) return value.dump();
  const std::string text = value.get<std::string>();
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// One line of comma-separated fields, already CSV-formatted.
std::string CsvRow(const std::vector<std::string>& fields) {
  std::string row;
  for (std::size_t i = 0; i < fields.size(); ++i) row += (i == 0 ? "" : ",") + fields[i];
  return row + "\n";
}

std::string SummaryCsv(const StudySummary& summary) {
  std::vector<std::string> header;
  for (const Column& column : CellColumns()) header.push_back(column.name);
  std::string csv = CsvRow(header);
  for (const CellSummary& cell : summary.cells) {
    std::vector<std::string> fields;
    for (const Column& column : CellColumns()) fields.push_back(CsvField(column.value(cell)));
    csv += CsvRow(fields);
  }
  return csv;
}

// A cell of a markdown table row, with the pipe that ends it; a pipe in the text is escaped.
std::string MarkdownCell(const std::string& text) {
  std::string cell = " ";
  for (char c : text) cell += c == '|' ? std::string("\\|") : std::string(1, c);
  return cell + " |";
}

std::string Fig10CellText(const Fig10Cell& cell) {
  if (cell.ran == 0) return "no trials";
  const std::string count =
      " (" + std::to_string(cell.found) + "/" + std::to_string(cell.ran) + " found)";
  return (cell.max_poses ? std::to_string(*cell.max_poses) : std::string("none")) + count;
}

std::string Fig10Markdown(const StudyInfo& study, int present, const Fig10Table& table) {
  const std::string planner = "`" + table.planner + "`";
  std::string md = "# Fig. 10: the most poses " + planner + " took to find each target\n\n";
  md += "Study `" + study.name + "` (" + study.file + "): " + std::to_string(present) + " of " +
        std::to_string(study.trials) + " trials present. A cell is the maximum poses over the " +
        "trials of " + planner + " that found the target, then how many of its trials that ran " +
        "found it.\n\n";
  if (study.mode == "planning_only") {
    md += "**Planning only:** no look was rendered or recognised; each was synthesized from the "
          "true boxes and the target recognised at the detection table's rate (docs/studies.md, "
          "\"Planning only\"). These are the planners' figures, not the robot's.\n\n";
  }
  md += "| target |";
  std::string rule = "|---|";
  for (const std::string& condition : table.conditions) md += MarkdownCell(condition);
  for (std::size_t c = 0; c < table.conditions.size(); ++c) rule += "---:|";
  md += " paper |\n" + rule + "---|\n";
  for (std::size_t t = 0; t < table.targets.size(); ++t) {
    md += '|';
    md += MarkdownCell(table.targets[t]);
    for (const Fig10Cell& cell : table.cells[t]) md += MarkdownCell(Fig10CellText(cell));
    md += MarkdownCell("chart only") + "\n";
  }
  md += "\nThe paper column: the paper's Fig. 10 (section 4: seven targets, three runs under each "
        "of four conditions, the maximum poses recorded) is a chart, and its numbers are not in "
        "the paper's text, so none are given here.\n";
  return md;
}

void WriteTextFile(const fs::path& path, const std::string& text) {
  WriteAtomically(path, OutputKind::kFile, [&](const fs::path& staging) {
    std::ofstream out(staging, std::ios::binary);
    out << text;
    if (!out) throw InputError(path.string() + ": cannot be written");
  });
}

std::string ShellQuoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string LastLine(const std::string& output) {
  const std::size_t end = output.find_last_not_of("\n\r ");
  if (end == std::string::npos) return "no output";
  const std::size_t begin = output.find_last_of('\n', end);
  return output.substr(begin == std::string::npos ? 0 : begin + 1, end + 1 - (begin + 1));
}

// Runs `script SUMMARY OUT_DIR`; a failure is an InputError that quotes its last line of output.
void RunPlotScript(const std::string& script, const fs::path& summary, const fs::path& out_dir,
                   const fs::path& plots) {
  const std::string where = plots.string() + ": " + script;
  if (::access(script.c_str(), X_OK) != 0) {
    throw InputError(where + ": the plot script is missing or not executable");
  }
  const std::string command = ShellQuoted(script) + " " + ShellQuoted(summary.string()) + " " +
                              ShellQuoted(out_dir.string()) + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) throw InputError(where + ": cannot be started");
  std::string output;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0;) {
    output.append(buffer, n);
  }
  const int status = ::pclose(pipe);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw InputError(where + " failed (" + LastLine(output) + "); the summaries are written");
  }
  for (const char* name : kPlotFiles) {
    if (!fs::is_regular_file(out_dir / name)) throw InputError(where + ": wrote no " + name);
  }
}

}  // namespace

std::string DefaultPlotScript() { return COGREC_PLOT_SCRIPT; }

ReportFiles WriteStudyReport(const std::string& dir, const ReportOptions& options) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw InputError(dir + ": not a study directory (no such folder)");
  const StudyInfo study = ReadStudyInfo((root / "study.json").string());
  const TrialsFile file = ReadTrials((root / "trials.jsonl").string(), study);
  const StudySummary summary = SummarizeStudy(study, file.trials);
  ReportFiles files;
  auto write = [&](const fs::path& path, const std::string& text) {
    WriteTextFile(path, text);
    files.written.push_back(path.string());
  };
  write(root / "summary.json", SummaryJson(study, file, summary).dump(1) + "\n");
  write(root / "summary.csv", SummaryCsv(summary));
  write(root / "fig10.md",
        Fig10Markdown(study, static_cast<int>(file.trials.size()), summary.fig10));
  if (!options.plots) return files;
  const fs::path plots = root / "plots";
  WriteAtomically(plots, OutputKind::kDirectory, [&](const fs::path& staging) {
    RunPlotScript(options.plot_script, root / "summary.json", staging, plots);
  });
  for (const char* name : kPlotFiles) files.written.push_back((plots / name).string());
  return files;
}

}  // namespace cogrec::study
