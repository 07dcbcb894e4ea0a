#include "sim/kinect_model.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "core/depth_registration.h"
#include "core/input_error.h"
#include "sim/parallel_rows.h"

namespace cogrec::sim {
namespace {

// 4096 normal samples: the table stays in L1 cache, and one 64-bit hash gives five draws.
constexpr int kGaussianTableBits = 12;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// Levels of linear exposed signal in the RGB stage's tables.
constexpr int kRgbLevels = 4096;
constexpr double kHalfPi = 1.5707963267948966;

// Rounding and flooring without libm calls (x86-64 without SSE4.1 has no inline round/floor).
// The half is added with the sign of x by a bit operation, not a branch: noise draws change sign
// at random, and a mispredicted branch per draw cost more than the rest of the pixel.
inline int RoundToInt(float x) {
  const float half = std::bit_cast<float>((std::bit_cast<std::uint32_t>(x) & 0x80000000u) |
                                          std::bit_cast<std::uint32_t>(0.5f));
  return static_cast<int>(x + half);
}
inline int FloorToInt(float x) {
  const int i = static_cast<int>(x);
  return x < i ? i - 1 : i;
}

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A field of unit-variance normal noise per pixel, correlated by a Gaussian kernel of sigma
// correlation_px (separable, truncated at 3 sigma, scaled back to unit variance). Each white draw
// is a hashed counter of its own stream, so the field depends on the seed alone.
std::vector<float> CorrelatedNoiseField(int W, int H, std::uint64_t frame_key,
                                        double correlation_px, const std::vector<float>& gaussian) {
  const std::uint64_t mask = gaussian.size() - 1;
  constexpr std::uint64_t kStream = std::uint64_t{1} << 40;
  std::vector<float> white(static_cast<std::size_t>(W) * H);
  for (std::size_t i = 0; i < white.size(); ++i) {
    white[i] = gaussian[SplitMix64(frame_key ^ (kStream | i)) & mask];
  }
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * correlation_px)));
  std::vector<float> kernel(2 * radius + 1);
  double sum_sq = 0.0;
  for (int k = -radius; k <= radius; ++k) {
    const double w = std::exp(-0.5 * k * k / (correlation_px * correlation_px));
    kernel[k + radius] = static_cast<float>(w);
    sum_sq += w * w;
  }
  // Each pass keeps unit variance: weights w / sqrt(sum w^2).
  for (float& w : kernel) w = static_cast<float>(w / std::sqrt(sum_sq));
  std::vector<float> rows(white.size()), field(white.size());
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      float acc = 0.0f;
      for (int k = -radius; k <= radius; ++k) {
        const int uk = std::clamp(u + k, 0, W - 1);
        acc += kernel[k + radius] * white[static_cast<std::size_t>(v) * W + uk];
      }
      rows[static_cast<std::size_t>(v) * W + u] = acc;
    }
  }
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      float acc = 0.0f;
      for (int k = -radius; k <= radius; ++k) {
        const int vk = std::clamp(v + k, 0, H - 1);
        acc += kernel[k + radius] * rows[static_cast<std::size_t>(vk) * W + u];
      }
      field[static_cast<std::size_t>(v) * W + u] = acc;
    }
  }
  return field;
}

}  // namespace

KinectModel::KinectModel(const KinectParams& params) : params_(params) {
  // Params built in code skip the world loader's checks: the model checks them itself.
  std::string error;
  if (!params_.IsValid(&error)) throw InputError("KinectParams." + error);
  // Box-Muller from a fixed generator: the table is the same on every platform.
  std::mt19937_64 generator(0x6B696E656374ull);
  const std::size_t size = std::size_t{1} << kGaussianTableBits;
  gaussian_table_.resize(size);
  constexpr double kScale = 1.0 / 18446744073709551616.0;  // 2^-64
  for (std::size_t i = 0; i < size; i += 2) {
    const double u1 = (static_cast<double>(generator()) + 1.0) * kScale;
    const double u2 = static_cast<double>(generator()) * kScale;
    const double radius = std::sqrt(-2.0 * std::log(u1));
    gaussian_table_[i] = static_cast<float>(radius * std::cos(2.0 * M_PI * u2));
    gaussian_table_[i + 1] = static_cast<float>(radius * std::sin(2.0 * M_PI * u2));
  }
  gamma_encode_.resize(kRgbLevels);
  for (int k = 0; k < kRgbLevels; ++k) {
    const double signal = k / double(kRgbLevels - 1);
    gamma_encode_[k] =
        static_cast<std::uint8_t>(std::lround(255.0 * std::pow(signal, 1.0 / params_.rgb_gamma)));
  }
}

