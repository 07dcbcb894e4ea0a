#include "sim/kinect_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "core/input_error.h"

namespace cogrec::sim {
namespace {

constexpr int kGaussianTableBits = 16;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kHalfPi = 1.5707963267948966;

// Independent random streams drawn per pixel.
enum Stream : std::uint64_t {
  kLateralU = 1,
  kLateralV = 2,
  kAxial = 3,
  kRed = 4,
  kGreen = 5,
  kBlue = 6
};

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

KinectModel::KinectModel(const KinectParams& params) : params_(params) {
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
                            std::vector<float>* depth_m) const {
  const int W = params_.width;
  const int H = params_.height;
  COGREC_CHECK(depth_view.width == W && depth_view.height == H, "depth view size mismatch");
  COGREC_CHECK(projector_view.width == W && projector_view.height == H,
               "projector view size mismatch");
  const std::size_t pixels = static_cast<std::size_t>(W) * H;
  raw_disparity->assign(pixels, RgbdFrame::kNoDisparity);
  depth_m->assign(pixels, kNaN);

  const CameraIntrinsics K = depth_intrinsics();
  const double f = params_.depth_focal_px;
  const double b = params_.baseline_m;
  const double min_range = params_.MinRangeM();
  const double max_range = params_.MaxRangeM();
  const double max_theta = params_.max_incidence_deg * M_PI / 180.0;
  const std::uint64_t table_mask = gaussian_table_.size() - 1;
  const std::uint64_t frame_key = SplitMix64(seed);
  auto gaussian = [&](Stream stream, std::size_t i) {
    return gaussian_table_[SplitMix64(frame_key ^ (stream << 56) ^ i) & table_mask];
  };

  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      if (params_.ideal) {
        const float z = depth_view.depth_m[i];
        if (z > 0.0f) {
          (*depth_m)[i] = z;
          (*raw_disparity)[i] = RawDisparityFromDepth(z);
        }
        continue;
      }
      // Lateral noise: the reading comes from a jittered neighbour, which frays depth edges.
      int su = u, sv = v;
      {
        const float z0 = depth_view.depth_m[i];
        const double theta0 =
            z0 > 0.0f ? std::acos(std::clamp<double>(depth_view.cos_incidence[i], 0.0, 1.0))
                      : 0.0;
        const double sigma_px = params_.lateral_noise_a_px +
                                params_.lateral_noise_b_px * theta0 /
                                    std::max(kHalfPi - theta0, 1e-3);
        su = std::clamp(u + static_cast<int>(std::lround(sigma_px * gaussian(kLateralU, i))), 0,
                        W - 1);
        sv = std::clamp(v + static_cast<int>(std::lround(sigma_px * gaussian(kLateralV, i))), 0,
                        H - 1);
      }
      const std::size_t j = static_cast<std::size_t>(sv) * W + su;
      const double z = depth_view.depth_m[j];
      if (!(z > 0.0)) continue;
      const double theta = std::acos(std::clamp<double>(depth_view.cos_incidence[j], 0.0, 1.0));
      if (theta > max_theta) continue;

      // Projector shadow: the surface point must be lit by the projector, i.e. be the nearest
      // surface along the projector's ray (a shadow-map test over the 2x2 footprint).
      const Eigen::Vector3d p_D = K.Unproject(su, sv, z);
      const Eigen::Vector3d p_P = p_D - Eigen::Vector3d(b, 0.0, 0.0);
      if (p_P.z() <= 0.0) continue;
      const double up = f * p_P.x() / p_P.z() + K.cx;
      const double vp = f * p_P.y() / p_P.z() + K.cy;
      const int iu = static_cast<int>(std::floor(up));
      const int iv = static_cast<int>(std::floor(vp));
      if (iu < 0 || iv < 0 || iu + 1 >= W || iv + 1 >= H) continue;
      float lit_depth = 0.0f;
      bool open_sky = false;
      for (int dv = 0; dv <= 1; ++dv) {
        for (int du = 0; du <= 1; ++du) {
          const float zp = projector_view.depth_m[static_cast<std::size_t>(iv + dv) * W + iu + du];
          if (zp <= 0.0f) open_sky = true;
          lit_depth = std::max(lit_depth, zp);
        }
      }
      const double bias = 0.005 + 0.01 * p_P.z();
      if (!open_sky && p_P.z() > lit_depth + bias) continue;

      // Axial noise, then disparity quantisation; the Nguyen sigma already includes the
      // quantisation's share, so only the rest is added before quantising.
      const double sigma = AxialNoiseM(z, theta);
      const double step = QuantisationStepM(z);
      const double sigma_added = std::sqrt(std::max(sigma * sigma - step * step / 12.0, 0.0));
      const double z_noisy = z + sigma_added * gaussian(kAxial, i);
      const std::uint16_t raw = RawDisparityFromDepth(z_noisy);
      if (raw == RgbdFrame::kNoDisparity) continue;
      const double z_quantised = DepthFromRawDisparity(raw);
      if (z_quantised < min_range || z_quantised > max_range) continue;
      (*raw_disparity)[i] = raw;
      (*depth_m)[i] = static_cast<float>(z_quantised);
    }
  }
}

