#pragma once

// A study directory's trials as the tests compare them.

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace cogrec::testing {

// The trials of DIR/trials.jsonl by trial index, each without its timings (the only values that
// differ from run to run); every line must be whole and every trial appear once.
inline std::map<int, std::string> TrialsWithoutTimings(const std::filesystem::path& dir) {
  std::ifstream in(dir / "trials.jsonl");
  std::map<int, std::string> trials;
  for (std::string line; std::getline(in, line);) {
    nlohmann::json trial = nlohmann::json::parse(line);
    for (const char* timing :
         {"wall_time_s", "world_time_s", "capture_s", "recognition_s", "planning_s"}) {
      trial.erase(timing);
    }
    const int index = trial["trial"].get<int>();
    EXPECT_EQ(trials.count(index), 0u) << "trial " << index << " appears twice in " << dir;
    trials[index] = trial.dump();
  }
  return trials;
}

}  // namespace cogrec::testing
