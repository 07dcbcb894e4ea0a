#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cogrec::recognition {

// Object-level scoring of a segmentation against per-pixel ground truth: an object is found when
// one segment covers it with intersection-over-union >= min_iou; a segment that covers no object
// so is extra. Used on real scenes (mOSD labels) and on rendered frames (instance labels).
struct SegmentationScore {
  int objects = 0;   // ground-truth objects with at least min_object_pixels pixels
  int found = 0;     // of those, covered by a segment at IoU >= min_iou
  int segments = 0;  // segments scored
  int matched_segments = 0;  // segments that cover some counted object at IoU >= min_iou
  int extra = 0;     // segments that cover no object (counted or not) at IoU >= min_iou
  // Objects of which one segment holds >= 25 % of the pixels while >= 25 % of that segment is
  // another object's: the "glued" failure, counted once an object.
  int glued = 0;
  // Per glued object, (its id, the id of the other object its segment holds most of), by id;
  // for one scene only (operator+= leaves it out, as the ids are the scene's).
  std::vector<std::pair<int, int>> glued_pairs;

  double Recall() const { return objects > 0 ? static_cast<double>(found) / objects : 1.0; }
  double Precision() const {
    return segments > 0 ? static_cast<double>(matched_segments) / segments : 1.0;
  }
  SegmentationScore& operator+=(const SegmentationScore& other);
};

struct SegmentationScoreParams {
  double min_iou = 0.5;
  // Objects with fewer visible pixels than this are not counted (a sliver at the image edge or
  // behind an occluder is not something a segmentation should be asked to find); a segment that
  // matches one is neither found nor extra [px].
  int min_object_pixels = 1;

  bool IsValid(std::string* error) const;
};

// object_of_pixel: per pixel (row-major) the ground-truth object id, 0 = none (no reading, the
// table, the background); segments: each segment's pixel indices. Throws InputError for invalid
// params or a pixel index outside object_of_pixel.
SegmentationScore ScoreSegmentation(const std::vector<int>& object_of_pixel,
                                    const std::vector<std::vector<int>>& segments,
                                    const SegmentationScoreParams& params = {});

}  // namespace cogrec::recognition
