// The study report: summaries recomputed here from the JSON lines themselves, the Fig. 10 table,
// bad study directories, and the plots.
#include "study/report.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/input_error.h"
#include "tests/study/t975_table.h"

namespace cogrec::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- Writing study directories ----

json StudyJson(const std::string& name, const std::vector<std::string>& planners,
               const std::vector<std::string>& conditions, const std::vector<std::string>& targets,
               int trials_per_cell, int max_poses) {
  const int worlds = static_cast<int>(conditions.size() * targets.size()) * trials_per_cell;
  return {{"study", name},       {"file", "studies/" + name + ".yaml"},
          {"seed", 7},           {"max_poses", max_poses},
          {"planners", planners}, {"conditions", conditions},
          {"targets", targets},  {"trials_per_cell", trials_per_cell},
          {"worlds", worlds},    {"trials", worlds * static_cast<int>(planners.size())}};
}

// What one trial did; a trial with an error has its other results false / 0 (docs/studies.md).
struct Outcome {
  bool findable = true;
  bool found = true;
  int poses = 1;
  bool wrong_object = false;
  double path_length_m = 1.0;
  double wall_time_s = 0.5;
  std::optional<std::string> error = std::nullopt;
};

Outcome Failed(const std::string& reason) {
  return {.findable = false, .found = false, .poses = 0, .path_length_m = 0.0,
          .wall_time_s = 0.01, .error = reason};
}

// A trials.jsonl line with the indices of docs/studies.md.
json TrialLine(const json& study, int condition, int target, int run, int planner,
               const Outcome& o) {
  const int world = (condition * static_cast<int>(study["targets"].size()) + target) *
                        study["trials_per_cell"].get<int>() + run;
  const json best_view = {{"x_m", 0.4},     {"y_m", 1.2},          {"yaw_deg", 30.0},
                          {"pan_deg", 0.0}, {"tilt_deg", -20.0},   {"visible_fraction", 0.6},
                          {"visible_px", 900}};
  return {{"study", study["study"]},
          {"trial", world * static_cast<int>(study["planners"].size()) + planner},
          {"world", world},
          {"run", run},
          {"seed", 1000 + world},
          {"condition", study["conditions"][condition]},
          {"target", study["targets"][target]},
          {"planner", study["planners"][planner]},
          {"findable", o.findable},
          {"best_view", o.findable ? best_view : json(nullptr)},
          {"found", o.found},
          {"wrong_object", o.wrong_object},
          {"poses", o.poses},
          {"max_poses", study["max_poses"]},
          {"path_length_m", o.path_length_m},
          {"status", o.error ? "error" : o.found ? "found" : "budget_exhausted"},
          {"error_m", o.found ? json(o.wrong_object ? 0.4 : 0.02) : json(nullptr)},
          {"error", o.error ? json(*o.error) : json(nullptr)},
          {"wall_time_s", o.wall_time_s}};
}

class StudyReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("study_report_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `tail` is appended to trials.jsonl after the lines (a line cut short, say).
  void WriteStudy(const json& study, const std::vector<json>& lines, const std::string& tail = "") {
    std::ofstream(dir_ / "study.json") << study.dump(1) << "\n";
    std::ofstream out(dir_ / "trials.jsonl");
    for (const json& line : lines) out << line.dump() << "\n";
    out << tail;
  }
  void WriteTrialsText(const std::string& text) { std::ofstream(dir_ / "trials.jsonl") << text; }

  ReportFiles Report(bool plots = false) {
    ReportOptions options;
    options.plots = plots;
    return WriteStudyReport(dir_.string(), options);
  }
  // The message of the InputError the report throws, or "no error".
  std::string ReportError(const ReportOptions& options = {.plots = false}) {
    try {
      WriteStudyReport(dir_.string(), options);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  json Summary() const {
    std::ifstream in(dir_ / "summary.json");
    return json::parse(in);
  }
  std::string Text(const std::string& name) const {
    std::ifstream in(dir_ / name);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  fs::path dir_;
};

// ---- The summaries recomputed from the lines ----

std::optional<double> MeanOf(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / v.size();
}

void ExpectNumber(const json& value, std::optional<double> expected, const std::string& what) {
  if (!expected) {
    EXPECT_TRUE(value.is_null()) << what << ": " << value;
    return;
  }
  ASSERT_TRUE(value.is_number()) << what << ": " << value;
  EXPECT_NEAR(value.get<double>(), *expected, 1e-9 * (1 + std::abs(*expected))) << what;
}

std::vector<json> LinesOf(const std::vector<json>& lines, const std::string& planner,
                          const std::string& condition) {
  std::vector<json> chosen;
  for (const json& l : lines) {
    if (l["planner"] == planner && l["condition"] == condition) chosen.push_back(l);
  }
  return chosen;
}

bool Ran(const json& line) { return line["error"].is_null(); }
bool Flag(const json& line, const char* key) { return line[key].get<bool>(); }
double Number(const json& line, const char* key) { return line[key].get<double>(); }

void ExpectSuccess(const json& cell, int found, int findable) {
  EXPECT_EQ(cell["findable"], findable);
  EXPECT_EQ(cell["found_findable"], found);
  if (findable == 0) {
    EXPECT_TRUE(cell["success_rate"].is_null() && cell["success_wilson95_lower"].is_null());
    return;
  }
  const double p = static_cast<double>(found) / findable, z = 1.959963984540054, n = findable;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
  ExpectNumber(cell["success_rate"], p, "success_rate");
  ExpectNumber(cell["success_wilson95_lower"], std::max(0.0, centre - half), "wilson lower");
  ExpectNumber(cell["success_wilson95_upper"], std::min(1.0, centre + half), "wilson upper");
}

void ExpectPoses(const json& cell, std::vector<double> poses, int misses) {
  std::sort(poses.begin(), poses.end());
  EXPECT_EQ(cell["poses"]["found"].get<std::vector<double>>(), poses);
  EXPECT_EQ(cell["poses"]["misses"], misses);
  ExpectNumber(cell["poses_mean"], MeanOf(poses), "poses_mean");
  if (poses.empty()) {
    EXPECT_TRUE(cell["poses_median"].is_null() && cell["poses_max"].is_null());
    return;
  }
  const std::size_t n = poses.size();
  const double median = n % 2 ? poses[n / 2] : (poses[n / 2 - 1] + poses[n / 2]) / 2;
  ExpectNumber(cell["poses_median"], median, "poses_median");
  ExpectNumber(cell["poses_max"], poses.back(), "poses_max");
}

void ExpectCell(const json& cell, const std::vector<json>& lines) {
  int errors = 0, findable = 0, found = 0, wrong = 0, not_findable = 0, not_findable_found = 0;
  std::vector<double> poses, path_m, wall_s;
  for (const json& l : lines) {
    if (!Ran(l)) {
      ++errors;
      continue;
    }
    path_m.push_back(Number(l, "path_length_m"));
    wall_s.push_back(Number(l, "wall_time_s"));
    wrong += Flag(l, "wrong_object");
    const bool hit = Flag(l, "found");
    if (!Flag(l, "findable")) ++not_findable, not_findable_found += hit;
    if (Flag(l, "findable")) ++findable, found += hit;
    if (Flag(l, "findable") && hit) poses.push_back(Number(l, "poses"));
  }
  SCOPED_TRACE(cell.dump());
  EXPECT_EQ(cell["trials"], lines.size());
  EXPECT_EQ(cell["errors"], errors);
  EXPECT_EQ(cell["wrong_object"], wrong);
  EXPECT_EQ(cell["not_findable"], not_findable);
  EXPECT_EQ(cell["not_findable_found"], not_findable_found);
  ExpectSuccess(cell, found, findable);
  ExpectPoses(cell, poses, findable - found);
  ExpectNumber(cell["path_length_m_mean"], MeanOf(path_m), "path_length_m_mean");
  ExpectNumber(cell["wall_time_s_mean"], MeanOf(wall_s), "wall_time_s_mean");
}

// A miss counts as the budget plus one.
double Charged(const json& line) {
  return Flag(line, "found") ? Number(line, "poses") : Number(line, "max_poses") + 1;
}

// n, mean, t interval (from the printed table) and the signs of the differences.
void ExpectDifferences(const json& entry, const std::vector<double>& d) {
  SCOPED_TRACE(entry.dump());
  const int n = static_cast<int>(d.size());
  EXPECT_EQ(entry["n"], n);
  const auto count = [&](auto rule) { return std::count_if(d.begin(), d.end(), rule); };
  EXPECT_EQ(entry["proposed_fewer"], count([](double x) { return x < 0; }));
  EXPECT_EQ(entry["equal"], count([](double x) { return x == 0; }));
  EXPECT_EQ(entry["proposed_more"], count([](double x) { return x > 0; }));
  ExpectNumber(entry["mean"], MeanOf(d), "mean");
  if (n < 2) {
    EXPECT_TRUE(entry["interval95"].is_null());
    return;
  }
  ASSERT_LE(n, 30) << "the test's t table stops at 30 degrees of freedom";
  double squares = 0.0;
  for (double x : d) squares += (x - *MeanOf(d)) * (x - *MeanOf(d));
  const double se = std::sqrt(squares / (n - 1) / n);
  const double half = testing::kT975[n - 2] * se;
  // The table has three decimals.
  EXPECT_NEAR(entry["interval95"]["lower"].get<double>(), *MeanOf(d) - half, 5e-4 * se + 1e-12);
  EXPECT_NEAR(entry["interval95"]["upper"].get<double>(), *MeanOf(d) + half, 5e-4 * se + 1e-12);
}

void ExpectPaired(const json& entry, const std::vector<json>& lines) {
  std::map<int, json> proposed, other;
  for (const json& l : lines) {
    if (l["condition"] != entry["condition"]) continue;
    if (l["planner"] == "proposed") proposed[l["world"]] = l;
    if (l["planner"] == entry["planner"]) other[l["world"]] = l;
  }
  std::vector<double> all, both;
  for (const auto& [world, p] : proposed) {
    if (!other.count(world)) continue;
    const json& b = other[world];
    if (!Ran(p) || !Ran(b) || !Flag(p, "findable") || !Flag(b, "findable")) continue;
    all.push_back(Charged(p) - Charged(b));
    if (Flag(p, "found") && Flag(b, "found")) both.push_back(all.back());
  }
  EXPECT_EQ(entry["reference"], "proposed");
  ExpectDifferences(entry["findable"], all);
  ExpectDifferences(entry["both_found"], both);
}

void ExpectFig10(const json& fig10, const json& study, const std::vector<json>& lines) {
  ASSERT_EQ(fig10["rows"].size(), study["targets"].size());
  EXPECT_EQ(fig10["paper"], "chart only");
  for (const json& row : fig10["rows"]) {
    for (const json& cell : row["cells"]) {
      int ran = 0, found = 0;
      std::optional<double> most;
      for (const json& l : lines) {
        if (l["planner"] != fig10["planner"] || l["target"] != row["target"] ||
            l["condition"] != cell["condition"] || !Ran(l)) {
          continue;
        }
        ++ran;
        if (!Flag(l, "found")) continue;
        ++found;
        most = std::max(most.value_or(0.0), Number(l, "poses"));
      }
      EXPECT_EQ(cell["ran"], ran) << row["target"] << " " << cell["condition"];
      EXPECT_EQ(cell["found"], found) << row["target"] << " " << cell["condition"];
      ExpectNumber(cell["max_poses"], most, "fig10 max_poses");
    }
  }
}

// Every number of summary.json against the lines.
void ExpectSummaryOf(const json& summary, const json& study, const std::vector<json>& lines) {
  EXPECT_EQ(summary["study"], study["study"]);
  EXPECT_EQ(summary["trials"], lines.size());
  EXPECT_EQ(summary["trials_expected"], study["trials"]);
  EXPECT_EQ(summary["complete"], lines.size() == study["trials"].get<std::size_t>());
  EXPECT_EQ(summary["miss_counts_as"], "max_poses + 1");
  ASSERT_EQ(summary["cells"].size(), study["planners"].size() * study["conditions"].size());
  std::size_t i = 0;
  for (const json& planner : study["planners"]) {
    for (const json& condition : study["conditions"]) {
      const json& cell = summary["cells"][i++];
      EXPECT_EQ(cell["planner"], planner);
      EXPECT_EQ(cell["condition"], condition);
      ExpectCell(cell, LinesOf(lines, planner, condition));
    }
  }
  for (const json& entry : summary["paired"]) ExpectPaired(entry, lines);
  ExpectFig10(summary["fig10"], study, lines);
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, separator);) parts.push_back(part);
  return parts;
}

// summary.csv holds summary.json's cells, one row each, its columns named by the header.
void ExpectCsvOf(const std::string& csv, const json& summary) {
  const std::vector<std::string> rows = Split(csv, '\n');
  ASSERT_EQ(rows.size(), summary["cells"].size() + 1);
  const std::vector<std::string> header = Split(rows[0], ',');
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const json& cell = summary["cells"][r - 1];
    std::vector<std::string> fields = Split(rows[r], ',');
    fields.resize(header.size());
    for (std::size_t c = 0; c < header.size(); ++c) {
      const json& value = cell.at(header[c]);
      if (value.is_string()) {
        EXPECT_EQ(fields[c], value.get<std::string>());
      } else if (value.is_null()) {
        EXPECT_EQ(fields[c], "") << header[c];
      } else {
        const double number = value.get<double>();
        EXPECT_NEAR(std::stod(fields[c]), number, 1e-5 * (1 + std::abs(number))) << header[c];
      }
    }
  }
}

