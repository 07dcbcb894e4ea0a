#pragma once

#include <algorithm>
#include <thread>
#include <vector>

namespace cogrec::sim {

// Runs body(row_begin, row_end) over [0, rows) split into one contiguous band per hardware
// thread. Plain threads, started per call, so no worker spins between frames and steals the
// cores from the GL rasteriser. The split is fixed, so results never depend on scheduling.
template <typename Body>
void ParallelRows(int rows, const Body& body) {
  const int threads =
      std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, std::max(rows, 1));
  if (threads == 1) {
    body(0, rows);
    return;
  }
  std::vector<std::thread> workers;
  workers.reserve(threads - 1);
  const int band = (rows + threads - 1) / threads;
  for (int t = 1; t < threads; ++t) {
    const int begin = std::min(rows, t * band);
    const int end = std::min(rows, begin + band);
    workers.emplace_back([&body, begin, end] { body(begin, end); });
  }
  body(0, std::min(rows, band));
  for (auto& worker : workers) worker.join();
}

}  // namespace cogrec::sim
