#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/pose.h"
#include "recognition/cloud_io.h"
#include "recognition/contexts.h"
#include "recognition/octree.h"
#include "recognition/segmentation.h"

namespace cogrec::recognition {

// The recognition front end of one frame: contexts, an octree per context, segments per octree.
struct FrontEndParams {
  ContextParams contexts;
  OctreeParams octree;
  SegmentationParams segmentation;
  // The depth sensor (its resolution bounds the crease test; adaptive confidence reads its noise).
  SensorModelParams sensor;

  bool IsValid(std::string* error) const;
};

struct ContextSegments {
  Context context;
  Octree octree;
  std::vector<ObjectSegment> segments;
};

// X_WC: the camera in the world when known (gives gravity); intrinsics: the frame's, fitted from
// the cloud when absent. Throws InputError when params are invalid. No context found gives an
// empty result.
std::vector<ContextSegments> RunFrontEnd(const OrganizedCloud& cloud,
                                         const std::optional<RigidTransform>& X_WC,
                                         const std::optional<CameraIntrinsics>& intrinsics,
                                         const FrontEndParams& params = {});

}  // namespace cogrec::recognition
