#include "recognition/segmentation_score.h"

#include <map>
#include <set>

#include "core/input_error.h"

namespace cogrec::recognition {

SegmentationScore& SegmentationScore::operator+=(const SegmentationScore& other) {
  objects += other.objects;
  found += other.found;
  segments += other.segments;
  matched_segments += other.matched_segments;
  extra += other.extra;
  glued += other.glued;
  return *this;
}

bool SegmentationScoreParams::IsValid(std::string* error) const {
  if (!(min_iou > 0.0 && min_iou <= 1.0)) {
    if (error != nullptr) *error = "min_iou: must be in (0, 1]";
    return false;
  }
  if (min_object_pixels < 1) {
    if (error != nullptr) *error = "min_object_pixels: must be at least 1";
    return false;
  }
  return true;
}

SegmentationScore ScoreSegmentation(const std::vector<int>& object_of_pixel,
                                    const std::vector<std::vector<int>>& segments,
                                    const SegmentationScoreParams& params) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("SegmentationScoreParams: " + error);
  std::map<int, int> object_size;
  for (int object : object_of_pixel) {
    if (object > 0) ++object_size[object];
  }
  auto counted = [&](int object) { return object_size.at(object) >= params.min_object_pixels; };
  SegmentationScore score;
  for (const auto& [object, size] : object_size) score.objects += counted(object);
  score.segments = static_cast<int>(segments.size());
  std::set<int> found;
  std::map<int, std::pair<int, int>> glued;  // object -> (other, its pixels in the segment)
  const int n = static_cast<int>(object_of_pixel.size());
  for (const std::vector<int>& segment : segments) {
    std::map<int, int> common;
    for (int i : segment) {
      if (i < 0 || i >= n) throw InputError("ScoreSegmentation: a segment pixel is outside the image");
      if (object_of_pixel[i] > 0) ++common[object_of_pixel[i]];
    }
    bool matched = false, matched_counted = false;
    for (const auto& [object, k] : common) {
      const double iou =
          static_cast<double>(k) / (object_size[object] + static_cast<double>(segment.size()) - k);
      if (iou >= params.min_iou) {
        matched = true;
        if (counted(object)) found.insert(object), matched_counted = true;
      }
      // Glued: the segment holds a good part of this object and a good part of it is another's.
      if (counted(object) && 4 * k >= object_size[object]) {
        for (const auto& [other, m] : common) {
          if (other == object || 4 * m < static_cast<int>(segment.size())) continue;
          auto [it, added] = glued.emplace(object, std::pair(other, m));
          if (!added && m > it->second.second) it->second = {other, m};
        }
      }
    }
    score.matched_segments += matched_counted;
    score.extra += !matched;
  }
  score.found = static_cast<int>(found.size());
  score.glued = static_cast<int>(glued.size());
  for (const auto& [object, other] : glued) score.glued_pairs.emplace_back(object, other.first);
  return score;
}

}  // namespace cogrec::recognition
