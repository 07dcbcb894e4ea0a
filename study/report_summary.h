#pragma once

#include <optional>
#include <string>
#include <vector>

#include "study/report_input.h"
#include "study/statistics.h"

namespace cogrec::study {

// The planner every other planner is compared with, when the study has it.
inline constexpr char kProposedPlanner[] = "proposed";

// One planner under one condition, over all targets and runs present.
struct CellSummary {
  std::string planner;
  std::string condition;
  int trials = 0;  // present in trials.jsonl
  int errors = 0;  // could not run
  // Of the trials that ran: the target could be seen well enough from some reachable pose.
  int findable = 0;
  int found_findable = 0;
  std::optional<double> success_rate;  // found_findable / findable; none when findable = 0
  std::optional<Interval> success_wilson95;
  int wrong_object = 0;  // ran and confirmed the wrong object, findable or not
  int not_findable = 0;  // ran, and the target could not be seen from any reachable pose
  int not_findable_found = 0;
  // Over the found findable trials; none when there are none.
  std::optional<double> poses_mean;
  std::optional<double> poses_median;
  std::optional<int> poses_max;
  std::vector<int> found_poses;  // the poses of each found findable trial, ascending
  int misses = 0;                // findable trials that ran and did not find the target
  // Over the trials that ran; none when none did.
  std::optional<double> path_length_m_mean;
  std::optional<double> wall_time_s_mean;
};

// Paired poses(proposed) - poses(planner) over worlds; a miss counts as max_poses + 1 poses.
struct PairedDifference {
  MeanEstimate difference;
  int proposed_fewer = 0;  // worlds where the difference is negative
  int equal = 0;
  int proposed_more = 0;
};

struct PairedComparison {
  std::string planner;  // compared with kProposedPlanner
  std::string condition;
  // Worlds where both trials are present, ran and are findable.
  PairedDifference findable;
  // Of those, the worlds where both found the target.
  PairedDifference both_found;
};

// The paper's Fig. 10: per target and condition the maximum poses one planner took to find it.
struct Fig10Cell {
  int ran = 0;    // trials of the planner that ran
  int found = 0;  // of those, found the target
  std::optional<int> max_poses;  // over the found trials
};

struct Fig10Table {
  std::string planner;  // kProposedPlanner, or the study's first planner without it
  std::vector<std::string> targets;
  std::vector<std::string> conditions;
  std::vector<std::vector<Fig10Cell>> cells;  // [target][condition]
};

struct StudySummary {
  std::vector<CellSummary> cells;  // planners in study order, then conditions in study order
  std::vector<PairedComparison> paired;  // empty without kProposedPlanner
  Fig10Table fig10;
};

// `trials` may be any part of the study's trials (a running or killed study).
StudySummary SummarizeStudy(const StudyInfo& study, const std::vector<TrialRecord>& trials);

}  // namespace cogrec::study
