#include "recognition/colour_features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "core/input_error.h"

namespace cogrec::recognition {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Clustering {
  std::vector<Eigen::Vector2d> centres;
  std::vector<int> label;  // per point
  double rms = 0.0;
};

// Lloyd's k-means from a farthest-first start (the point farthest from the mean, then each next
// point farthest from the centres so far), so that the result is deterministic.
Clustering KMeans(const std::vector<Eigen::Vector2d>& points, int k, int iterations) {
  Clustering result;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  auto add_centre = [&](std::size_t i, std::vector<double>& nearest) {
    result.centres.push_back(points[i]);
    for (std::size_t j = 0; j < points.size(); ++j) {
      nearest[j] = std::min(nearest[j], (points[j] - points[i]).squaredNorm());
    }
  };
  std::vector<double> from_mean(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) from_mean[i] = (points[i] - mean).squaredNorm();
  std::vector<double> nearest(points.size(), std::numeric_limits<double>::infinity());
  add_centre(std::max_element(from_mean.begin(), from_mean.end()) - from_mean.begin(), nearest);
  while (static_cast<int>(result.centres.size()) < k) {
    const auto farthest = std::max_element(nearest.begin(), nearest.end());
    // Fewer distinct colours than k.
    if (*farthest <= 0.0) break;
    add_centre(farthest - nearest.begin(), nearest);
  }

  result.label.assign(points.size(), 0);
  for (int iteration = 0; iteration < iterations; ++iteration) {
    bool changed = iteration == 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      int best = 0;
      for (int c = 1; c < static_cast<int>(result.centres.size()); ++c) {
        if ((points[i] - result.centres[c]).squaredNorm() <
            (points[i] - result.centres[best]).squaredNorm()) {
          best = c;
        }
      }
      if (best != result.label[i]) result.label[i] = best, changed = true;
    }
    if (!changed) break;
    std::vector<Eigen::Vector2d> sums(result.centres.size(), Eigen::Vector2d::Zero());
    std::vector<int> counts(result.centres.size(), 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      sums[result.label[i]] += points[i];
      ++counts[result.label[i]];
    }
    for (std::size_t c = 0; c < result.centres.size(); ++c) {
      if (counts[c] > 0) result.centres[c] = sums[c] / counts[c];
    }
  }
  double squared = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    squared += (points[i] - result.centres[result.label[i]]).squaredNorm();
  }
  result.rms = std::sqrt(squared / static_cast<double>(points.size()));
  return result;
}

double RmsSpread(const std::vector<Eigen::Vector2d>& uv) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : uv) mean += p;
  mean /= static_cast<double>(uv.size());
  double squared = 0.0;
  for (const Eigen::Vector2d& p : uv) squared += (p - mean).squaredNorm();
  return std::sqrt(squared / static_cast<double>(uv.size()));
}

// The seven numbers of one cluster, from its pixels' chromatic vectors, saturations and image
// positions.
ColourCluster Describe(const std::vector<Eigen::Vector2d>& ab, const std::vector<double>& sat,
                       const std::vector<Eigen::Vector2d>& uv, double object_spread_px,
                       std::size_t object_pixels, bool achromatic) {
  ColourCluster cluster;
  cluster.achromatic = achromatic;
  const double n = static_cast<double>(ab.size());
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : ab) mean += p;
  mean /= n;
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : ab) covariance += (p - mean) * (p - mean).transpose();
  covariance /= n;
  if (!achromatic) {
    cluster.mean_hue_rad = std::atan2(mean.y(), mean.x());
    if (cluster.mean_hue_rad < 0.0) cluster.mean_hue_rad += kTwoPi;
  }
  for (double s : sat) cluster.mean_saturation += s / n;

  // Eigenvalues come in increasing order.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance);
  const double l1 = std::max(0.0, eigen.eigenvalues()(1));
  const double l2 = std::max(0.0, eigen.eigenvalues()(0));
  cluster.scale = l1;
  const Eigen::Vector2d axis = eigen.eigenvectors().col(1);
  cluster.orientation_rad = std::atan2(axis.y(), axis.x());
  if (cluster.orientation_rad < 0.0) cluster.orientation_rad += std::numbers::pi;
  if (cluster.orientation_rad >= std::numbers::pi) cluster.orientation_rad -= std::numbers::pi;
  cluster.photometric_ratio = l1 > 1e-12 ? l2 / l1 : 1.0;

  cluster.pixel_fraction = n / static_cast<double>(object_pixels);
  cluster.scattering_index = object_spread_px > 0.0 ? RmsSpread(uv) / object_spread_px : 0.0;
  return cluster;
}

}  // namespace