// ---- A study with outcomes chosen by hand ----

// proposed and random, 2 conditions x 2 targets x 2 runs, a budget of 5 poses.
std::vector<json> KnownLines(const json& study) {
  const Outcome miss{.found = false, .poses = 5};
  const std::vector<std::pair<Outcome, Outcome>> worlds = {
      {{.poses = 2}, {.poses = 4}},                 // clear/cup/0: d = -2
      {{.poses = 3}, miss},                         // clear/cup/1: d = 3 - 6
      {miss, {.poses = 5}},                         // clear/box/0: d = 6 - 5
      {{.findable = false, .poses = 1},             // clear/box/1: not findable, found anyway
       {.findable = false, .found = false, .poses = 5}},
      {{.poses = 2}, {.poses = 2}},                 // cluttered/cup/0: d = 0
      {Failed("no reachable start"), {.poses = 3}},  // cluttered/cup/1: left out of the pairs
      {{.poses = 4, .wrong_object = true}, {.poses = 1}},  // cluttered/box/0: d = 3
      {{.poses = 3}, {.poses = 5}},                 // cluttered/box/1: d = -2
  };
  std::vector<json> lines;
  for (int w = 0; w < 8; ++w) {
    lines.push_back(TrialLine(study, w / 4, (w / 2) % 2, w % 2, 0, worlds[w].first));
    lines.push_back(TrialLine(study, w / 4, (w / 2) % 2, w % 2, 1, worlds[w].second));
  }
  // trials.jsonl is in finishing order, not trial order.
  std::reverse(lines.begin(), lines.end());
  return lines;
}

