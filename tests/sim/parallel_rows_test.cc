// ParallelRows: every row once, and a body's exception reaches the caller after every band ended
// (it used to end the process from a worker thread).
#include "sim/parallel_rows.h"

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cogrec::sim {
namespace {

constexpr int kRows = 480;
constexpr int kMaxThreads = 4;

TEST(ParallelRowsTest, CoversEveryRowOnce) {
  std::vector<std::atomic<int>> visits(kRows);
  ParallelRows(kRows, kMaxThreads, [&](int, int begin, int end) {
    for (int row = begin; row < end; ++row) ++visits[row];
  });
  for (int row = 0; row < kRows; ++row) EXPECT_EQ(visits[row], 1) << "row " << row;
}

TEST(ParallelRowsTest, AWorkerBandsExceptionReachesTheCallerAfterTheOtherBandsEnd) {
  const int bands = RowBandCount(kRows, kMaxThreads);
  const int thrower = bands - 1;  // a worker thread whenever there are two bands or more
  std::atomic<int> finished{0};
  try {
    ParallelRows(kRows, kMaxThreads, [&](int band, int, int) {
      if (band == thrower) throw std::runtime_error("band " + std::to_string(band) + " failed");
      ++finished;
    });
    FAIL() << "no exception reached the caller";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "band " + std::to_string(thrower) + " failed");
  }
  EXPECT_EQ(finished, bands - 1);
}

TEST(ParallelRowsTest, TheLowestThrowingBandWins) {
  try {
    ParallelRows(kRows, kMaxThreads, [&](int band, int, int) {
      throw std::runtime_error("band " + std::to_string(band));
    });
    FAIL() << "no exception reached the caller";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "band 0");
  }
}

}  // namespace
}  // namespace cogrec::sim
