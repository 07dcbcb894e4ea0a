#include "frame_io/frame_dir.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/atomic_output.h"
#include "core/input_error.h"
#include "frame_io/preview.h"

namespace cogrec {
namespace fs = std::filesystem;
namespace {

nlohmann::json IntrinsicsToJson(const CameraIntrinsics& K) {
  return {{"fx", K.fx}, {"fy", K.fy}, {"cx", K.cx},
          {"cy", K.cy}, {"width", K.width}, {"height", K.height}};
}

CameraIntrinsics IntrinsicsFromJson(const nlohmann::json& j, const std::string& where) {
  CameraIntrinsics K;
  try {
    K.fx = j.at("fx").get<double>();
    K.fy = j.at("fy").get<double>();
    K.cx = j.at("cx").get<double>();
    K.cy = j.at("cy").get<double>();
    K.width = j.at("width").get<int>();
    K.height = j.at("height").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": intrinsics need fx, fy, cx, cy, width, height (" + e.what() + ")");
  }
  if (K.width <= 0 || K.height <= 0 || !(K.fx > 0) || !(K.fy > 0)) {
    throw InputError(where + ": intrinsics must have positive size and focal lengths");
  }
  return K;
}

cv::Mat ReadImage(const fs::path& path, int expected_type, const CameraIntrinsics& K) {
  if (!fs::is_regular_file(path)) throw InputError(path.string() + ": missing");
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) throw InputError(path.string() + ": not a readable image");
  if (image.type() != expected_type) {
    throw InputError(path.string() + ": wrong pixel format (expected " +
                     (expected_type == CV_16UC1 ? "16-bit single channel" : "8-bit RGB") + ")");
  }
  if (image.cols != K.width || image.rows != K.height) {
    throw InputError(path.string() + ": size " + std::to_string(image.cols) + " x " +
                     std::to_string(image.rows) + " differs from frame.json's " +
                     std::to_string(K.width) + " x " + std::to_string(K.height));
  }
  return image;
}

}  // namespace

nlohmann::json TransformToJson(const RigidTransform& X) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(X.matrix()(r, c));
    rows.push_back(row);
  }
  return rows;
}

RigidTransform TransformFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 4) throw InputError(where + ": must be a 4 x 4 matrix");
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    if (!j[r].is_array() || j[r].size() != 4) throw InputError(where + ": must be a 4 x 4 matrix");
    for (int c = 0; c < 4; ++c) {
      if (!j[r][c].is_number()) throw InputError(where + ": entries must be numbers");
      M(r, c) = j[r][c].get<double>();
    }
  }
  RigidTransform X;
  X.matrix() = M;
  return X;
}

