#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/camera_intrinsics.h"
#include "core/pose.h"

namespace cogrec::hw {

// What turns a Kinect v1's raw 11-bit disparity into metric depth registered to its RGB camera:
// the same model as the test bench's Kinect (sim/kinect_params.h),
//   z [m] = subpixels * f_depth * baseline / (disparity_offset - raw),
// then a pinhole reprojection of every depth pixel into the RGB camera, nearest surface kept.
// On a live device the disparity model and the depth focal length come from the device's zero
// plane data (KinectRegistrationFromZeroPlane); on a replay, from the file a recording carries
// (kinect_registration.json, see docs/hardware.md).
struct KinectRegistration {
  // The depth (IR) camera and the RGB camera, 640 x 480 [px].
  CameraIntrinsics depth;
  CameraIntrinsics rgb;
  // The depth optical frame D in the RGB optical frame C (the Kinect: 2.5 cm along -x).
  RigidTransform X_CD = RigidTransform::Identity();
  // raw = disparity_offset - disparity_subpixels * depth.fx * baseline_m / z.
  double disparity_offset = 1090.0;
  double disparity_subpixels = 8.0;
  // IR projector to IR camera [m].
  double baseline_m = 0.075;
  // Readings outside [min_range_m, max_range_m] are dropped [m].
  double min_range_m = kKinectMinRangeM;
  double max_range_m = kKinectMaxRangeM;
  // Registered pixels that no depth sample landed on, between two readings of one surface, take
  // the nearer one (FillRegistrationGaps, core/depth_registration.h): the device's own registered
  // stream has no such gaps. A replay of `cogrec record` carries the bench's setting.
  bool fill_gaps = true;

  // Error names the field and the rule ("baseline_m: must be positive").
  bool IsValid(std::string* error) const;
  // Metric depth of one raw reading [m]; NaN for 2047, beyond the offset or out of range.
  double DepthFromRawDisparity(std::uint16_t raw) const;
  // Depth step between neighbouring raw levels at range z [m].
  double QuantisationStepM(double z_m) const;
};

// The device's zero plane data, as libfreenect's registration holds it (units as libfreenect's).
struct KinectZeroPlane {
  double dcmos_emitter_dist_cm = 7.5;
  double dcmos_rcmos_dist_cm = 2.4;
  double reference_distance_mm = 120.0;
  double reference_pixel_size_mm = 0.1042;
  double const_shift = 200.0;
};

// libfreenect's raw-to-mm conversion, z = 10 R E / (E - p (raw / 4 - const_shift - 0.375)),
// written in the form above: depth.fx = R / (2 p), baseline = E, offset = 4 E / p +
// 4 const_shift + 1.5, subpixels 8. The RGB camera is not in that data: `rgb` is taken as given
// and the RGB camera sits dcmos_rcmos_dist along +x of the depth camera.
KinectRegistration KinectRegistrationFromZeroPlane(const KinectZeroPlane& zero_plane,
                                                   const CameraIntrinsics& rgb);

// Reads a registration file (JSON, the keys as written by WriteKinectRegistration). Throws
// InputError naming the file and the key when it is missing, malformed or invalid.
KinectRegistration ReadKinectRegistration(const std::filesystem::path& file);
// Throws InputError when the file cannot be written.
void WriteKinectRegistration(const KinectRegistration& registration,
                             const std::filesystem::path& file);

// Metric depth on the depth grid [m] from raw disparity (NaN where there is no reading).
void DepthFromDisparity(const KinectRegistration& registration,
                        const std::vector<std::uint16_t>& raw_disparity,
                        std::vector<float>* depth_m);
// Depth on the depth grid [m] reprojected into the RGB camera, the nearest surface per RGB pixel;
// NaN where no depth pixel lands. Same rounding as the bench's KinectModel::RegisterDepth.
void RegisterDepthToRgb(const KinectRegistration& registration, const std::vector<float>& depth_m,
                        std::vector<float>* registered_m);

}  // namespace cogrec::hw