CameraIntrinsics KinectModel::depth_intrinsics() const {
  CameraIntrinsics K;
  K.width = params_.width;
  K.height = params_.height;
  K.fx = K.fy = params_.depth_focal_px;
  K.cx = 0.5 * params_.width - 0.5;
  K.cy = 0.5 * params_.height - 0.5;
  return K;
}

CameraIntrinsics KinectModel::rgb_intrinsics() const {
  CameraIntrinsics K = depth_intrinsics();
  K.fx = K.fy = params_.rgb_focal_px;
  return K;
}

RigidTransform KinectModel::X_DP() const {
  RigidTransform X = RigidTransform::Identity();
  X.translation() = Eigen::Vector3d(params_.baseline_m, 0.0, 0.0);
  return X;
}

double KinectModel::QuantisationStepM(double z_m) const {
  return z_m * z_m / (params_.disparity_subpixels * params_.depth_focal_px * params_.baseline_m);
}

double KinectModel::AxialNoiseM(double z_m, double theta_rad) const {
  const double dz = z_m - params_.axial_noise_c_m;
  double sigma = params_.axial_noise_a_m + params_.axial_noise_b * dz * dz;
  const double grazing = kHalfPi - theta_rad;
  if (grazing > 1e-3) {
    sigma += params_.axial_noise_grazing / std::sqrt(z_m) * theta_rad * theta_rad /
             (grazing * grazing);
  }
  return sigma;
}

std::uint16_t KinectModel::RawDisparityFromDepth(double z_m) const {
  if (!(z_m > 0.0)) return RgbdFrame::kNoDisparity;
  const double sfb = params_.disparity_subpixels * params_.depth_focal_px * params_.baseline_m;
  const double raw = std::round(params_.disparity_offset - sfb / z_m);
  if (raw < 0.0 || raw >= RgbdFrame::kNoDisparity || raw >= params_.disparity_offset) {
    return RgbdFrame::kNoDisparity;
  }
  return static_cast<std::uint16_t>(raw);
}

double KinectModel::DepthFromRawDisparity(std::uint16_t raw) const {
  if (raw >= RgbdFrame::kNoDisparity || raw >= params_.disparity_offset) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double sfb = params_.disparity_subpixels * params_.depth_focal_px * params_.baseline_m;
  return sfb / (params_.disparity_offset - raw);
}

void KinectModel::MakeDepth(const RenderImages& depth_view, const RenderImages& projector_view,
                            std::uint64_t seed, std::vector<std::uint16_t>* raw_disparity,
                            std::vector<float>* depth_m, int max_threads) const {
  std::vector<std::uint32_t> source;
  MakeUnshadowedDepth(depth_view, seed, raw_disparity, depth_m, &source, max_threads);
  ApplyProjectorShadow(depth_view, projector_view, source, raw_disparity, depth_m, max_threads);
}

