#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"
#include "recognition/cloud_io.h"

namespace cogrec::recognition {

// Horizontal supporting planes (table tops) and the volume of interest above each (paper
// section 2.1: "RANSAC-based planar extraction for detection of contexts of interest").
struct ContextParams {
  // Points within this distance of the plane are its inliers at 1 m range [m]; the band grows with
  // the range squared beyond 1 m, as the Kinect's depth noise does.
  double inlier_distance_m = 0.012;
  // With a known camera pose: largest angle between the plane normal and gravity's up [rad].
  double max_tilt_rad = 10.0 * 3.14159265358979 / 180.0;
  // Without a pose: the camera-side normal must point up in the image by at least this much
  // (-y component in the optical frame), so that the camera looks down on the plane.
  double min_image_up_component = 0.2;
  // RANSAC runs on every sample_stride_px-th pixel of every sample_stride_px-th row.
  int sample_stride_px = 4;
  int ransac_iterations = 200;
  // A context needs at least this share of the sampled valid points.
  double min_inlier_fraction = 0.03;
  int max_contexts = 3;
  // With a known camera pose: planes whose centre lies lower than this above the world's z = 0
  // (the floor) are not contexts [m]. The floor is not where the target is searched for, and its
  // segments (table legs, wall skirting) cost time; floor obstacles are found apart from contexts.
  // 0 keeps every plane.
  double min_height_m = 0.2;
  // The volume of interest spans from the inlier band up to this height above the plane [m].
  double max_object_height_m = 0.4;
  std::uint64_t seed = 1;

  // False, with a message naming the field and the rule, when a value is out of range.
  bool IsValid(std::string* error) const;
};

// One supporting plane in the camera optical frame C [m].
struct Context {
  // Plane normal_C . p_C + offset_m = 0; normal_C is unit and points up (to the camera's side).
  Eigen::Vector3d normal_C = Eigen::Vector3d::UnitZ();
  double offset_m = 0.0;
  // In-plane frame P: origin on the plane, x and y axes in it, z = normal_C.
  Eigen::Vector3d origin_C = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_x_C = Eigen::Vector3d::UnitX();
  Eigen::Vector3d axis_y_C = Eigen::Vector3d::UnitY();
  // Convex hull of the plane's connected inliers in P's (x, y) [m], counter-clockwise.
  std::vector<Eigen::Vector2d> hull_xy_P;
  // Pixels (row-major indices) of the plane's connected inliers, full resolution.
  std::vector<int> inlier_pixels;
  // Pixels inside the volume of interest: above the inlier band, below max_object_height_m,
  // inside the hull.
  std::vector<int> voi_pixels;
  double max_object_height_m = 0.4;

  double HeightOf(const Eigen::Vector3d& p_C) const { return normal_C.dot(p_C) + offset_m; }
  // p_C in the plane frame P: (x, y) in the plane, z the height [m].
  Eigen::Vector3d ToPlaneFrame(const Eigen::Vector3d& p_C) const {
    const Eigen::Vector3d d = p_C - origin_C;
    return {axis_x_C.dot(d), axis_y_C.dot(d), normal_C.dot(d)};
  }
  bool HullContains(const Eigen::Vector2d& xy_P) const;
};

// Finds up to params.max_contexts horizontal planes, largest first. With X_WC, "horizontal" is
// measured against gravity (-z of W): planes are fitted level (through the median height of
// their inliers), must lie between params.min_height_m above the floor (W's z = 0) and 10 cm
// below the camera, and only points in that height band are sampled; without X_WC, the dominant
// plane the camera looks down on sets up, and further planes must be parallel to it. Either way
// the inliers' largest connected piece must itself fit a plane within max_tilt_rad, and half of
// its points must have a local normal within 40 degrees of the plane's (a band of wall inside a
// plane's inlier band at long range has neither). An empty result means no table was seen.
// Throws InputError when params are invalid.
std::vector<Context> FindContexts(const OrganizedCloud& cloud,
                                  const std::optional<RigidTransform>& X_WC,
                                  const ContextParams& params = {});

}  // namespace cogrec::recognition
