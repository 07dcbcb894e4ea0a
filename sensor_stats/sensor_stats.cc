#include "sensor_stats/sensor_stats.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <Eigen/Dense>

#include "core/input_error.h"

namespace cogrec::sensor_stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Valid(float z) { return z > 0.0f; }  // false for NaN too

double Median(std::vector<double> values) {
  if (values.empty()) return kNaN;
  const auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

}  // namespace

bool SensorStatsParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(first_bin_m >= 0.0)) return fail("first_bin_m: must be 0 or more metres");
  if (!(bin_width_m > 0.0)) return fail("bin_width_m: must be positive metres");
  if (bins < 1) return fail("bins: must be at least 1");
  if (window_px < 3) return fail("window_px: must be at least 3 pixels");
  if (max_lag_px < 1 || max_lag_px >= window_px) {
    return fail("max_lag_px: must be at least 1 and below window_px");
  }
  if (!(flat_window_rms_factor >= 1.0)) return fail("flat_window_rms_factor: must be at least 1");
  if (!(jump_m > 0.0)) return fail("jump_m: must be positive metres");
  if (max_hole_px < 1) return fail("max_hole_px: must be at least 1 pixel");
  if (!(plane_tolerance_per_m > 0.0)) return fail("plane_tolerance_per_m: must be positive");
  if (!(baseline_m > 0.0)) return fail("baseline_m: must be positive metres");
  if (max_shadow_px < 1) return fail("max_shadow_px: must be at least 1 pixel");
  if (shadow_bins_px.size() < 2 || !std::is_sorted(shadow_bins_px.begin(), shadow_bins_px.end())) {
    return fail("shadow_bins_px: must be at least 2 increasing edges");
  }
  if (!(border_valid_fraction > 0.0 && border_valid_fraction < 1.0)) {
    return fail("border_valid_fraction: must be in (0, 1)");
  }
  return true;
}

double RangeBinStats::HoleFraction() const {
  const std::int64_t surface = pixels + hole_pixels;
  return surface > 0 ? double(hole_pixels) / surface : kNaN;
}

double RangeBinStats::FlyingPer100EdgePx() const {
  return edge_pixels > 0 ? 100.0 * flying_pixels / edge_pixels : kNaN;
}

SensorStatsAccumulator::SensorStatsAccumulator(SensorStatsParams params)
    : params_(std::move(params)) {
  std::string error;
  if (!params_.IsValid(&error)) throw InputError("SensorStatsParams." + error);
  bins_.resize(params_.bins);
  shadows_.resize(params_.shadow_bins_px.size() - 1);
}

int SensorStatsAccumulator::BinOf(double z_m) const {
  const double k = std::floor((z_m - params_.first_bin_m) / params_.bin_width_m);
  return k >= 0.0 && k < params_.bins ? static_cast<int>(k) : -1;
}

double SensorStatsAccumulator::JumpM(double z_m) const {
  return params_.jump_m * std::max(1.0, z_m);
}

void SensorStatsAccumulator::Add(const DepthImage& image) {
  const CameraIntrinsics& K = image.intrinsics;
  if (K.width < 1 || K.height < 1 ||
      image.depth_m.size() != static_cast<std::size_t>(K.width) * K.height) {
    throw InputError(image.source + ": the depth image has " +
                     std::to_string(image.depth_m.size()) + " pixels, its intrinsics say " +
                     std::to_string(K.width) + " x " + std::to_string(K.height));
  }
  ++images_;
  for (float z : image.depth_m) {
    if (!Valid(z)) continue;
    const int bin = BinOf(z);
    if (bin < 0) continue;
    ++bins_[bin].pixels;
    bins_[bin].levels.insert(std::llround(double(z) * 1e5));
  }
  AddPlaneWindows(image);
  AddHoles(image);
  AddShadows(image);
  AddEdges(image);
  AddBorder(image);
}

// Each side's band: lines from the edge inwards while fewer than border_valid_fraction of their
// pixels are valid.
void SensorStatsAccumulator::AddBorder(const DepthImage& image) {
  const int W = image.intrinsics.width, H = image.intrinsics.height;
  const std::vector<float>& z = image.depth_m;
  auto band = [&](int lines, int length, const std::function<bool(int, int)>& valid) {
    int width = 0;
    for (; width < lines; ++width) {
      int count = 0;
      for (int k = 0; k < length; ++k) count += valid(width, k);
      if (count >= params_.border_valid_fraction * length) break;
    }
    return width;
  };
  auto at = [&](int u, int v) { return Valid(z[static_cast<std::size_t>(v) * W + u]); };
  border_.left.push_back(band(W, H, [&](int line, int k) { return at(line, k); }));
  border_.right.push_back(band(W, H, [&](int line, int k) { return at(W - 1 - line, k); }));
  border_.top.push_back(band(H, W, [&](int line, int k) { return at(k, line); }));
  border_.bottom.push_back(band(H, W, [&](int line, int k) { return at(k, H - 1 - line); }));
}