void KinectModel::RegisterDepth(const std::vector<float>& depth_m, const RigidTransform& X_CD,
                                std::vector<float>* registered_m) const {
  const int W = params_.width;
  const int H = params_.height;
  const CameraIntrinsics K_depth = depth_intrinsics();
  const CameraIntrinsics K_rgb = rgb_intrinsics();
  registered_m->assign(static_cast<std::size_t>(W) * H, kNaN);
  const Eigen::Matrix3d R = X_CD.linear();
  const Eigen::Vector3d t = X_CD.translation();
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const float z = depth_m[static_cast<std::size_t>(v) * W + u];
      if (!(z > 0.0f)) continue;
      const Eigen::Vector3d p_C = R * K_depth.Unproject(u, v, z) + t;
      if (p_C.z() <= 0.0) continue;
      const int ur = static_cast<int>(std::lround(K_rgb.fx * p_C.x() / p_C.z() + K_rgb.cx));
      const int vr = static_cast<int>(std::lround(K_rgb.fy * p_C.y() / p_C.z() + K_rgb.cy));
      if (ur < 0 || vr < 0 || ur >= W || vr >= H) continue;
      float& target = (*registered_m)[static_cast<std::size_t>(vr) * W + ur];
      const float z_rgb = static_cast<float>(p_C.z());
      if (std::isnan(target) || z_rgb < target) target = z_rgb;
    }
  }
}

void KinectModel::MakeRgb(const RenderImages& rgb_view, std::uint64_t seed,
                          std::vector<std::uint8_t>* rgb) const {
  const std::size_t pixels = static_cast<std::size_t>(params_.width) * params_.height;
  COGREC_CHECK(rgb_view.radiance_rgb.size() == 3 * pixels, "rgb view has no radiance");
  rgb->resize(3 * pixels);

  // Auto-exposure: scale the mean luminance to the target, limited by the sensor's gain.
  double gain = 1.0;
  if (!params_.ideal) {
    double luminance_sum = 0.0;
    for (std::size_t i = 0; i < pixels; ++i) {
      const float* p = &rgb_view.radiance_rgb[3 * i];
      luminance_sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    }
    const double mean = luminance_sum / static_cast<double>(pixels);
    gain = std::clamp(params_.rgb_target_level / std::max(mean, 1e-6), 0.05,
                      params_.rgb_max_gain);
  }
  // Gamma encoding through a table: 4096 linear levels to 8 bits.
  constexpr int kLevels = 4096;
  std::array<std::uint8_t, kLevels> encode{};
  for (int k = 0; k < kLevels; ++k) {
    encode[k] = static_cast<std::uint8_t>(
        std::lround(255.0 * std::pow(k / double(kLevels - 1), 1.0 / params_.rgb_gamma)));
  }
  const std::uint64_t table_mask = gaussian_table_.size() - 1;
  const std::uint64_t frame_key = SplitMix64(seed ^ 0x5247424652414D45ull);
  const double read_sigma = params_.rgb_read_noise * gain;
  const double shot_variance = params_.rgb_shot_noise * params_.rgb_shot_noise;
  for (std::size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < 3; ++c) {
      double signal = rgb_view.radiance_rgb[3 * i + c] * gain;
      if (!params_.ideal) {
        const double sigma =
            std::sqrt(shot_variance * std::max(signal, 0.0) + read_sigma * read_sigma);
        const std::uint64_t stream = kRed + c;
        signal += sigma * gaussian_table_[SplitMix64(frame_key ^ (stream << 56) ^ i) & table_mask];
      }
      const int level = static_cast<int>(std::clamp(signal, 0.0, 1.0) * (kLevels - 1) + 0.5);
      (*rgb)[3 * i + c] = encode[level];
    }
  }
}

}  // namespace cogrec::sim
