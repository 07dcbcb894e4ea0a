#include "hw/kinect_registration.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "core/depth_registration.h"
#include "core/input_error.h"

namespace cogrec::hw {
namespace {

constexpr std::uint16_t kNoDisparity = 2047;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr const char* kFormat = "cogrec kinect registration 1";

nlohmann::json IntrinsicsJson(const CameraIntrinsics& K) {
  return {{"width", K.width}, {"height", K.height}, {"fx", K.fx},
          {"fy", K.fy},       {"cx", K.cx},         {"cy", K.cy}};
}

// Reads key `key` of `j` as T; the error names the file and the key path.
template <typename T>
T Get(const nlohmann::json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key)) throw InputError(where + key + ": missing");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + key + ": wrong type, got " + j.at(key).dump());
  }
}

void CheckKeys(const nlohmann::json& j, const std::set<std::string>& known,
               const std::string& where) {
  if (!j.is_object()) throw InputError(where + ": must be an object");
  for (const auto& item : j.items()) {
    if (!known.count(item.key())) throw InputError(where + item.key() + ": unknown key");
  }
}

CameraIntrinsics IntrinsicsFrom(const nlohmann::json& j, const std::string& where) {
  CheckKeys(j, {"width", "height", "fx", "fy", "cx", "cy"}, where);
  CameraIntrinsics K;
  K.width = Get<int>(j, "width", where + ".");
  K.height = Get<int>(j, "height", where + ".");
  K.fx = Get<double>(j, "fx", where + ".");
  K.fy = Get<double>(j, "fy", where + ".");
  K.cx = Get<double>(j, "cx", where + ".");
  K.cy = Get<double>(j, "cy", where + ".");
  return K;
}

bool IntrinsicsValid(const CameraIntrinsics& K, const std::string& name, std::string* error) {
  if (K.width != 640 || K.height != 480) {
    *error = name + ": must be 640 x 480 (the Kinect's medium resolution)";
    return false;
  }
  if (!(K.fx > 0.0) || !(K.fy > 0.0)) {
    *error = name + ".fx, fy: must be positive";
    return false;
  }
  return true;
}

}  // namespace

bool KinectRegistration::IsValid(std::string* error) const {
  if (!IntrinsicsValid(depth, "depth_intrinsics", error)) return false;
  if (!IntrinsicsValid(rgb, "rgb_intrinsics", error)) return false;
  if (!(baseline_m > 0.0)) {
    *error = "baseline_m: must be positive";
    return false;
  }
  if (!(disparity_subpixels > 0.0)) {
    *error = "disparity_subpixels: must be positive";
    return false;
  }
  if (!(disparity_offset > 0.0 && disparity_offset <= kNoDisparity)) {
    *error = "disparity_offset: must be in (0, 2047]";
    return false;
  }
  if (!(min_range_m > 0.0 && max_range_m > min_range_m)) {
    *error = "min_range_m, max_range_m: must be 0 < min < max";
    return false;
  }
  if (!X_CD.linear().isUnitary(1e-6)) {
    *error = "X_CD: its rotation must be orthonormal";
    return false;
  }
  return true;
}

double KinectRegistration::DepthFromRawDisparity(std::uint16_t raw) const {
  if (raw >= kNoDisparity || raw >= disparity_offset) return std::nan("");
  const double sfb = disparity_subpixels * depth.fx * baseline_m;
  const double z = sfb / (disparity_offset - raw);
  return z >= min_range_m && z <= max_range_m ? z : std::nan("");
}

double KinectRegistration::QuantisationStepM(double z_m) const {
  return z_m * z_m / (disparity_subpixels * depth.fx * baseline_m);
}

KinectRegistration KinectRegistrationFromZeroPlane(const KinectZeroPlane& zero_plane,
                                                   const CameraIntrinsics& rgb) {
  KinectRegistration r;
  const double p = zero_plane.reference_pixel_size_mm;
  r.depth.fx = r.depth.fy = zero_plane.reference_distance_mm / (2.0 * p);
  r.depth.cx = 0.5 * r.depth.width - 0.5;
  r.depth.cy = 0.5 * r.depth.height - 0.5;
  r.rgb = rgb;
  r.baseline_m = zero_plane.dcmos_emitter_dist_cm / 100.0;
  r.disparity_subpixels = 8.0;
  r.disparity_offset = 4.0 * zero_plane.dcmos_emitter_dist_cm / p + 4.0 * zero_plane.const_shift + 1.5;
  r.X_CD.translation() = Eigen::Vector3d(-zero_plane.dcmos_rcmos_dist_cm / 100.0, 0.0, 0.0);
  return r;
}