// Inverse depth is exactly linear in (u, v) on a plane: w = a + b du + c dv, fitted by least
// squares on a full window (whose centred coordinates make the normal equations diagonal).
void SensorStatsAccumulator::AddPlaneWindows(const DepthImage& image) {
  const int W = image.intrinsics.width, H = image.intrinsics.height, n = params_.window_px;
  const double half = 0.5 * (n - 1);
  double sum_d2 = 0.0;
  for (int k = 0; k < n; ++k) sum_d2 += (k - half) * (k - half);
  sum_d2 *= n;
  std::vector<double> residual(n * n);
  for (int v0 = 0; v0 + n <= H; v0 += n) {
    for (int u0 = 0; u0 + n <= W; u0 += n) {
      bool usable = true;
      double sum_w = 0.0, sum_wu = 0.0, sum_wv = 0.0, sum_z = 0.0;
      for (int dv = 0; dv < n && usable; ++dv) {
        for (int du = 0; du < n; ++du) {
          const int i = (v0 + dv) * W + u0 + du;
          const float z = image.depth_m[i];
          const bool smooth = Valid(z) &&
                              (du == 0 || std::abs(z - image.depth_m[i - 1]) < JumpM(z)) &&
                              (dv == 0 || std::abs(z - image.depth_m[i - W]) < JumpM(z));
          if (!smooth) {
            usable = false;
            break;
          }
          const double w = 1.0 / z;
          sum_w += w;
          sum_wu += w * (du - half);
          sum_wv += w * (dv - half);
          sum_z += z;
        }
      }
      if (!usable) continue;
      const int bin = BinOf(sum_z / (n * n));
      if (bin < 0) continue;
      const double a = sum_w / (n * n), b = sum_wu / sum_d2, c = sum_wv / sum_d2;
      WindowSums sums;
      double sum_r2 = 0.0;
      for (int dv = 0; dv < n; ++dv) {
        for (int du = 0; du < n; ++du) {
          const double z = image.depth_m[(v0 + dv) * W + u0 + du];
          const double r = z - 1.0 / (a + b * (du - half) + c * (dv - half));
          residual[dv * n + du] = r;
          sum_r2 += r * r;
        }
      }
      sums.rms_m = std::sqrt(sum_r2 / (n * n));
      sums.products.assign(params_.max_lag_px, 0.0);
      sums.squares.assign(params_.max_lag_px, 0.0);
      for (int lag = 1; lag <= params_.max_lag_px; ++lag) {
        for (int p = 0; p < n; ++p) {
          for (int q = 0; q + lag < n; ++q) {
            // Along the row p, then along the column p.
            const double ra = residual[p * n + q], rb = residual[p * n + q + lag];
            const double ca = residual[q * n + p], cb = residual[(q + lag) * n + p];
            sums.products[lag - 1] += ra * rb + ca * cb;
            sums.squares[lag - 1] += 0.5 * (ra * ra + rb * rb + ca * ca + cb * cb);
          }
        }
      }
      bins_[bin].windows.push_back(std::move(sums));
    }
  }
}

