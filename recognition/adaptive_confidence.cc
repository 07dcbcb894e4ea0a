#include "recognition/adaptive_confidence.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/input_error.h"

namespace cogrec::recognition {
namespace {

// Noise bins over the linear level m in [0, kMaxBinLevel); brighter pairs are left out (the
// read part is then a small share of the noise, and codes near 255 clip).
constexpr int kNoiseBins = 16;
constexpr double kMaxBinLevel = 0.8;
constexpr int kMinPairsPerBin = 400;
// Codes this close to 0 or 255 may be clipped: their noise is cut.
constexpr int kClipMargin = 2;
// The median of |N(0, sigma_d^2)| is kMadToSigma sigma_d (sigma_d = sqrt(2) sigma of a pixel).
constexpr double kMadToSigma = 0.6744897501960817;
// Differences beyond this many of their sigmas are texture or edges; a normal variable keeps
// kClippedVarianceShare of its variance inside +-3 sigma.
constexpr double kClipSigmas = 3.0;
constexpr double kClippedVarianceShare = 0.97333;

// Linear level of each 8-bit code.
std::array<double, 256> DecodeTable(double gamma) {
  std::array<double, 256> table{};
  for (int v = 0; v < 256; ++v) table[v] = std::pow(v / 255.0, gamma);
  return table;
}

// Linear size of one code step at linear level m.
double CodeStep(double m, double gamma) {
  return gamma / 255.0 * std::pow(std::max(m, 1e-6), (gamma - 1.0) / gamma);
}

// Weighted median of (value, weight) pairs; 0 for none.
double WeightedMedian(std::vector<std::pair<double, double>> samples) {
  if (samples.empty()) return 0.0;
  std::sort(samples.begin(), samples.end());
  double total = 0.0;
  for (const auto& s : samples) total += s.second;
  double acc = 0.0;
  for (const auto& s : samples) {
    acc += s.second;
    if (acc >= 0.5 * total) return s.first;
  }
  return samples.back().first;
}

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

}  // namespace

bool AdaptiveConfidenceParams::IsValid(std::string* error) const {
  if (!(reference_radiance > 0.0)) return Fail(error, "reference_radiance: must be positive");
  if (noise_row_stride < 1) return Fail(error, "noise_row_stride: must be at least 1 row");
  if (!(dark_illumination >= 0.0 && dark_illumination < full_illumination &&
        full_illumination <= 1.0)) {
    return Fail(error,
                "dark_illumination, full_illumination: must satisfy 0 <= dark < full <= 1");
  }
  if (!(colour_stable_sigmas >= 0.0)) return Fail(error, "colour_stable_sigmas: must be >= 0");
  if (!(full_colour_separation > 0.0 && full_colour_separation <= 1.0)) {
    return Fail(error, "full_colour_separation: must be in (0, 1]");
  }
  if (!(geometric_free_noise_cells >= 0.0)) {
    return Fail(error, "geometric_free_noise_cells: must be >= 0 (cells)");
  }
  if (!(geometric_half_noise_cells > 0.0)) {
    return Fail(error, "geometric_half_noise_cells: must be positive (cells)");
  }
  return true;
}

FrameEnvironment MeasureFrameEnvironment(const OrganizedCloud& cloud,
                                         const SensorModelParams& sensor,
                                         const AdaptiveConfidenceParams& params) {
  std::string error;
  if (!sensor.IsValid(&error)) throw InputError("SensorModelParams: " + error);
  if (!params.IsValid(&error)) throw InputError("AdaptiveConfidenceParams: " + error);
  FrameEnvironment out;
  const int n = cloud.size();
  if (n == 0 || cloud.rgb.size() != 3 * static_cast<std::size_t>(n)) return out;
  const std::array<double, 256> linear = DecodeTable(sensor.rgb_gamma);

  // Mean linear luma (Rec. 709 weights, as auto-exposure meters it).
  double luma_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const std::uint8_t* p = &cloud.rgb[3 * static_cast<std::size_t>(i)];
    luma_sum += 0.2126 * linear[p[0]] + 0.7152 * linear[p[1]] + 0.0722 * linear[p[2]];
  }
  out.mean_level = luma_sum / n;

  // Horizontal neighbours per channel, counted by their two codes: every statistic below
  // depends on the codes alone, so a 256 x 256 table replaces a list of some 460k differences.
  std::vector<int> pair_count(256 * 256, 0);
  for (int row = 0; row < cloud.height; row += params.noise_row_stride) {
    const std::uint8_t* line = &cloud.rgb[3 * static_cast<std::size_t>(row) * cloud.width];
    for (int i = 0; i + 3 < 3 * cloud.width; ++i) ++pair_count[256 * line[i] + line[i + 3]];
  }
  // |a - b| in linear units and how often it occurs, binned by the pair's mean linear level.
  std::vector<std::vector<std::pair<float, int>>> bins(kNoiseBins);
  for (int a = kClipMargin; a <= 255 - kClipMargin; ++a) {
    for (int b = kClipMargin; b <= 255 - kClipMargin; ++b) {
      const int count = pair_count[256 * a + b];
      if (count == 0) continue;
      const double m = 0.5 * (linear[a] + linear[b]);
      const int bin = static_cast<int>(m / kMaxBinLevel * kNoiseBins);
      if (bin >= kNoiseBins) continue;
      bins[bin].emplace_back(static_cast<float>(std::abs(linear[a] - linear[b])), count);
    }
  }