KinectRegistration ReadKinectRegistration(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read the Kinect registration file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not JSON (" + e.what() + ")");
  }
  const std::string where = file.string() + ": ";
  CheckKeys(j, {"format", "depth_intrinsics", "rgb_intrinsics", "X_CD", "disparity_offset",
                "disparity_subpixels", "baseline_m", "min_range_m", "max_range_m", "fill_gaps",
                "source"},
            where);
  if (Get<std::string>(j, "format", where) != kFormat) {
    throw InputError(where + "format: must be \"" + kFormat + "\"");
  }
  KinectRegistration r;
  r.depth = IntrinsicsFrom(j.at("depth_intrinsics"), where + "depth_intrinsics");
  r.rgb = IntrinsicsFrom(j.at("rgb_intrinsics"), where + "rgb_intrinsics");
  const auto X = Get<std::vector<double>>(j, "X_CD", where);
  if (X.size() != 16) throw InputError(where + "X_CD: must be 16 numbers (4 x 4, row-major)");
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 4; ++col) r.X_CD.matrix()(row, col) = X[4 * row + col];
  }
  r.disparity_offset = Get<double>(j, "disparity_offset", where);
  r.disparity_subpixels = Get<double>(j, "disparity_subpixels", where);
  r.baseline_m = Get<double>(j, "baseline_m", where);
  r.min_range_m = Get<double>(j, "min_range_m", where);
  r.max_range_m = Get<double>(j, "max_range_m", where);
  // Optional: files written before it was a key fill gaps, as the device does.
  if (j.contains("fill_gaps")) r.fill_gaps = Get<bool>(j, "fill_gaps", where);
  std::string error;
  if (!r.IsValid(&error)) throw InputError(where + error);
  return r;
}

void WriteKinectRegistration(const KinectRegistration& r, const std::filesystem::path& file) {
  std::vector<double> X;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) X.push_back(r.X_CD.matrix()(row, col));
  }
  const nlohmann::json j = {{"format", kFormat},
                            {"source", "cogrec"},
                            {"depth_intrinsics", IntrinsicsJson(r.depth)},
                            {"rgb_intrinsics", IntrinsicsJson(r.rgb)},
                            {"X_CD", X},
                            {"disparity_offset", r.disparity_offset},
                            {"disparity_subpixels", r.disparity_subpixels},
                            {"baseline_m", r.baseline_m},
                            {"min_range_m", r.min_range_m},
                            {"max_range_m", r.max_range_m},
                            {"fill_gaps", r.fill_gaps}};
  std::ofstream out(file);
  out << j.dump(2) << "\n";
  out.close();
  if (!out) throw InputError(file.string() + ": cannot write the Kinect registration file");
}

void DepthFromDisparity(const KinectRegistration& registration,
                        const std::vector<std::uint16_t>& raw_disparity,
                        std::vector<float>* depth_m) {
  // One table over the 2048 raw levels, in float as the bench stores them.
  std::vector<float> level_depth(kNoDisparity + 1);
  for (int raw = 0; raw <= kNoDisparity; ++raw) {
    level_depth[raw] =
        static_cast<float>(registration.DepthFromRawDisparity(static_cast<std::uint16_t>(raw)));
  }
  depth_m->resize(raw_disparity.size());
  for (std::size_t i = 0; i < raw_disparity.size(); ++i) {
    (*depth_m)[i] = raw_disparity[i] <= kNoDisparity ? level_depth[raw_disparity[i]] : kNaN;
  }
}

void RegisterDepthToRgb(const KinectRegistration& registration, const std::vector<float>& depth_m,
                        std::vector<float>* registered_m) {
  const CameraIntrinsics& Kd = registration.depth;
  const CameraIntrinsics& Kc = registration.rgb;
  COGREC_CHECK(depth_m.size() == static_cast<std::size_t>(Kd.width) * Kd.height,
               "depth image size must match the depth intrinsics");
  constexpr float kFar = std::numeric_limits<float>::infinity();
  registered_m->assign(static_cast<std::size_t>(Kc.width) * Kc.height, kFar);
  ReprojectDepthRows(depth_m, Kd, Kc, registration.X_CD, 0, Kd.height, registered_m->data());
  for (float& z : *registered_m) {
    if (z == kFar) z = kNaN;
  }
  if (registration.fill_gaps) FillRegistrationGaps(Kc.width, Kc.height, registered_m);
}

}  // namespace cogrec::hw