// Invalid 8-connected blobs of at most max_hole_px pixels, away from the image border, whose ring
// of 8-neighbours is all valid and lies on one plane (inverse depth fitted to the ring).
void SensorStatsAccumulator::AddHoles(const DepthImage& image) {
  const int W = image.intrinsics.width, H = image.intrinsics.height;
  std::vector<std::uint8_t> seen(image.depth_m.size(), 0);
  std::vector<int> blob, stack, ring;
  std::vector<std::uint8_t> in_ring(image.depth_m.size(), 0);
  for (int start = 0; start < W * H; ++start) {
    if (seen[start] || Valid(image.depth_m[start])) continue;
    blob.clear();
    stack.assign(1, start);
    seen[start] = 1;
    bool touches_border = false;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      blob.push_back(i);
      const int u = i % W, v = i / W;
      if (u == 0 || v == 0 || u == W - 1 || v == H - 1) {
        touches_border = true;
        continue;
      }
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const int j = i + dv * W + du;
          if (!seen[j] && !Valid(image.depth_m[j])) {
            seen[j] = 1;
            stack.push_back(j);
          }
        }
      }
    }
    if (touches_border || static_cast<int>(blob.size()) > params_.max_hole_px) continue;
    ring.clear();
    for (int i : blob) {
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const int j = i + dv * W + du;
          if (Valid(image.depth_m[j]) && !in_ring[j]) {
            in_ring[j] = 1;
            ring.push_back(j);
          }
        }
      }
    }
    for (int j : ring) in_ring[j] = 0;
    if (ring.size() < 3) continue;
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    double sum_z = 0.0;
    for (int j : ring) {
      const Eigen::Vector3d x(1.0, j % W, j / W);
      A += x * x.transpose();
      rhs += x / image.depth_m[j];
      sum_z += image.depth_m[j];
    }
    const Eigen::Vector3d plane = A.ldlt().solve(rhs);
    const double mean_z = sum_z / ring.size();
    bool on_plane = true;
    for (int j : ring) {
      const double w = plane.dot(Eigen::Vector3d(1.0, j % W, j / W));
      if (!(w > 0.0) ||
          std::abs(image.depth_m[j] - 1.0 / w) > params_.plane_tolerance_per_m * mean_z) {
        on_plane = false;
        break;
      }
    }
    const int bin = BinOf(mean_z);
    if (on_plane && bin >= 0) bins_[bin].hole_pixels += static_cast<std::int64_t>(blob.size());
  }
}

// Along each row: a far surface on the left, a run of 0 or more invalid pixels, a near surface on
// the right, each side continued by one more pixel of its own surface (no flying pixel counts).
void SensorStatsAccumulator::AddShadows(const DepthImage& image) {
  const int W = image.intrinsics.width, H = image.intrinsics.height;
  const double f_b = image.intrinsics.fx * params_.baseline_m;
  for (int v = 0; v < H; ++v) {
    const float* row = &image.depth_m[static_cast<std::size_t>(v) * W];
    int far = -1;  // the last valid pixel
    for (int u = 0; u < W; ++u) {
      if (!Valid(row[u])) continue;
      const int gap = far < 0 ? -1 : u - far - 1;
      if (far >= 1 && u + 1 < W && gap <= params_.max_shadow_px && Valid(row[far - 1]) &&
          Valid(row[u + 1])) {
        const double z_far = row[far], z_near = row[u];
        const bool jump = z_far - z_near > JumpM(z_near);
        const bool sides_smooth = std::abs(row[far - 1] - row[far]) < JumpM(z_far) &&
                                  std::abs(row[u + 1] - row[u]) < JumpM(z_near);
        if (jump && sides_smooth) {
          const double predicted = f_b * (1.0 / z_near - 1.0 / z_far);
          const auto& edges = params_.shadow_bins_px;
          const auto it = std::upper_bound(edges.begin(), edges.end(), predicted);
          if (it != edges.begin() && it != edges.end()) {
            ShadowData& data = shadows_[it - edges.begin() - 1];
            ++data.edges;
            data.predicted_sum_px += predicted;
            data.measured_sum_px += gap;
          }
        }
      }
      far = u;
    }
  }
}

// Flying pixels: between both axis neighbours of a jump, a quarter of it or more from each. Edge
// pixels: not flying, with a 4-neighbour farther by a jump, or a flying 4-neighbour with a jump
// beyond it.
void SensorStatsAccumulator::AddEdges(const DepthImage& image) {
  const int W = image.intrinsics.width, H = image.intrinsics.height;
  const std::vector<float>& z = image.depth_m;
  std::vector<std::uint8_t> flying(z.size(), 0);
  for (int v = 1; v + 1 < H; ++v) {
    for (int u = 1; u + 1 < W; ++u) {
      const int i = v * W + u;
      if (!Valid(z[i])) continue;
      for (int step : {1, W}) {
        const float a = z[i - step], b = z[i + step];
        if (!Valid(a) || !Valid(b)) continue;
        const double jump = std::abs(b - a);
        const bool between = (z[i] - a) * (z[i] - b) < 0.0;
        if (between && jump > JumpM(std::min(a, b)) &&
            std::min(std::abs(z[i] - a), std::abs(z[i] - b)) >= 0.25 * jump) {
          flying[i] = 1;
        }
      }
      if (flying[i]) {
        float nearest = z[i];
        for (int j : {i - 1, i + 1, i - W, i + W}) {
          if (Valid(z[j])) nearest = std::min(nearest, z[j]);
        }
        const int bin = BinOf(nearest);
        if (bin >= 0) ++bins_[bin].flying_pixels;
      }
    }
  }
  for (int v = 2; v + 2 < H; ++v) {
    for (int u = 2; u + 2 < W; ++u) {
      const int i = v * W + u;
      if (!Valid(z[i]) || flying[i]) continue;
      bool edge = false;
      for (int step : {1, -1, W, -W}) {
        const int j = i + step;
        if (!Valid(z[j])) continue;
        const int far = flying[j] ? j + step : j;
        if (Valid(z[far]) && z[far] - z[i] > JumpM(z[i])) edge = true;
      }
      const int bin = BinOf(z[i]);
      if (edge && bin >= 0) ++bins_[bin].edge_pixels;
    }
  }
}

