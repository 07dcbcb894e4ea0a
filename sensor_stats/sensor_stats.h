#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "core/camera_intrinsics.h"

namespace cogrec::sensor_stats {

// One depth image as a Kinect-like sensor delivers it: z along the optical axis [m] per pixel,
// row-major, row 0 at the top, NaN (or z <= 0) where there is no reading, with the pinhole
// intrinsics of its grid [px].
struct DepthImage {
  std::string source;  // where it came from, for messages
  CameraIntrinsics intrinsics;
  std::vector<float> depth_m;
};

// How the statistics are taken (docs/kinect_model.md, "Measuring the sensor"). The defaults are
// the ones the bench's fidelity test uses.
struct SensorStatsParams {
  // Range bins [m]: [first_bin_m + k width, first_bin_m + (k+1) width), k < bins.
  double first_bin_m = 0.25;
  double bin_width_m = 0.25;
  int bins = 15;
  // Side of the square windows a local plane is fitted on [px]; tiles do not overlap.
  int window_px = 11;
  // Largest lag of the residual autocorrelation [px] (below window_px).
  int max_lag_px = 5;
  // Windows of a bin whose rms residual exceeds this times the bin's median rms are not flat
  // enough for the correlation.
  double flat_window_rms_factor = 1.5;
  // A depth jump between surfaces: larger than jump_m * max(1, z / 1 m).
  double jump_m = 0.05;
  // A hole on a surface: an invalid 8-connected blob of at most this many pixels, whose ring of
  // valid neighbours lies within plane_tolerance_per_m * z of one plane [m/m].
  int max_hole_px = 16;
  double plane_tolerance_per_m = 0.015;
  // Projector to IR camera baseline [m] (projector at +x: shadows on the image's left).
  double baseline_m = 0.075;
  // Longest run of invalid pixels taken as a shadow [px].
  int max_shadow_px = 60;
  // Bin edges of the predicted shadow width [px].
  std::vector<double> shadow_bins_px = {0.0, 2.0, 4.0, 6.0, 10.0, 20.0, 40.0};
  // The band without depth along an image side: the outermost columns (rows) in which fewer than
  // this fraction of the pixels hold a reading.
  double border_valid_fraction = 0.01;

  // False with a message naming the field when a value is out of range.
  bool IsValid(std::string* error) const;
};

// The statistics of one 0.25 m range bin over all images of a set. A statistic without enough
// data is NaN (see each field).
struct RangeBinStats {
  double lo_m = 0.0, hi_m = 0.0;
  std::int64_t pixels = 0;  // valid readings in the bin
  // Median gap between successive distinct depth values seen in the bin [m]; NaN below 10 levels.
  double depth_step_m = 0.0;
  // Local planes: windows fitted, the median rms residual [m] (NaN without windows).
  std::int64_t windows = 0;
  double plane_residual_m = 0.0;
  // Residual autocorrelation of flat windows at lag 1 px (rows and columns pooled), and the lag
  // where it falls below 1/e [px], interpolated; max_lag_px when it never does. NaN without flat
  // windows.
  std::int64_t flat_windows = 0;
  double neighbour_correlation = 0.0;
  double correlation_length_px = 0.0;
  std::vector<double> correlation_by_lag;  // lags 1 .. max_lag_px
  // Holes on surfaces: invalid pixels in small blobs ringed by one valid plane, over those plus
  // the valid pixels [fraction]. By the ring's mean depth.
  std::int64_t hole_pixels = 0;
  double HoleFraction() const;
  // Edges: valid pixels on the near side of a depth jump, and flying pixels (a depth between both
  // sides of a jump, at least a quarter of it from each). By the near side's depth.
  std::int64_t edge_pixels = 0;
  std::int64_t flying_pixels = 0;
  double FlyingPer100EdgePx() const;
};

// Projector shadows by the width the geometry predicts, f_x b (1/z_near - 1/z_far) [px].
struct ShadowBinStats {
  double lo_px = 0.0, hi_px = 0.0;
  std::int64_t edges = 0;        // jumps (far on the left, near on the right) seen in a row
  double mean_predicted_px = 0;  // NaN without edges
  double mean_measured_px = 0;   // invalid pixels between the two sides, mean; NaN without edges
};

// The band along each side of the image without depth (a registered image's unmapped margin), in
// columns (left, right) and rows (top, bottom): the median over the set's images, and each image's.
struct BorderStats {
  double left_px = 0.0, right_px = 0.0, top_px = 0.0, bottom_px = 0.0;  // NaN without images
  std::vector<int> left, right, top, bottom;                            // per image
};

struct SensorStats {
  int images = 0;
  std::vector<RangeBinStats> bins;
  std::vector<ShadowBinStats> shadows;
  BorderStats border;
};

// Gathers the statistics over a set of images: Add each, then Finish.
class SensorStatsAccumulator {
 public:
  // Throws InputError naming the field when params are invalid.
  explicit SensorStatsAccumulator(SensorStatsParams params = {});

  // Throws InputError naming image.source when depth_m does not match the intrinsics' size.
  void Add(const DepthImage& image);
  SensorStats Finish() const;

 private:
  struct WindowSums {
    double rms_m = 0.0;
    std::vector<double> products;  // sum r_a r_b over pairs at lag k (index k - 1)
    std::vector<double> squares;   // sum (r_a^2 + r_b^2) / 2 over those pairs
  };
  struct BinData {
    std::int64_t pixels = 0;
    std::set<std::int64_t> levels;  // distinct depths [0.01 mm]
    std::vector<WindowSums> windows;
    std::int64_t hole_pixels = 0;
    std::int64_t edge_pixels = 0, flying_pixels = 0;
  };
  struct ShadowData {
    std::int64_t edges = 0;
    double predicted_sum_px = 0.0, measured_sum_px = 0.0;
  };

  int BinOf(double z_m) const;
  double JumpM(double z_m) const;
  void AddPlaneWindows(const DepthImage& image);
  void AddHoles(const DepthImage& image);
  void AddShadows(const DepthImage& image);
  void AddEdges(const DepthImage& image);
  void AddBorder(const DepthImage& image);

  SensorStatsParams params_;
  int images_ = 0;
  std::vector<BinData> bins_;
  std::vector<ShadowData> shadows_;
  BorderStats border_;
};

}  // namespace cogrec::sensor_stats