void KinectModel::MakeUnshadowedDepth(const RenderImages& depth_view, std::uint64_t seed,
                                      std::vector<std::uint16_t>* raw_disparity,
                                      std::vector<float>* depth_m,
                                      std::vector<std::uint32_t>* source, int max_threads) const {
  const int W = params_.width;
  const int H = params_.height;
  COGREC_CHECK(depth_view.width == W && depth_view.height == H, "depth view size mismatch");
  const std::size_t pixels = static_cast<std::size_t>(W) * H;
  raw_disparity->assign(pixels, RgbdFrame::kNoDisparity);
  depth_m->assign(pixels, kNaN);
  source->resize(pixels);
  if (params_.ideal) {
    for (std::size_t i = 0; i < pixels; ++i) {
      const float z = depth_view.depth_m[i];
      if (z > 0.0f) {
        (*depth_m)[i] = z;
        (*raw_disparity)[i] = RawDisparityFromDepth(z);
      }
    }
    return;
  }

  const double f = params_.depth_focal_px;
  const double fb = f * params_.baseline_m;
  const double sfb = params_.disparity_subpixels * fb;
  const double min_range = params_.MinRangeM();
  const double max_range = params_.MaxRangeM();

  // Per incidence cosine: whether a reading exists, the lateral sigma and the grazing factor.
  constexpr int kCosLevels = 1024;
  std::array<float, kCosLevels> lateral_sigma_px{}, grazing_factor{};
  std::array<bool, kCosLevels> too_oblique{};
  const double max_theta = params_.max_incidence_deg * M_PI / 180.0;
  for (int k = 0; k < kCosLevels; ++k) {
    const double theta = std::acos(k / double(kCosLevels - 1));
    const double grazing = std::max(kHalfPi - theta, 1e-3);
    lateral_sigma_px[k] = static_cast<float>(params_.lateral_noise_a_px +
                                             params_.lateral_noise_b_px * theta / grazing);
    grazing_factor[k] = static_cast<float>(theta * theta / (grazing * grazing));
    too_oblique[k] = theta > max_theta;
  }
  auto cos_level = [&](float cosine) {
    return static_cast<int>(std::clamp(cosine, 0.0f, 1.0f) * (kCosLevels - 1) + 0.5f);
  };
  // Depth of every raw disparity level, and the range check on it.
  std::array<float, RgbdFrame::kNoDisparity + 1> level_depth{};
  for (int raw = 0; raw <= RgbdFrame::kNoDisparity; ++raw) {
    const double z = DepthFromRawDisparity(static_cast<std::uint16_t>(raw));
    level_depth[raw] = std::isfinite(z) && z >= min_range && z <= max_range
                           ? static_cast<float>(z) : kNaN;
  }

  const float sfb_f = static_cast<float>(sfb);
  const float inv_sfb = static_cast<float>(1.0 / sfb);
  const float disparity_offset = static_cast<float>(params_.disparity_offset);
  const float noise_a = static_cast<float>(params_.axial_noise_a_m);
  const float noise_b = static_cast<float>(params_.axial_noise_b);
  const float noise_c = static_cast<float>(params_.axial_noise_c_m);
  const float noise_g = static_cast<float>(params_.axial_noise_grazing);
  const std::uint64_t table_mask = gaussian_table_.size() - 1;
  const std::uint64_t frame_key = SplitMix64(seed);
  const float* ideal_z = depth_view.depth_m.data();
  const float* ideal_cos = depth_view.cos_incidence.data();
  const float* gaussian = gaussian_table_.data();
  std::uint16_t* raw_out = raw_disparity->data();
  float* depth_out = depth_m->data();
  std::uint32_t* source_out = source->data();

  const bool correlated = params_.disparity_noise_px > 0.0;
  const std::vector<float> disparity_noise =
      correlated ? CorrelatedNoiseField(W, H, frame_key, params_.disparity_noise_correlation_px,
                                        gaussian_table_)
                 : std::vector<float>();
  const float disparity_sigma_raw =
      static_cast<float>(params_.disparity_noise_px * params_.disparity_subpixels);

  ParallelRows(H, max_threads, [&](int, int row_begin, int row_end) {
  for (int v = row_begin; v < row_end; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      // One hash gives the pixel's three normal draws: lateral u, lateral v, axial.
      const std::uint64_t hash = SplitMix64(frame_key ^ i);
      const float g_u = gaussian[hash & table_mask];
      const float g_v = gaussian[(hash >> kGaussianTableBits) & table_mask];
      const float g_z = gaussian[(hash >> (2 * kGaussianTableBits)) & table_mask];

      // Lateral noise: the reading comes from a jittered neighbour, which frays depth edges.
      const float sigma_px = ideal_z[i] > 0.0f ? lateral_sigma_px[cos_level(ideal_cos[i])]
                                               : lateral_sigma_px[kCosLevels - 1];
      const int su = std::clamp(u + RoundToInt(sigma_px * g_u), 0, W - 1);
      const int sv = std::clamp(v + RoundToInt(sigma_px * g_v), 0, H - 1);
      const std::size_t j = static_cast<std::size_t>(sv) * W + su;
      const float z = ideal_z[j];
      if (!(z > 0.0f)) continue;
      const int level = cos_level(ideal_cos[j]);
      if (too_oblique[level]) continue;
      const float inv_z = 1.0f / z;

      // Axial noise, then disparity quantisation; the Nguyen sigma already includes the
      // quantisation's share, so only the rest is added before quantising.
      const float dz = z - noise_c;
      const float sigma =
          noise_a + noise_b * dz * dz + noise_g * std::sqrt(inv_z) * grazing_factor[level];
      const float step = z * z * inv_sfb;
      const float sigma_added = std::sqrt(std::max(sigma * sigma - step * step * (1.0f / 12.0f), 0.0f));
      float raw_exact;
      if (correlated) {
        // Noise on the disparity field: the block match of pixel i errs with its neighbours'.
        raw_exact = disparity_offset - sfb_f * inv_z + disparity_sigma_raw * disparity_noise[i];
      } else {
        const float z_noisy = z + sigma_added * g_z;
        if (!(z_noisy > 0.0f)) continue;
        raw_exact = disparity_offset - sfb_f / z_noisy;
      }
      if (raw_exact < -0.5f || raw_exact >= RgbdFrame::kNoDisparity - 0.5f) continue;
      const int raw = RoundToInt(raw_exact);
      const float z_quantised = level_depth[raw];
      if (std::isnan(z_quantised)) continue;
      raw_out[i] = static_cast<std::uint16_t>(raw);
      depth_out[i] = z_quantised;
      source_out[i] = static_cast<std::uint32_t>(j);
    }
  }
  });
}