SensorStats SensorStatsAccumulator::Finish() const {
  SensorStats stats;
  stats.images = images_;
  for (int k = 0; k < params_.bins; ++k) {
    const BinData& data = bins_[k];
    RangeBinStats bin;
    bin.lo_m = params_.first_bin_m + k * params_.bin_width_m;
    bin.hi_m = bin.lo_m + params_.bin_width_m;
    bin.pixels = data.pixels;
    std::vector<double> gaps;
    for (auto it = data.levels.begin(); it != data.levels.end(); ++it) {
      if (std::next(it) != data.levels.end()) gaps.push_back((*std::next(it) - *it) * 1e-5);
    }
    bin.depth_step_m = data.levels.size() >= 10 ? Median(gaps) : kNaN;
    bin.windows = static_cast<std::int64_t>(data.windows.size());
    std::vector<double> rms;
    for (const WindowSums& window : data.windows) rms.push_back(window.rms_m);
    bin.plane_residual_m = Median(rms);
    std::vector<double> products(params_.max_lag_px, 0.0), squares(params_.max_lag_px, 0.0);
    for (const WindowSums& window : data.windows) {
      if (!(window.rms_m <= params_.flat_window_rms_factor * bin.plane_residual_m)) continue;
      ++bin.flat_windows;
      for (int lag = 0; lag < params_.max_lag_px; ++lag) {
        products[lag] += window.products[lag];
        squares[lag] += window.squares[lag];
      }
    }
    bin.neighbour_correlation = kNaN;
    bin.correlation_length_px = kNaN;
    if (bin.flat_windows > 0 && squares[0] > 0.0) {
      for (int lag = 0; lag < params_.max_lag_px; ++lag) {
        bin.correlation_by_lag.push_back(products[lag] / squares[lag]);
      }
      bin.neighbour_correlation = bin.correlation_by_lag[0];
      bin.correlation_length_px = params_.max_lag_px;
      double previous = 1.0;
      for (int lag = 1; lag <= params_.max_lag_px; ++lag) {
        const double c = bin.correlation_by_lag[lag - 1];
        if (c < std::exp(-1.0)) {
          bin.correlation_length_px = lag - 1 + (previous - std::exp(-1.0)) / (previous - c);
          break;
        }
        previous = c;
      }
    }
    bin.hole_pixels = data.hole_pixels;
    bin.edge_pixels = data.edge_pixels;
    bin.flying_pixels = data.flying_pixels;
    stats.bins.push_back(std::move(bin));
  }
  for (std::size_t k = 0; k < shadows_.size(); ++k) {
    const ShadowData& data = shadows_[k];
    ShadowBinStats bin;
    bin.lo_px = params_.shadow_bins_px[k];
    bin.hi_px = params_.shadow_bins_px[k + 1];
    bin.edges = data.edges;
    bin.mean_predicted_px = data.edges > 0 ? data.predicted_sum_px / data.edges : kNaN;
    bin.mean_measured_px = data.edges > 0 ? data.measured_sum_px / data.edges : kNaN;
    stats.shadows.push_back(bin);
  }
  stats.border = border_;
  auto median = [](const std::vector<int>& widths) {
    return Median(std::vector<double>(widths.begin(), widths.end()));
  };
  stats.border.left_px = median(border_.left);
  stats.border.right_px = median(border_.right);
  stats.border.top_px = median(border_.top);
  stats.border.bottom_px = median(border_.bottom);
  return stats;
}

}  // namespace cogrec::sensor_stats
