#pragma once

#include <vector>

#include "recognition/cloud_io.h"

namespace cogrec::recognition {

// The classic PCL tabletop pipeline, kept only as the comparison the front end is measured
// against: RANSAC plane (pcl::SACSegmentation, 1 cm), its convex hull, the polygonal prism above
// it (1 cm .. 0.4 m), Euclidean clustering at 2 cm (clusters of 100 points or more).
struct BaselineResult {
  std::vector<int> plane_pixels;
  std::vector<std::vector<int>> clusters;  // row-major pixel indices
};

BaselineResult RunClassicPclPipeline(const OrganizedCloud& cloud);

}  // namespace cogrec::recognition
