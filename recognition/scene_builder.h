#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/camera_intrinsics.h"
#include "core/pose.h"
#include "core/scene_observation.h"
#include "recognition/cloud_io.h"
#include "recognition/front_end.h"
#include "recognition/occlusion_boundary.h"

namespace cogrec::recognition {

// What the search gets from one look (paper section 3.3): contexts and object boxes in W.

// The frame used as W when the camera pose is unknown (a PCD capture): the camera frame levelled
// by the table, since there is no gravity to go by. Origin: the camera centre dropped onto the
// context's plane; z: the plane's normal (up); x: the camera's x projected onto the plane;
// y = z x x. The context's height is then 0 and the camera stands at its height above the
// table. Returns X_WC.
RigidTransform LevelledCameraFrame(const Context& context);

// A segment as an upright box in W [m, rad].
struct ObjectBox {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  double width_m = 0.0;   // along yaw_rad
  double depth_m = 0.0;   // across it
  double height_m = 0.0;  // from the context's plane to the top (RankedTop of its cells)
  double yaw_rad = 0.0;   // of the width axis from W's x, in [-pi/4, pi/4)
};

// Width, depth and yaw from the minimum-area rectangle of the segment's cell means projected on
// W's xy plane; height from the context's plane to the top as the geometric features take it
// (the third-highest cell mean, RankedTop); the centre is the
// rectangle's centre, half the height above the plane. W's z must be (near) the context's up.
ObjectBox FitObjectBox(const Octree& octree, const Context& context, const ObjectSegment& segment,
                       const RigidTransform& X_WC);

// The context in W: plane, height of its centre above W's z = 0, hull and the seen surface (its
// inlier points dropped onto the plane, one per occupied square centimetre).
ContextObservation ObserveContext(const OrganizedCloud& cloud, const Context& context, int id,
                                  const RigidTransform& X_WC);

// Contexts are numbered 1, 2, ... in front_end's order, objects 1, 2, ... over all contexts'
// segments in order (the k of segments.png). occlusion[c][s] belongs to front_end[c].segments[s].
// best_match, best_posterior and target_posterior are left empty / 0 (no object models yet).
// illumination: the frame's, 0 dark .. 1 well lit (FrameEnvironment, adaptive_confidence.h).
SceneObservation BuildSceneObservation(
    const OrganizedCloud& cloud, const std::vector<ContextSegments>& front_end,
    const std::vector<std::vector<SegmentOcclusion>>& occlusion, const RigidTransform& X_WC,
    const CameraIntrinsics& intrinsics, double illumination);

}  // namespace cogrec::recognition