void KinectModel::ApplyProjectorShadow(const RenderImages& depth_view,
                                       const RenderImages& projector_view,
                                       const std::vector<std::uint32_t>& source,
                                       std::vector<std::uint16_t>* raw_disparity,
                                       std::vector<float>* depth_m, int max_threads) const {
  if (params_.ideal) return;
  const int W = params_.width;
  const int H = params_.height;
  COGREC_CHECK(projector_view.width == W && projector_view.height == H,
               "projector view size mismatch");
  const std::size_t pixels = static_cast<std::size_t>(W) * H;
  COGREC_CHECK(source.size() == pixels && raw_disparity->size() == pixels &&
                   depth_m->size() == pixels,
               "projector shadow needs the unshadowed depth of the same frame");
  const float fb_f = static_cast<float>(params_.depth_focal_px * params_.baseline_m);
  const float* ideal_z = depth_view.depth_m.data();
  const float* lit_z = projector_view.depth_m.data();
  std::uint16_t* raw_out = raw_disparity->data();
  float* depth_out = depth_m->data();
  const int fill_px = params_.shadow_fill_px;
  ParallelRows(H, max_threads, [&](int, int row_begin, int row_end) {
    std::vector<std::uint8_t> shadowed_in_row(W);
    for (int v = row_begin; v < row_end; ++v) {
      const std::size_t row = static_cast<std::size_t>(v) * W;
      for (int u = 0; u < W; ++u) {
        const std::size_t i = row + u;
        shadowed_in_row[u] = 0;
        if (raw_out[i] == RgbdFrame::kNoDisparity) continue;
        // The surface point the pixel reads (its lateral jitter applied) must be the nearest
        // surface along the projector's ray. The projector is displaced along x only, so the
        // point lands on the same row, f b / z px to the left; test the two pixels around it.
        const std::uint32_t j = source[i];
        const int su = static_cast<int>(j % W), sv = static_cast<int>(j / W);
        const float z = ideal_z[j];
        const float up = su - fb_f * (1.0f / z);
        const int iu = FloorToInt(up);
        bool shadowed = iu < 0 || iu + 1 >= W;
        if (!shadowed) {
          const float* lit = lit_z + static_cast<std::size_t>(sv) * W + iu;
          const bool open_sky = lit[0] <= 0.0f || lit[1] <= 0.0f;
          shadowed = !open_sky && z > std::max(lit[0], lit[1]) + 0.005f + 0.01f * z;
        }
        if (shadowed) {
          raw_out[i] = RgbdFrame::kNoDisparity;
          depth_out[i] = kNaN;
          shadowed_in_row[u] = 1;
        }
      }
      // Shadow fill: the block match of a pixel in a shadow's far (left) half sees more of the
      // lit background in its window than of the foreground beyond the shadow, so the
      // background's reading runs on into the shadow, up to its middle and at most fill_px.
      for (int u = 1; u < W && fill_px > 0; ++u) {
        if (!shadowed_in_row[u] || shadowed_in_row[u - 1] ||
            raw_out[row + u - 1] == RgbdFrame::kNoDisparity) {
          continue;
        }
        int end = u;
        while (end < W && shadowed_in_row[end]) ++end;
        const int fill = std::min(fill_px, (end - u) / 2);
        for (int k = u; k < u + fill; ++k) {
          raw_out[row + k] = raw_out[row + u - 1];
          depth_out[row + k] = depth_out[row + u - 1];
        }
        u = end;
      }
    }
  });
}

