#pragma once

#include <vector>

#include "core/camera_intrinsics.h"
#include "core/pose.h"

namespace cogrec {

// Moves rows [row_begin, row_end) of a metric depth image on the depth camera's grid (K_depth)
// into a camera T (K_target, the depth frame D at X_TD) and keeps the nearest z per T pixel in
// `zbuffer` (K_target.width x height values; +infinity where nothing has landed yet). Pixels with
// no reading (NaN or <= 0) are skipped; a point lands on the pixel its projection rounds to (half
// away from zero). The bench's Kinect and the hardware driver register depth to RGB with it.
void ReprojectDepthRows(const std::vector<float>& depth_m, const CameraIntrinsics& K_depth,
                        const CameraIntrinsics& K_target, const RigidTransform& X_TD,
                        int row_begin, int row_end, float* zbuffer);

}  // namespace cogrec
