#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera_intrinsics.h"
#include "core/rgbd_frame.h"

namespace cogrec::recognition {

// An organized point cloud in the camera optical frame C (x right, y down, z forward) [m]:
// one point per pixel, row-major, row 0 at the top. A pixel without a reading has NaN xyz and
// keeps its colour.
struct OrganizedCloud {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> p_C;  // width * height points [m]; NaN = no reading
  std::vector<std::uint8_t> rgb;     // 3 bytes a pixel

  int size() const { return width * height; }
  // A reading with positive depth (NaN and zero depths are "no reading").
  bool IsValid(int i) const { return p_C[i].z() > 0.0f; }
};

// Readings no depth sensor gives: positive depth with a coordinate that is not finite or a point
// farther than kFarthestReadingM. Only a file makes them (a PCD holds any float); the recognizer
// and the front end take them as no reading (fuzz/recognizer_fuzz found 1e30 m readings
// undefined downstream and a table lost to them).
inline constexpr float kFarthestReadingM = 100.0f;
// The cloud to work on: `input` itself, or, when it holds such readings, a copy in `*cleaned` with
// them set to NaN. Throws InputError unless p_C holds width * height points and rgb 3 bytes each.
const OrganizedCloud& PlausibleCloud(const OrganizedCloud& input,
                                     std::optional<OrganizedCloud>* cleaned);

// Loads an organized PCD (ascii, binary or binary_compressed) with float fields x y z and a
// packed rgb (float) or rgba (uint32) field; other fields (label, normals...) are ignored.
// Throws InputError with one line naming the file when it is missing or unreadable, not
// organized, not 640 x 480, or has no colour.
OrganizedCloud LoadOrganizedPcd(const std::string& path);

// One unsigned per-pixel field of an organized PCD (such as the ground-truth `label` of mOSD),
// row-major. Throws InputError as LoadOrganizedPcd does, or when the field is missing or is not
// a 4-byte unsigned integer.
std::vector<std::uint32_t> LoadPcdUintField(const std::string& path, const std::string& field);

// Pinhole intrinsics fitted by least squares to the valid points of an organized cloud
// (u = fx x / z + cx, v = fy y / z + cy). Throws InputError when fewer than 100 points are valid.
CameraIntrinsics FitIntrinsics(const OrganizedCloud& cloud);

// The registered depth of a frame unprojected with its rgb_intrinsics. Throws InputError when the
// image sizes disagree with the intrinsics.
OrganizedCloud CloudFromFrame(const RgbdFrame& frame);

}  // namespace cogrec::recognition