void KinectModel::RegisterDepth(const std::vector<float>& depth_m, const RigidTransform& X_CD,
                                std::vector<float>* registered_m, int max_threads) const {
  const std::size_t pixels = static_cast<std::size_t>(params_.width) * params_.height;
  const CameraIntrinsics K_depth = depth_intrinsics();
  const CameraIntrinsics K_rgb = rgb_intrinsics();
  // The nearest depth per RGB pixel, +infinity where none lands. Bands of source rows can land
  // on the same RGB pixel, so each band keeps its own z-buffer (no atomics) and the first is
  // then the minimum of all: the result is the same however the rows are split.
  constexpr float kFar = std::numeric_limits<float>::infinity();
  const int bands = RowBandCount(params_.height, max_threads);
  registered_m->assign(pixels, kFar);
  std::vector<std::vector<float>> band_zbuffers(bands - 1, std::vector<float>(pixels, kFar));
  ParallelRows(params_.height, max_threads, [&](int band, int row_begin, int row_end) {
    float* zbuffer = band == 0 ? registered_m->data() : band_zbuffers[band - 1].data();
    ReprojectDepthRows(depth_m, K_depth, K_rgb, X_CD, row_begin, row_end, zbuffer);
  });
  float* out = registered_m->data();
  for (const std::vector<float>& zbuffer : band_zbuffers) {
    for (std::size_t i = 0; i < pixels; ++i) out[i] = std::min(out[i], zbuffer[i]);
  }
  for (std::size_t i = 0; i < pixels; ++i) {
    if (out[i] == kFar) out[i] = kNaN;
  }
  if (params_.registration_gap_fill) {
    FillRegistrationGaps(params_.width, params_.height, registered_m);
  }
}

void KinectModel::MakeRgb(const RenderImages& rgb_view, std::uint64_t seed,
                          std::vector<std::uint8_t>* rgb, int max_threads) const {
  const std::size_t pixels = static_cast<std::size_t>(params_.width) * params_.height;
  COGREC_CHECK(rgb_view.radiance_rgb.size() == 3 * pixels, "rgb view has no radiance");
  rgb->resize(3 * pixels);
  const float* radiance = rgb_view.radiance_rgb.data();

  // Auto-exposure: scale the mean luminance to the target, limited by the sensor's gain.
  double gain = 1.0;
  if (!params_.ideal) {
    double luminance_sum = 0.0;
    for (std::size_t i = 0; i < pixels; ++i) {
      const float* p = radiance + 3 * i;
      luminance_sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    }
    const double mean = luminance_sum / static_cast<double>(pixels);
    gain = std::clamp(params_.rgb_target_level / std::max(mean, 1e-6), 0.05,
                      params_.rgb_max_gain);
  }
  // The noise sigma per linear level of exposed signal (gamma_encode_ has the same levels).
  constexpr int kLevels = kRgbLevels;
  const std::uint8_t* encode = gamma_encode_.data();
  std::array<float, kLevels> sigma{};
  const double read_sigma = params_.rgb_read_noise * gain;
  for (int k = 0; k < kLevels; ++k) {
    const double signal = k / double(kLevels - 1);
    sigma[k] = params_.ideal ? 0.0f
                             : static_cast<float>(std::sqrt(params_.rgb_shot_noise *
                                                                params_.rgb_shot_noise * signal +
                                                            read_sigma * read_sigma));
  }
  auto level_of = [](float signal) {
    return static_cast<int>(std::clamp(signal, 0.0f, 1.0f) * (kLevels - 1) + 0.5f);
  };
  const std::uint64_t table_mask = gaussian_table_.size() - 1;
  const std::uint64_t frame_key = SplitMix64(seed ^ 0x5247424652414D45ull);
  const float gain_f = static_cast<float>(gain);
  std::uint8_t* out = rgb->data();
  const int W = params_.width;
  ParallelRows(params_.height, max_threads, [&](int, int row_begin, int row_end) {
    for (std::size_t i = static_cast<std::size_t>(row_begin) * W;
         i < static_cast<std::size_t>(row_end) * W; ++i) {
      // One hash gives the pixel's three channel draws.
      const std::uint64_t hash = SplitMix64(frame_key ^ i);
      for (int c = 0; c < 3; ++c) {
        const float signal = radiance[3 * i + c] * gain_f;
        const float draw = gaussian_table_[(hash >> (c * kGaussianTableBits)) & table_mask];
        out[3 * i + c] = encode[level_of(signal + sigma[level_of(signal)] * draw)];
      }
    }
  });
}

}  // namespace cogrec::sim