  // Per bin, (read g)^2 = sigma^2 - shot^2 m - step^2 / 12; weighted by how precisely the bin
  // tells the read part (many pairs, low total noise).
  const double shot2 = sensor.rgb_shot_noise * sensor.rgb_shot_noise;
  const double read2 = sensor.rgb_read_noise * sensor.rgb_read_noise;
  std::vector<std::pair<double, double>> gain2;
  for (int k = 0; k < kNoiseBins; ++k) {
    std::vector<std::pair<float, int>>& d = bins[k];
    int pairs = 0;
    for (const auto& [x, count] : d) pairs += count;
    if (pairs < kMinPairsPerBin) continue;
    out.noise_pairs += pairs;
    // The median difference: the (pairs / 2)-th smallest, counting from 0.
    std::sort(d.begin(), d.end());
    float median = d.back().first;
    for (int seen = 0; const auto& [x, count] : d) {
      seen += count;
      if (seen > pairs / 2) {
        median = x;
        break;
      }
    }
    // The median of 8-bit differences moves in whole code steps: it only sets the clip, and the
    // clipped second moment (continuous, quantisation adding step^2 / 12) gives the variance.
    const double clip = kClipSigmas * median / kMadToSigma;
    double sum2 = 0.0;
    int kept = 0;
    for (const auto& [x, count] : d) {
      if (x > clip) continue;
      sum2 += static_cast<double>(count) * x * x;
      kept += count;
    }
    if (kept == 0) continue;
    const double m = (k + 0.5) * kMaxBinLevel / kNoiseBins;
    const double step = CodeStep(m, sensor.rgb_gamma);
    const double var = 0.5 * sum2 / kept / kClippedVarianceShare;
    const double g2 = std::max(0.0, var - shot2 * m - step * step / 12.0) / read2;
    gain2.emplace_back(g2, static_cast<double>(pairs) / (var * var + 1e-18));
  }
  if (!gain2.empty()) out.gain = std::max(std::sqrt(WeightedMedian(std::move(gain2))), 0.05);
  out.illumination =
      std::clamp(out.mean_level / out.gain / params.reference_radiance, 0.0, 1.0);
  return out;
}

ObjectEnvironment MeasureObjectEnvironment(const OrganizedCloud& cloud,
                                           const ObjectSegment& segment,
                                           const FrameEnvironment& frame,
                                           const SensorModelParams& sensor,
                                           const AdaptiveConfidenceParams& params,
                                           const ColourFeatureParams& colour) {
  ObjectEnvironment out;
  if (segment.pixels.empty()) return out;
  std::vector<float> z;
  z.reserve(segment.pixels.size());
  for (int i : segment.pixels) {
    if (cloud.IsValid(i)) z.push_back(cloud.p_C[i].z());
  }
  if (!z.empty()) {
    auto mid = z.begin() + z.size() / 2;
    std::nth_element(z.begin(), mid, z.end());
    out.distance_m = *mid;
  }
  out.depth_noise_m = sensor.AxialNoiseM(out.distance_m);

  // HSV value v = max / 255 and saturation s = (max - min) / max; a code's noise sigma from the
  // sensor model at the estimated gain, the saturation's about sqrt(2) sigma / max. Both depend
  // on the pixel's largest code alone: one table of each over the 256 codes.
  const double gamma = sensor.rgb_gamma;
  const double read = sensor.rgb_read_noise * frame.gain;
  std::array<double, 256> sigma_v{}, sigma_s{};
  for (int hi = 0; hi < 256; ++hi) {
    const double v = hi / 255.0;
    const double m = std::pow(std::max(v, 1e-3), gamma);
    const double sigma_linear =
        std::sqrt(sensor.rgb_shot_noise * sensor.rgb_shot_noise * m + read * read);
    sigma_v[hi] = sigma_linear / CodeStep(m, gamma) / 255.0;
    sigma_s[hi] = std::sqrt(2.0) * sigma_v[hi] / std::max(v, 1.0 / 255.0);
  }
  const double k = params.colour_stable_sigmas;
  double saturation_sum = 0.0;
  int stable = 0;
  for (int i : segment.pixels) {
    const std::uint8_t* p = &cloud.rgb[3 * static_cast<std::size_t>(i)];
    const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
    const double v = hi / 255.0;
    const double s = hi > 0 ? static_cast<double>(hi - lo) / hi : 0.0;
    saturation_sum += s;
    // Dark pixels are achromatic whatever their saturation; bright ones by their saturation.
    if (v + k * sigma_v[hi] < colour.min_value) {
      ++stable;
    } else if (v - k * sigma_v[hi] >= colour.min_value &&
               std::abs(s - colour.min_saturation) >= k * sigma_s[hi]) {
      ++stable;
    }
  }
  const double count = static_cast<double>(segment.pixels.size());
  out.mean_saturation = saturation_sum / count;
  out.colour_separation = stable / count;
  return out;
}

std::array<double, kFeatureCount> EnvironmentConfidence(const FrameEnvironment& frame,
                                                        const ObjectEnvironment& object,
                                                        double cell_size_m,
                                                        const AdaptiveConfidenceParams& params) {
  std::array<double, kFeatureCount> confidence;
  confidence.fill(1.0);
  if (!params.enabled) return confidence;
  COGREC_CHECK(cell_size_m > 0.0, "cell size must be positive");
  const double excess =
      std::max(0.0, object.depth_noise_m / cell_size_m - params.geometric_free_noise_cells) /
      params.geometric_half_noise_cells;
  const double geometric = 1.0 / (1.0 + excess * excess);
  for (int f = 0; f < kGeometricFeatureCount; ++f) confidence[f] = geometric;
  const double light = std::clamp((frame.illumination - params.dark_illumination) /
                                      (params.full_illumination - params.dark_illumination),
                                  0.0, 1.0);
  confidence[static_cast<int>(Feature::kSift)] = light;
  confidence[static_cast<int>(Feature::kColour)] =
      light * std::clamp(object.colour_separation / params.full_colour_separation, 0.0, 1.0);
  return confidence;
}

}  // namespace cogrec::recognition
