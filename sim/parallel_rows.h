#pragma once

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace cogrec::sim {

// How many row bands ParallelRows uses: one per hardware thread, at most max_threads when that
// is positive, never more than there are rows.
inline int RowBandCount(int rows, int max_threads) {
  int threads = std::max(static_cast<int>(std::thread::hardware_concurrency()), 1);
  if (max_threads > 0) threads = std::min(threads, max_threads);
  return std::clamp(threads, 1, std::max(rows, 1));
}

// Runs body(band, row_begin, row_end) over [0, rows) split into RowBandCount(rows, max_threads)
// contiguous bands, band 0 on the calling thread. Plain threads, started per call, so no worker
// spins between frames and steals the cores from the GL rasteriser. The split is fixed, so
// results never depend on scheduling. When bodies throw, every band still ends and the
// exception of the lowest band that threw reaches the caller.
template <typename Body>
void ParallelRows(int rows, int max_threads, const Body& body) {
  const int bands = RowBandCount(rows, max_threads);
  if (bands == 1) {
    body(0, 0, rows);
    return;
  }
  std::vector<std::exception_ptr> errors(bands);
  std::vector<std::thread> workers;
  workers.reserve(bands - 1);
  const int band_rows = (rows + bands - 1) / bands;
  for (int band = 1; band < bands; ++band) {
    const int begin = std::min(rows, band * band_rows);
    const int end = std::min(rows, begin + band_rows);
    workers.emplace_back([&body, &errors, band, begin, end] {
      try {
        body(band, begin, end);
      } catch (...) {
        errors[band] = std::current_exception();
      }
    });
  }
  try {
    body(0, 0, std::min(rows, band_rows));
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& worker : workers) worker.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

}  // namespace cogrec::sim