json KnownStudy() {
  return StudyJson("known", {"proposed", "random"}, {"clear", "cluttered"}, {"cup", "box"}, 2, 5);
}

TEST_F(StudyReportTest, KnownOutcomesGiveTheHandCountedCells) {
  WriteStudy(KnownStudy(), KnownLines(KnownStudy()));
  const ReportFiles files = Report();
  ASSERT_EQ(files.written.size(), 3u);
  for (const std::string& path : files.written) EXPECT_TRUE(fs::is_regular_file(path)) << path;
  const json summary = Summary();
  const json& proposed_clear = summary["cells"][0];
  EXPECT_EQ(proposed_clear["findable"], 3);
  EXPECT_EQ(proposed_clear["found_findable"], 2);
  EXPECT_EQ(proposed_clear["not_findable_found"], 1);
  EXPECT_DOUBLE_EQ(proposed_clear["poses_mean"].get<double>(), 2.5);
  const json& proposed_cluttered = summary["cells"][1];
  EXPECT_EQ(proposed_cluttered["errors"], 1);
  EXPECT_EQ(proposed_cluttered["wrong_object"], 1);
  EXPECT_EQ(proposed_cluttered["poses_max"], 4);
  EXPECT_DOUBLE_EQ(summary["cells"][3]["poses_median"].get<double>(), 2.5);
  EXPECT_TRUE(summary["complete"].get<bool>());
}

