#include "study/report_summary.h"

#include <algorithm>
#include <map>

#include "core/input_error.h"

namespace cogrec::study {
namespace {

bool HasProposed(const StudyInfo& study) {
  return std::find(study.planners.begin(), study.planners.end(), kProposedPlanner) !=
         study.planners.end();
}

// The pose counts of the found findable trials, and the averages over the trials that ran.
void SummarizePoses(const std::vector<const TrialRecord*>& ran, CellSummary* cell) {
  std::vector<double> poses, path_m, wall_s;
  for (const TrialRecord* r : ran) {
    path_m.push_back(r->path_length_m);
    wall_s.push_back(r->wall_time_s);
    if (r->findable && r->found) cell->found_poses.push_back(r->poses);
  }
  std::sort(cell->found_poses.begin(), cell->found_poses.end());
  poses.assign(cell->found_poses.begin(), cell->found_poses.end());
  cell->poses_mean = Mean(poses);
  cell->poses_median = Median(poses);
  if (!cell->found_poses.empty()) cell->poses_max = cell->found_poses.back();
  cell->path_length_m_mean = Mean(path_m);
  cell->wall_time_s_mean = Mean(wall_s);
}

CellSummary SummarizeCell(const std::string& planner, const std::string& condition,
                          const std::vector<TrialRecord>& trials) {
  CellSummary cell;
  cell.planner = planner;
  cell.condition = condition;
  std::vector<const TrialRecord*> ran;
  for (const TrialRecord& r : trials) {
    if (r.planner != planner || r.condition != condition) continue;
    ++cell.trials;
    if (!r.Ran()) {
      ++cell.errors;
      continue;
    }
    ran.push_back(&r);
    cell.wrong_object += r.wrong_object;
    if (r.findable) {
      ++cell.findable;
      cell.found_findable += r.found;
    } else {
      ++cell.not_findable;
      cell.not_findable_found += r.found;
    }
  }
  cell.misses = cell.findable - cell.found_findable;
  if (cell.findable > 0) {
    cell.success_rate = static_cast<double>(cell.found_findable) / cell.findable;
  }
  cell.success_wilson95 = WilsonInterval95(cell.found_findable, cell.findable);
  SummarizePoses(ran, &cell);
  return cell;
}

// The poses a trial is charged in the paired comparison: a miss counts as the budget plus one.
int ChargedPoses(const TrialRecord& r) { return r.found ? r.poses : r.max_poses + 1; }

PairedDifference SummarizeDifferences(const std::vector<double>& differences) {
  PairedDifference paired;
  paired.difference = EstimateMean(differences);
  for (double d : differences) {
    if (d < 0) ++paired.proposed_fewer;
    if (d == 0) ++paired.equal;
    if (d > 0) ++paired.proposed_more;
  }
  return paired;
}

// Each world's trial, by planner.
using TrialsOfWorld = std::map<int, std::map<std::string, const TrialRecord*>>;

PairedComparison ComparePlanners(const std::string& planner, const std::string& condition,
                                 const TrialsOfWorld& worlds) {
  std::vector<double> findable, both_found;
  for (const auto& [world, by_planner] : worlds) {
    const auto proposed = by_planner.find(kProposedPlanner);
    const auto other = by_planner.find(planner);
    if (proposed == by_planner.end() || other == by_planner.end()) continue;
    const TrialRecord& p = *proposed->second;
    const TrialRecord& b = *other->second;
    if (p.condition != condition || !p.Ran() || !b.Ran() || !p.findable || !b.findable) continue;
    const double d = ChargedPoses(p) - ChargedPoses(b);
    findable.push_back(d);
    if (p.found && b.found) both_found.push_back(d);
  }
  PairedComparison comparison;
  comparison.planner = planner;
  comparison.condition = condition;
  comparison.findable = SummarizeDifferences(findable);
  comparison.both_found = SummarizeDifferences(both_found);
  return comparison;
}

std::vector<PairedComparison> ComparePairs(const StudyInfo& study,
                                           const std::vector<TrialRecord>& trials) {
  std::vector<PairedComparison> paired;
  if (!HasProposed(study)) return paired;
  TrialsOfWorld worlds;
  for (const TrialRecord& r : trials) worlds[r.world][r.planner] = &r;
  for (const std::string& planner : study.planners) {
    if (planner == kProposedPlanner) continue;
    for (const std::string& condition : study.conditions) {
      paired.push_back(ComparePlanners(planner, condition, worlds));
    }
  }
  return paired;
}

// The position of `name` in `names`, which must hold it.
std::size_t IndexIn(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  COGREC_CHECK(it != names.end(), "SummarizeStudy: a trial's name is not the study's: " + name);
  return it - names.begin();
}

Fig10Table TabulateFig10(const StudyInfo& study, const std::vector<TrialRecord>& trials) {
  Fig10Table table;
  table.targets = study.targets;
  table.conditions = study.conditions;
  table.planner = HasProposed(study) ? kProposedPlanner : study.planners.front();
  table.cells.assign(study.targets.size(), std::vector<Fig10Cell>(study.conditions.size()));
  for (const TrialRecord& r : trials) {
    if (r.planner != table.planner || !r.Ran()) continue;
    Fig10Cell& cell =
        table.cells[IndexIn(study.targets, r.target)][IndexIn(study.conditions, r.condition)];
    ++cell.ran;
    if (!r.found) continue;
    ++cell.found;
    cell.max_poses = std::max(cell.max_poses.value_or(r.poses), r.poses);
  }
  return table;
}

}  // namespace

StudySummary SummarizeStudy(const StudyInfo& study, const std::vector<TrialRecord>& trials) {
  StudySummary summary;
  for (const std::string& planner : study.planners) {
    for (const std::string& condition : study.conditions) {
      summary.cells.push_back(SummarizeCell(planner, condition, trials));
    }
  }
  summary.paired = ComparePairs(study, trials);
  summary.fig10 = TabulateFig10(study, trials);
  return summary;
}

}  // namespace cogrec::study
