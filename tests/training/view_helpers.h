#pragma once

// Helpers shared by the tests of rendered views: one clutter view alone, and the segments of a
// recognition result that hold an object's labelled pixels.
#include <cstdint>
#include <map>
#include <vector>

#include "recognition/recognizer.h"
#include "training/clutter_views.h"

namespace cogrec::training::testing {

// View `view` of `seed` alone, drawn with arrangement `arrangement`.
inline ClutterViewParams OneView(unsigned seed, int view, ClutterArrangement arrangement) {
  ClutterViewParams params;
  params.seed = seed;
  params.first_view = view;
  params.views = 1;
  params.arrangements = {arrangement};
  return params;
}

// Segments (by id) of `result` holding at least `min_pixels` pixels of `label`.
inline std::vector<int> SegmentsOn(const recognition::RecognitionResult& result,
                                   const std::vector<std::uint16_t>& labels, std::uint16_t label,
                                   int min_pixels) {
  std::map<int, int> count;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == label && result.segments_image[i] != 0) ++count[result.segments_image[i]];
  }
  std::vector<int> ids;
  for (const auto& [id, n] : count) {
    if (n >= min_pixels) ids.push_back(id);
  }
  return ids;
}

}  // namespace cogrec::training::testing