TEST_F(StudyReportTest, KnownOutcomesGiveTheHandCountedPairs) {
  WriteStudy(KnownStudy(), KnownLines(KnownStudy()));
  Report();
  const json paired = Summary()["paired"];
  ASSERT_EQ(paired.size(), 2u);
  EXPECT_EQ(paired[0]["planner"], "random");
  EXPECT_EQ(paired[0]["condition"], "clear");
  EXPECT_EQ(paired[0]["findable"]["n"], 3);
  EXPECT_DOUBLE_EQ(paired[0]["findable"]["mean"].get<double>(), -4.0 / 3.0);
  EXPECT_EQ(paired[0]["findable"]["proposed_fewer"], 2);
  EXPECT_EQ(paired[0]["findable"]["proposed_more"], 1);
  EXPECT_EQ(paired[0]["both_found"]["n"], 1);
  EXPECT_TRUE(paired[0]["both_found"]["interval95"].is_null());
  EXPECT_EQ(paired[1]["findable"]["n"], 3);
  EXPECT_EQ(paired[1]["findable"]["equal"], 1);
  EXPECT_DOUBLE_EQ(paired[1]["findable"]["mean"].get<double>(), 1.0 / 3.0);
}

TEST_F(StudyReportTest, KnownOutcomesRecomputeFromTheLines) {
  const std::vector<json> lines = KnownLines(KnownStudy());
  WriteStudy(KnownStudy(), lines);
  Report();
  ExpectSummaryOf(Summary(), KnownStudy(), lines);
  ExpectCsvOf(Text("summary.csv"), Summary());
}

TEST_F(StudyReportTest, Fig10TableHasTheMostPosesAndSaysThePaperIsAChart) {
  WriteStudy(KnownStudy(), KnownLines(KnownStudy()));
  Report();
  const std::vector<std::string> md = Split(Text("fig10.md"), '\n');
  const auto row = [&](const std::string& target) {
    const std::string start = "| " + target + " |";
    const auto it = std::find_if(md.begin(), md.end(),
                                 [&](const std::string& l) { return l.rfind(start, 0) == 0; });
    return it == md.end() ? "no row for " + target : *it;
  };
  EXPECT_NE(std::find(md.begin(), md.end(), "| target | clear | cluttered | paper |"), md.end());
  EXPECT_EQ(row("cup"), "| cup | 3 (2/2 found) | 2 (1/1 found) | chart only |");
  EXPECT_EQ(row("box"), "| box | 1 (1/2 found) | 4 (2/2 found) | chart only |");
  EXPECT_NE(Text("fig10.md").find("16 of 16 trials"), std::string::npos);
}

TEST_F(StudyReportTest, WithoutProposedThereAreNoPairsAndFig10ShowsTheFirstPlanner) {
  const json study = StudyJson("baselines", {"random", "coverage"}, {"clear"}, {"cup"}, 1, 4);
  const std::vector<json> lines = {TrialLine(study, 0, 0, 0, 0, {.poses = 2}),
                                   TrialLine(study, 0, 0, 0, 1, {.found = false, .poses = 4})};
  WriteStudy(study, lines);
  Report();
  const json summary = Summary();
  EXPECT_TRUE(summary["paired"].empty());
  EXPECT_EQ(summary["fig10"]["planner"], "random");
  ExpectSummaryOf(summary, study, lines);
}

// ---- A randomized study, part of it run ----

std::vector<json> RandomLines(const json& study, std::mt19937* rng) {
  const int max_poses = study["max_poses"].get<int>();
  const int runs = study["trials_per_cell"].get<int>();
  std::bernoulli_distribution present(0.9), failed(0.05), findable(0.8), hit(0.7), lucky(0.2),
      wrong(0.1), disagree(0.05);
  std::uniform_int_distribution<int> poses(1, max_poses);
  std::uniform_real_distribution<double> path_m(0.0, 6.0), wall_s(0.2, 3.0);
  std::vector<json> lines;
  for (int c = 0; c < static_cast<int>(study["conditions"].size()); ++c) {
    for (int t = 0; t < static_cast<int>(study["targets"].size()); ++t) {
      for (int run = 0; run < runs; ++run) {
        const bool world_findable = findable(*rng);
        for (int p = 0; p < static_cast<int>(study["planners"].size()); ++p) {
          if (!present(*rng)) continue;
          // Findability is the world's; a rare disagreement exercises "both findable".
          Outcome o{.findable = world_findable != disagree(*rng), .path_length_m = path_m(*rng),
                    .wall_time_s = wall_s(*rng)};
          o.found = o.findable ? hit(*rng) : lucky(*rng);
          o.poses = o.found ? poses(*rng) : max_poses;
          o.wrong_object = o.found && wrong(*rng);
          lines.push_back(TrialLine(study, c, t, run, p, failed(*rng) ? Failed("crashed") : o));
        }
      }
    }
  }
  std::shuffle(lines.begin(), lines.end(), *rng);
  return lines;
}

