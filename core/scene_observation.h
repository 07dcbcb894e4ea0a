#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera_intrinsics.h"
#include "core/pose.h"

namespace cogrec {

// What recognition shares with the search after one look (paper section 3.3). World frame W,
// metres, radians.

// A supporting surface (table top) found in the frame.
struct ContextObservation {
  int id = 0;
  // Plane n . p + d = 0 in W, n pointing up.
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
  double offset_m = 0.0;
  double height_m = 0.0;  // of the plane above the floor
  // Convex hull of the surface's points, projected on the floor plane, counter-clockwise.
  std::vector<Eigen::Vector2d> hull_xy_W;
  // The surface's own points as seen, projected on the plane (x, y in W), thinned to about one
  // per square centimetre: where the camera saw bare table.
  std::vector<Eigen::Vector2d> seen_surface_xy_W;
};

// A segmented object, as the box the search reasons with.
struct ObservedObject {
  int id = 0;          // k of the recognizer's output (segments.png value)
  int context_id = 0;  // the context it stands on
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();  // box centre
  double width_m = 0.0;   // along the box's x (yaw_rad from W's x)
  double depth_m = 0.0;   // along the box's y
  double height_m = 0.0;  // from the context up
  double yaw_rad = 0.0;
  int point_count = 0;
  std::string best_match;        // catalogue object with the highest posterior
  double best_posterior = 0.0;
  double target_posterior = 0.0;  // posterior that this is the searched target
  // Whether the errand follows it up as possibly the target: the belief gives its cells its
  // target posterior as their mass. Otherwise it is registered as "not the target", and its
  // cells keep a share of their probability that its target posterior sets (search/belief_update.h).
  bool candidate = false;
  bool occluded = false;          // has occlusion boundary cells
};

struct SceneObservation {
  RigidTransform X_WC = RigidTransform::Identity();  // the camera that looked
  CameraIntrinsics intrinsics;
  std::vector<ContextObservation> contexts;
  std::vector<ObservedObject> objects;
  // Background cells that border an occluding foreground (paper Fig. 3), cell centres in W.
  std::vector<Eigen::Vector3d> occlusion_boundary_cells_W;
  // Floor-level obstacles seen in the depth frame (anything between a few centimetres above the
  // floor and the robot's height), one point per occupied 5 cm floor cell, (x, y) in W.
  std::vector<Eigen::Vector2d> floor_obstacles_xy_W;
  // Illumination level measured from the frame, 0 (dark) .. 1 (well lit).
  double illumination = 1.0;
};

}  // namespace cogrec