void WriteFrameDir(const std::string& dir, const RgbdFrame& frame,
                   const std::vector<std::uint16_t>& labels, const nlohmann::json& metadata) {
  const fs::path target(dir);
  if (fs::exists(target) && !(fs::is_directory(target) && (fs::is_empty(target) ||
                                                           fs::exists(target / "frame.json")))) {
    throw InputError(dir + ": exists and is not a frame directory; choose another --out");
  }
  WriteAtomically(target, OutputKind::kDirectory, [&](const fs::path& staging) {
    const CameraIntrinsics& K = frame.rgb_intrinsics;
    const CameraIntrinsics& KD = frame.depth_intrinsics;
    const int W = K.width, H = K.height;
    cv::Mat rgb(H, W, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    WriteImage(staging / "rgb.png", bgr);

    cv::Mat depth_mm(H, W, CV_16UC1);
    pcl::PointCloud<pcl::PointXYZRGB> cloud(W, H);
    cloud.is_dense = false;
    for (int v = 0; v < H; ++v) {
      for (int u = 0; u < W; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        const float z = frame.depth_registered_m[i];
        const bool valid = std::isfinite(z) && z > 0.0f;
        depth_mm.at<std::uint16_t>(v, u) =
            valid ? static_cast<std::uint16_t>(std::min(std::lround(z * 1000.0f), 65535L)) : 0;
        pcl::PointXYZRGB& p = cloud.at(u, v);
        p.r = frame.rgb[3 * i];
        p.g = frame.rgb[3 * i + 1];
        p.b = frame.rgb[3 * i + 2];
        if (valid) {
          const Eigen::Vector3d p_C = K.Unproject(u, v, z);
          p.x = static_cast<float>(p_C.x());
          p.y = static_cast<float>(p_C.y());
          p.z = z;
        } else {
          p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
        }
      }
    }
    WriteImage(staging / "depth.png", depth_mm);
    if (!frame.raw_disparity.empty()) {
      cv::Mat raw(KD.height, KD.width, CV_16UC1,
                  const_cast<std::uint16_t*>(frame.raw_disparity.data()));
      WriteImage(staging / "disparity_raw.png", raw);
    }
    if (!frame.depth_raw_m.empty()) {
      cv::Mat raw_mm(KD.height, KD.width, CV_16UC1);
      for (std::size_t i = 0; i < frame.depth_raw_m.size(); ++i) {
        const float z = frame.depth_raw_m[i];
        raw_mm.ptr<std::uint16_t>()[i] =
            std::isfinite(z) && z > 0.0f
                ? static_cast<std::uint16_t>(std::min(std::lround(z * 1000.0f), 65535L))
                : 0;
      }
      WriteImage(staging / "depth_raw.png", raw_mm);
    }
    if (!labels.empty()) {
      cv::Mat label_image(H, W, CV_16UC1, const_cast<std::uint16_t*>(labels.data()));
      WriteImage(staging / "labels.png", label_image);
    }
    WriteFramePreview((staging / "preview.png").string(), frame, labels);
    if (pcl::io::savePCDFileBinaryCompressed((staging / "cloud.pcd").string(), cloud) != 0) {
      throw InputError((staging / "cloud.pcd").string() + ": cannot write");
    }

    nlohmann::json json = metadata;
    json["fx"] = K.fx;
    json["fy"] = K.fy;
    json["cx"] = K.cx;
    json["cy"] = K.cy;
    json["width"] = K.width;
    json["height"] = K.height;
    json["X_WC"] = TransformToJson(frame.X_WC);
    json["X_WD"] = TransformToJson(frame.X_WD);
    json["depth_intrinsics"] = IntrinsicsToJson(KD);
    json["rgb_time_s"] = frame.rgb_time_s;
    json["depth_time_s"] = frame.depth_time_s;
    std::ofstream out(staging / "frame.json");
    out << json.dump(2) << "\n";
    if (!out) throw InputError((staging / "frame.json").string() + ": cannot write");
  });
}

RgbdFrame ReadFrameDir(const std::string& dir, std::vector<std::uint16_t>* labels,
                       nlohmann::json* metadata) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw InputError(dir + ": not a directory");
  const fs::path json_path = root / "frame.json";
  std::ifstream in(json_path);
  if (!in) throw InputError(json_path.string() + ": missing");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(json_path.string() + ": invalid JSON: " + e.what());
  }
  RgbdFrame frame;
  frame.rgb_intrinsics = IntrinsicsFromJson(json, json_path.string());
  frame.depth_intrinsics = json.contains("depth_intrinsics")
                               ? IntrinsicsFromJson(json["depth_intrinsics"],
                                                    json_path.string() + ": depth_intrinsics")
                               : frame.rgb_intrinsics;
  if (!json.contains("X_WC")) throw InputError(json_path.string() + ": X_WC is missing");
  frame.X_WC = TransformFromJson(json["X_WC"], json_path.string() + ": X_WC");
  if (json.contains("X_WD")) {
    frame.X_WD = TransformFromJson(json["X_WD"], json_path.string() + ": X_WD");
  }
  // Directories written before the per-stream times have one timestamp_s for both.
  const double timestamp_s = json.value("timestamp_s", 0.0);
  frame.rgb_time_s = json.value("rgb_time_s", timestamp_s);
  frame.depth_time_s = json.value("depth_time_s", timestamp_s);

  const CameraIntrinsics& K = frame.rgb_intrinsics;
  cv::Mat bgr = ReadImage(root / "rgb.png", CV_8UC3, K);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  frame.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  cv::Mat depth_mm = ReadImage(root / "depth.png", CV_16UC1, K);
  frame.depth_registered_m.resize(depth_mm.total());
  for (std::size_t i = 0; i < depth_mm.total(); ++i) {
    const std::uint16_t mm = depth_mm.ptr<std::uint16_t>()[i];
    frame.depth_registered_m[i] =
        mm == 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(mm) * 0.001f;
  }
  if (fs::exists(root / "disparity_raw.png")) {
    cv::Mat raw = ReadImage(root / "disparity_raw.png", CV_16UC1, frame.depth_intrinsics);
    frame.raw_disparity.assign(raw.ptr<std::uint16_t>(), raw.ptr<std::uint16_t>() + raw.total());
  }
  if (fs::exists(root / "depth_raw.png")) {
    cv::Mat raw_mm = ReadImage(root / "depth_raw.png", CV_16UC1, frame.depth_intrinsics);
    frame.depth_raw_m.resize(raw_mm.total());
    for (std::size_t i = 0; i < raw_mm.total(); ++i) {
      const std::uint16_t mm = raw_mm.ptr<std::uint16_t>()[i];
      frame.depth_raw_m[i] =
          mm == 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(mm) * 0.001f;
    }
  }
  if (labels != nullptr) {
    labels->clear();
    if (fs::exists(root / "labels.png")) {
      cv::Mat label_image = ReadImage(root / "labels.png", CV_16UC1, K);
      labels->assign(label_image.ptr<std::uint16_t>(),
                     label_image.ptr<std::uint16_t>() + label_image.total());
    }
  }
  if (metadata != nullptr) *metadata = json;
  return frame;
}

}  // namespace cogrec