TEST_F(StudyReportTest, RandomizedPartialStudyRecomputesFromTheLines) {
  const json study = StudyJson("random", {"proposed", "random", "coverage"},
                               {"light", "heavy", "dark"}, {"cup", "bottle", "box"}, 6, 8);
  std::mt19937 rng(20240613);
  std::vector<json> lines = RandomLines(study, &rng);
  // A last line cut short by a kill is not counted.
  const json cut = lines.back();
  lines.pop_back();
  WriteStudy(study, lines, cut.dump().substr(0, 40));
  Report();
  const json summary = Summary();
  EXPECT_TRUE(summary["partial_last_line"].get<bool>());
  EXPECT_FALSE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["paired"].size(), 6u);
  ExpectSummaryOf(summary, study, lines);
  ExpectCsvOf(Text("summary.csv"), summary);
}

// ---- Bad study directories ----

TEST_F(StudyReportTest, MissingFilesNameTheFile) {
  EXPECT_NE(ReportError().find("study.json: missing"), std::string::npos) << ReportError();
  std::ofstream(dir_ / "study.json") << KnownStudy().dump();
  EXPECT_NE(ReportError().find("trials.jsonl: missing"), std::string::npos) << ReportError();
  const std::string no_dir = (dir_ / "nowhere").string();
  try {
    WriteStudyReport(no_dir, {.plots = false});
    ADD_FAILURE() << "no error for " << no_dir;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(no_dir), std::string::npos) << e.what();
  }
}

TEST_F(StudyReportTest, CorruptLineNamesItsLineNumber) {
  const std::vector<json> lines = KnownLines(KnownStudy());
  WriteStudy(KnownStudy(), {});
  WriteTrialsText(lines[0].dump() + "\n" + lines[1].dump() + "\n{\"study\": \"known\", tri\n");
  const std::string error = ReportError();
  EXPECT_NE(error.find("trials.jsonl:3: not valid JSON"), std::string::npos) << error;
}

TEST_F(StudyReportTest, DuplicateTrialIndexNamesBothLines) {
  const std::vector<json> lines = KnownLines(KnownStudy());
  WriteStudy(KnownStudy(), {lines[0], lines[1], lines[2], lines[1]});
  const std::string error = ReportError();
  EXPECT_NE(error.find("trials.jsonl:4: trial " + lines[1]["trial"].dump() +
                       " appears again (first at line 2)"),
            std::string::npos)
      << error;
}

TEST_F(StudyReportTest, MissingOrWronglyTypedKeyNamesLineAndKey) {
  std::vector<json> lines = KnownLines(KnownStudy());
  lines[1].erase("poses");
  WriteStudy(KnownStudy(), lines);
  EXPECT_NE(ReportError().find("trials.jsonl:2: key \"poses\" is missing"), std::string::npos)
      << ReportError();
  lines = KnownLines(KnownStudy());
  lines[2]["found"] = "yes";
  WriteStudy(KnownStudy(), lines);
  EXPECT_NE(ReportError().find("trials.jsonl:3: key \"found\": must be true or false"),
            std::string::npos)
      << ReportError();
  lines = KnownLines(KnownStudy());
  lines[0]["poses"] = 2.5;
  WriteStudy(KnownStudy(), lines);
  EXPECT_NE(ReportError().find("trials.jsonl:1: key \"poses\": must be an integer"),
            std::string::npos)
      << ReportError();
}

TEST_F(StudyReportTest, LineThatDisagreesWithTheStudyNamesTheKey) {
  std::vector<json> lines = KnownLines(KnownStudy());
  lines[0]["planner"] = "greedy";
  WriteStudy(KnownStudy(), lines);
  EXPECT_NE(ReportError().find("trials.jsonl:1: key \"planner\": \"greedy\" is not one of the "
                               "study's (proposed, random)"),
            std::string::npos)
      << ReportError();
  lines = KnownLines(KnownStudy());
  lines[0]["trial"] = lines[0]["trial"].get<int>() + 2;
  WriteStudy(KnownStudy(), lines);
  EXPECT_NE(ReportError().find("trials.jsonl:1: key \"trial\""), std::string::npos)
      << ReportError();
}

