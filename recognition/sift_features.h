#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "recognition/cloud_io.h"
#include "recognition/segmentation.h"

namespace cogrec::recognition {

// SIFT keypoints and descriptors inside an object's image mask (paper Table 1), by OpenCV's
// cv::SIFT on the grey image of the cloud's colours.
struct SiftParams {
  // Keep at most this many keypoints, strongest first; 0 keeps all.
  int max_features = 0;
  int octave_layers = 3;
  double contrast_threshold = 0.04;
  double edge_threshold = 10.0;
  double sigma = 1.6;

  bool IsValid(std::string* error) const;
};

using SiftDescriptors = Eigen::Matrix<float, Eigen::Dynamic, 128, Eigen::RowMajor>;

struct SiftFeatures {
  // Keypoint image positions (column, row) [px], one per descriptor row.
  std::vector<Eigen::Vector2f> keypoints_uv;
  SiftDescriptors descriptors;

  int count() const { return static_cast<int>(keypoints_uv.size()); }
};

// Keypoints are detected only at the given pixels (row-major indices into the cloud's image);
// descriptors see the image around them. Throws InputError when params are invalid, the cloud
// has no colour image of width * height pixels, or a pixel index lies outside it. No pixels, or
// no texture, give no keypoints.
SiftFeatures ComputeSiftFeatures(const OrganizedCloud& cloud, std::span<const int> pixels,
                                 const SiftParams& params = {});

inline SiftFeatures ComputeSiftFeatures(const OrganizedCloud& cloud, const ObjectSegment& segment,
                                        const SiftParams& params = {}) {
  return ComputeSiftFeatures(cloud, segment.pixels, params);
}

}  // namespace cogrec::recognition
