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

// Fills the resampling gaps that forward mapping leaves in a registered depth image (width x
// height, NaN where no reading landed): where the surface is stretched from the depth camera to
// the target, a target pixel between two of its samples can receive none. A pixel without depth
// whose two neighbours along its row, or along its column, both hold depth within
// kRegistrationGapTolerance of each other (relative to the nearer) takes the nearer of them.
// Gaps at depth edges (neighbours a jump apart) and gaps without readings on both sides in a row
// or a column stay empty, so shadows, holes and the image's margins are kept. Reads the input as
// it was before any fill (the result does not depend on the order).
constexpr float kRegistrationGapTolerance = 0.02f;
void FillRegistrationGaps(int width, int height, std::vector<float>* depth_m);

}  // namespace cogrec
