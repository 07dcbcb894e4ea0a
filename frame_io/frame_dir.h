#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/rgbd_frame.h"

namespace cogrec {

// A frame directory, as `cogrec render` writes it and `cogrec recognize --frame` reads it:
//   rgb.png             8-bit RGB
//   depth.png           16-bit depth registered to rgb.png [mm], 0 = no reading
//   disparity_raw.png   16-bit raw 11-bit Kinect disparity on the depth grid, 2047 = no reading
//   depth_raw.png       16-bit depth on the depth camera's own grid [mm], 0 = no reading
//   labels.png          16-bit instance ids on the rgb grid, 0 = no object (simulated frames only)
//   cloud.pcd           organized XYZRGB in the RGB optical frame [m], NaN = no reading
//   frame.json          intrinsics, X_WC and X_WD (4 x 4 row-major), plus `metadata`
//   preview.png         for people: RGB | depth in false colour | labels (WriteFramePreview)
// The directory appears whole or not at all: it is written beside `dir` and renamed into place.
// An existing `dir` is replaced only when it holds a previous frame (a frame.json); otherwise
// InputError. `labels` may be empty.
void WriteFrameDir(const std::string& dir, const RgbdFrame& frame,
                   const std::vector<std::uint16_t>& labels, const nlohmann::json& metadata);

// Reads rgb.png, depth.png, disparity_raw.png and depth_raw.png (when present) and frame.json. Throws InputError
// naming the file and the problem.
RgbdFrame ReadFrameDir(const std::string& dir, std::vector<std::uint16_t>* labels = nullptr,
                       nlohmann::json* metadata = nullptr);

// Row-major 4 x 4 of a rigid transform, as frame.json stores poses.
nlohmann::json TransformToJson(const RigidTransform& X);
RigidTransform TransformFromJson(const nlohmann::json& j, const std::string& where);

}  // namespace cogrec
