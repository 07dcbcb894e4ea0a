#include "recognition/sift_features.h"

#include <algorithm>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/input_error.h"

namespace cogrec::recognition {

bool SiftParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (max_features < 0) return fail("max_features: must be at least 0");
  if (octave_layers < 1) return fail("octave_layers: must be at least 1");
  if (!(contrast_threshold > 0.0)) return fail("contrast_threshold: must be positive");
  if (!(edge_threshold > 0.0)) return fail("edge_threshold: must be positive");
  if (!(sigma > 0.0)) return fail("sigma: must be positive");
  return true;
}

SiftFeatures ComputeSiftFeatures(const OrganizedCloud& cloud, std::span<const int> pixels,
                                 const SiftParams& params) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("SiftParams: " + error);
  if (cloud.width <= 0 || cloud.height <= 0 ||
      cloud.rgb.size() != 3 * static_cast<std::size_t>(cloud.size())) {
    throw InputError("ComputeSiftFeatures: the cloud has no " + std::to_string(cloud.width) +
                     " x " + std::to_string(cloud.height) + " colour image");
  }
  SiftFeatures result;
  if (pixels.empty()) return result;

  // SIFT runs on the segment's bounding box plus a margin for the descriptors' support, not on
  // the whole image: its scale pyramid costs in proportion to the area.
  int u_min = cloud.width, u_max = -1, v_min = cloud.height, v_max = -1;
  for (int i : pixels) {
    if (i < 0 || i >= cloud.size()) {
      throw InputError("ComputeSiftFeatures: pixel " + std::to_string(i) + " outside the image");
    }
    u_min = std::min(u_min, i % cloud.width);
    u_max = std::max(u_max, i % cloud.width);
    v_min = std::min(v_min, i / cloud.width);
    v_max = std::max(v_max, i / cloud.width);
  }
  constexpr int kMarginPx = 16;
  const cv::Rect roi(cv::Point(std::max(u_min - kMarginPx, 0), std::max(v_min - kMarginPx, 0)),
                     cv::Point(std::min(u_max + kMarginPx + 1, cloud.width),
                               std::min(v_max + kMarginPx + 1, cloud.height)));
  cv::Mat mask = cv::Mat::zeros(roi.height, roi.width, CV_8U);
  for (int i : pixels) mask.at<std::uint8_t>(i / cloud.width - roi.y, i % cloud.width - roi.x) = 255;
  // cv::Mat does not write through a const pointer; the colour image is only read.
  const cv::Mat rgb(cloud.height, cloud.width, CV_8UC3,
                    const_cast<std::uint8_t*>(cloud.rgb.data()));
  cv::Mat grey;
  cv::cvtColor(rgb(roi), grey, cv::COLOR_RGB2GRAY);
  cv::Ptr<cv::SIFT> sift =
      cv::SIFT::create(params.max_features, params.octave_layers, params.contrast_threshold,
                       params.edge_threshold, params.sigma);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  sift->detectAndCompute(grey, mask, keypoints, descriptors);
  for (cv::KeyPoint& k : keypoints) k.pt += cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
  if (keypoints.empty()) return result;

  result.keypoints_uv.reserve(keypoints.size());
  for (const cv::KeyPoint& k : keypoints) result.keypoints_uv.emplace_back(k.pt.x, k.pt.y);
  result.descriptors.resize(descriptors.rows, 128);
  for (int r = 0; r < descriptors.rows; ++r) {
    for (int c = 0; c < 128; ++c) result.descriptors(r, c) = descriptors.at<float>(r, c);
  }
  return result;
}

}  // namespace cogrec::recognition
