#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "recognition/cloud_io.h"
#include "recognition/segmentation.h"

namespace cogrec::recognition {

// Colour appearance vectors (paper Table 1): the object's pixels clustered by colour, seven
// numbers per cluster.
//
// Colour space: HSV from OpenCV (hue in degrees, reported in radians [0, 2 pi); saturation and
// value in [0, 1]). Chromatic pixels are clustered in the chromatic plane (a, b) = (s cos h,
// s sin h), where hue wraps correctly; pixels with s < min_saturation or v < min_value have no
// reliable hue and form one achromatic cluster.
struct ColourFeatureParams {
  double min_saturation = 0.2;
  double min_value = 0.15;
  // k-means runs for k = 1 .. max_clusters on the chromatic pixels; the smallest k whose RMS
  // distance to the cluster centres is at most max_cluster_rms (chromatic-plane units) is kept, or
  // max_clusters when none is.
  int max_clusters = 3;
  double max_cluster_rms = 0.08;
  int kmeans_iterations = 30;
  // Clusters (the achromatic one included) with a smaller share of the object's pixels are dropped.
  double min_cluster_fraction = 0.1;

  bool IsValid(std::string* error) const;
};

struct ColourCluster {
  // Hue of the cluster's mean chromatic vector [rad, 0 .. 2 pi); 0 for the achromatic cluster.
  double mean_hue_rad = 0.0;
  // Mean saturation of its pixels [0, 1].
  double mean_saturation = 0.0;
  // Largest eigenvalue l1 of the 2 x 2 covariance of its pixels' (a, b) [chromatic units^2].
  double scale = 0.0;
  // Angle of l1's eigenvector in the (a, b) plane [rad, 0 .. pi).
  double orientation_rad = 0.0;
  // l2 / l1 in [0, 1] (1 when l1 is 0).
  double photometric_ratio = 0.0;
  // Share of the object's pixels [0, 1].
  double pixel_fraction = 0.0;
  // RMS image distance of its pixels from their centroid divided by that of all the object's
  // pixels: below 1 for a compact patch of colour, about 1 for colour spread over the object.
  double scattering_index = 0.0;
  bool achromatic = false;

  static constexpr int kCount = 7;
  std::array<double, kCount> AsArray() const {
    return {mean_hue_rad,      mean_saturation, scale,           orientation_rad,
            photometric_ratio, pixel_fraction,  scattering_index};
  }
};

// rgb: 8-bit R, G, B of each object pixel; uv_px: its image position (column, row) [px], same
// length. Clusters come largest first; deterministic. Throws InputError when params are invalid
// or the lengths differ. No pixels give no clusters.
std::vector<ColourCluster> ComputeColourFeatures(std::span<const std::array<std::uint8_t, 3>> rgb,
                                                 std::span<const Eigen::Vector2d> uv_px,
                                                 const ColourFeatureParams& params = {});

// The segment's pixels in the cloud's image.
std::vector<ColourCluster> ComputeColourFeatures(const OrganizedCloud& cloud,
                                                 const ObjectSegment& segment,
                                                 const ColourFeatureParams& params = {});

}  // namespace cogrec::recognition