bool ColourFeatureParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(min_saturation >= 0.0 && min_saturation <= 1.0)) {
    return fail("min_saturation: must be in [0, 1]");
  }
  if (!(min_value >= 0.0 && min_value <= 1.0)) return fail("min_value: must be in [0, 1]");
  if (max_clusters < 1) return fail("max_clusters: must be at least 1");
  if (!(max_cluster_rms >= 0.0)) return fail("max_cluster_rms: must be at least 0");
  if (kmeans_iterations < 1) return fail("kmeans_iterations: must be at least 1");
  if (!(min_cluster_fraction >= 0.0 && min_cluster_fraction < 1.0)) {
    return fail("min_cluster_fraction: must be in [0, 1)");
  }
  return true;
}

std::vector<ColourCluster> ComputeColourFeatures(std::span<const std::array<std::uint8_t, 3>> rgb,
                                                 std::span<const Eigen::Vector2d> uv_px,
                                                 const ColourFeatureParams& params) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("ColourFeatureParams: " + error);
  if (rgb.size() != uv_px.size()) {
    throw InputError("ComputeColourFeatures: " + std::to_string(rgb.size()) + " colours for " +
                     std::to_string(uv_px.size()) + " pixel positions");
  }
  if (rgb.empty()) return {};

  cv::Mat colours(static_cast<int>(rgb.size()), 1, CV_32FC3);
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    colours.at<cv::Vec3f>(static_cast<int>(i)) =
        cv::Vec3f(rgb[i][0] / 255.0f, rgb[i][1] / 255.0f, rgb[i][2] / 255.0f);
  }
  cv::Mat hsv;
  cv::cvtColor(colours, hsv, cv::COLOR_RGB2HSV);

  std::vector<Eigen::Vector2d> chroma_ab, chroma_uv, grey_ab, grey_uv;
  std::vector<double> chroma_sat, grey_sat;
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    const cv::Vec3f& p = hsv.at<cv::Vec3f>(static_cast<int>(i));
    const double h = p[0] * std::numbers::pi / 180.0, s = p[1], v = p[2];
    const Eigen::Vector2d ab(s * std::cos(h), s * std::sin(h));
    if (s < params.min_saturation || v < params.min_value) {
      grey_ab.push_back(ab), grey_uv.push_back(uv_px[i]), grey_sat.push_back(s);
    } else {
      chroma_ab.push_back(ab), chroma_uv.push_back(uv_px[i]), chroma_sat.push_back(s);
    }
  }
  const double object_spread_px =
      RmsSpread(std::vector<Eigen::Vector2d>(uv_px.begin(), uv_px.end()));

  std::vector<ColourCluster> clusters;
  auto keep = [&](const std::vector<Eigen::Vector2d>& ab, const std::vector<double>& sat,
                  const std::vector<Eigen::Vector2d>& uv, bool achromatic) {
    if (ab.empty()) return;
    if (static_cast<double>(ab.size()) < params.min_cluster_fraction * rgb.size()) return;
    clusters.push_back(Describe(ab, sat, uv, object_spread_px, rgb.size(), achromatic));
  };
  if (!chroma_ab.empty()) {
    Clustering best;
    for (int k = 1; k <= params.max_clusters; ++k) {
      best = KMeans(chroma_ab, k, params.kmeans_iterations);
      if (best.rms <= params.max_cluster_rms || static_cast<int>(best.centres.size()) < k) break;
    }
    for (std::size_t c = 0; c < best.centres.size(); ++c) {
      std::vector<Eigen::Vector2d> ab, uv;
      std::vector<double> sat;
      for (std::size_t i = 0; i < chroma_ab.size(); ++i) {
        if (best.label[i] != static_cast<int>(c)) continue;
        ab.push_back(chroma_ab[i]), uv.push_back(chroma_uv[i]), sat.push_back(chroma_sat[i]);
      }
      keep(ab, sat, uv, false);
    }
  }
  keep(grey_ab, grey_sat, grey_uv, true);
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const ColourCluster& a, const ColourCluster& b) {
                     return a.pixel_fraction > b.pixel_fraction;
                   });
  return clusters;
}

std::vector<ColourCluster> ComputeColourFeatures(const OrganizedCloud& cloud,
                                                 const ObjectSegment& segment,
                                                 const ColourFeatureParams& params) {
  std::vector<std::array<std::uint8_t, 3>> rgb;
  std::vector<Eigen::Vector2d> uv_px;
  rgb.reserve(segment.pixels.size());
  uv_px.reserve(segment.pixels.size());
  for (int i : segment.pixels) {
    if (i < 0 || i >= cloud.size()) {
      throw InputError("ComputeColourFeatures: segment pixel " + std::to_string(i) +
                       " outside the cloud");
    }
    const std::uint8_t* c = &cloud.rgb[3 * static_cast<std::size_t>(i)];
    rgb.push_back({c[0], c[1], c[2]});
    uv_px.emplace_back(i % cloud.width, i / cloud.width);
  }
  return ComputeColourFeatures(rgb, uv_px, params);
}

}  // namespace cogrec::recognition