TEST_F(StudyReportTest, StudyJsonWithCountsThatDoNotAddUpNamesTheKey) {
  json study = KnownStudy();
  study["trials"] = 15;
  WriteStudy(study, {});
  const std::string error = ReportError();
  EXPECT_NE(error.find("study.json: key \"trials\": 15 differs from worlds x planners = 16"),
            std::string::npos)
      << error;
}

TEST_F(StudyReportTest, EmptyTrialsFileGivesEmptyCells) {
  WriteStudy(KnownStudy(), {});
  Report();
  const json summary = Summary();
  EXPECT_EQ(summary["trials"], 0);
  ExpectSummaryOf(summary, KnownStudy(), {});
}

// ---- The plots ----

bool PythonHasMatplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST_F(StudyReportTest, PlotsAreValidPngsAndTheSameEachTime) {
  if (!PythonHasMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib";
  std::mt19937 rng(5);
  const json study = StudyJson("plots", {"proposed", "random"}, {"light", "heavy"},
                               {"cup", "bottle", "box"}, 4, 6);
  WriteStudy(study, RandomLines(study, &rng));
  const ReportFiles files = Report(true);
  ASSERT_EQ(files.written.size(), 6u);
  std::vector<std::string> first;
  for (const char* name : {"fig10.png", "poses.png", "success.png"}) {
    const std::string path = (dir_ / "plots" / name).string();
    EXPECT_NE(std::find(files.written.begin(), files.written.end(), path), files.written.end());
    const cv::Mat image = cv::imread(path);
    EXPECT_EQ(image.cols, 900) << path;
    EXPECT_EQ(image.rows, 450) << path;
    first.push_back(FileBytes(path));
  }
  Report(true);
  EXPECT_EQ(FileBytes((dir_ / "plots" / "fig10.png").string()), first[0]);
  EXPECT_EQ(FileBytes((dir_ / "plots" / "poses.png").string()), first[1]);
  EXPECT_EQ(FileBytes((dir_ / "plots" / "success.png").string()), first[2]);
}

TEST_F(StudyReportTest, PlotsOfAStudyWithNothingFoundYet) {
  if (!PythonHasMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib";
  const json study = StudyJson("early", {"proposed", "random"}, {"light"}, {"cup", "box"}, 2, 4);
  WriteStudy(study, {TrialLine(study, 0, 0, 0, 0, {.found = false, .poses = 4}),
                     TrialLine(study, 0, 1, 0, 1, Failed("crashed"))});
  Report(true);
  for (const char* name : {"fig10.png", "poses.png", "success.png"}) {
    EXPECT_FALSE(cv::imread((dir_ / "plots" / name).string()).empty()) << name;
  }
}

TEST_F(StudyReportTest, PlotScriptNamesABadSummaryAndTheReportQuotesIt) {
  if (!PythonHasMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib";
  std::ofstream(dir_ / "summary.json") << "{\"cells\": [";
  const std::string command = DefaultPlotScript() + " " + (dir_ / "summary.json").string() + " " +
                              (dir_ / "out").string() + " 2> " + (dir_ / "err.txt").string();
  EXPECT_NE(std::system(command.c_str()), 0);
  EXPECT_NE(Text("err.txt").find((dir_ / "summary.json").string() + ": not valid JSON"),
            std::string::npos)
      << Text("err.txt");
  // A plot script that fails: the report says so with its last line, the summaries stay.
  std::ofstream(dir_ / "failing") << "#!/bin/sh\necho 'plot-study: no luck' >&2\nexit 1\n";
  fs::permissions(dir_ / "failing", fs::perms::owner_all);
  WriteStudy(KnownStudy(), KnownLines(KnownStudy()));
  const std::string error =
      ReportError({.plots = true, .plot_script = (dir_ / "failing").string()});
  EXPECT_NE(error.find("failed (plot-study: no luck)"), std::string::npos) << error;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "plots"));
}

}  // namespace
}  // namespace cogrec::study
