#include "sensor_stats/depth_sources.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/input_error.h"
#include "frame_io/frame_dir.h"
#include "recognition/cloud_io.h"

namespace cogrec::sensor_stats {
namespace {

namespace fs = std::filesystem;

bool IsFrameDir(const fs::path& path) {
  return fs::is_directory(path) && fs::is_regular_file(path / "frame.json");
}

}  // namespace

std::vector<std::string> DepthSources(const std::string& path) {
  const fs::path root(path);
  if (fs::is_regular_file(root) || IsFrameDir(root)) return {path};
  if (!fs::is_directory(root)) throw InputError(path + ": no such file or folder");
  std::vector<std::string> sources;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    if (IsFrameDir(it->path())) {
      sources.push_back(it->path().string());
      it.disable_recursion_pending();
    } else if (it->is_regular_file() && it->path().extension() == ".pcd" &&
               it->path().filename() != "cloud.pcd") {
      sources.push_back(it->path().string());
    }
  }
  if (sources.empty()) {
    throw InputError(path + ": the folder holds no .pcd file or frame directory");
  }
  std::sort(sources.begin(), sources.end());
  return sources;
}

DepthImage LoadDepthImage(const std::string& source) {
  DepthImage image;
  image.source = source;
  if (IsFrameDir(source)) return DepthImageFromFrame(ReadFrameDir(source), source);
  const recognition::OrganizedCloud cloud = recognition::LoadOrganizedPcd(source);
  try {
    image.intrinsics = recognition::FitIntrinsics(cloud);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  image.depth_m.resize(cloud.size());
  for (int i = 0; i < cloud.size(); ++i) image.depth_m[i] = cloud.p_C[i].z();
  return image;
}

DepthImage DepthImageFromFrame(const RgbdFrame& frame, const std::string& source) {
  DepthImage image;
  image.source = source;
  image.intrinsics = frame.rgb_intrinsics;
  image.depth_m.resize(frame.depth_registered_m.size());
  for (std::size_t i = 0; i < image.depth_m.size(); ++i) {
    const float z = frame.depth_registered_m[i];
    image.depth_m[i] =
        z > 0.0f ? static_cast<float>(std::lround(z * 1000.0f)) * 0.001f : std::nanf("");
  }
  return image;
}

}  // namespace cogrec::sensor_stats
