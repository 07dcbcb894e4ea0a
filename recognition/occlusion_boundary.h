#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/camera_intrinsics.h"
#include "recognition/cloud_io.h"
#include "recognition/contexts.h"
#include "recognition/octree.h"
#include "recognition/segmentation.h"

namespace cogrec::recognition {

// Occlusion boundary cells (paper section 2.4, Fig. 3) and what they do to each feature.
//
// A background cell b (a cell of the segment) and a foreground point f lie on one line of sight
// from the camera centre when d1, the distance from f to the 3D line camera -> b, is at most
// sqrt(2) cell sizes; f occludes b when it is also nearer the camera along that line and d2 =
// |f - b| is at least 2 cell sizes. b is then an occlusion boundary cell (OBC).
//
// The procedure on an organized cloud (exact in 3D, fast in the image):
//  1. The segment's silhouette pixels are its pixels with a 4-neighbour outside its mask.
//  2. From each silhouette pixel, walk outward in the 8 image directions to the first measured
//     pixel that is not the segment's, at most search_radius_px measured steps away.
//  3. Unknown pixels (NaN or zero depth: projector shadow, dropout) on the way are neither
//     foreground nor evidence of visibility: the walk crosses at most max_unknown_gap_px of them,
//     and the object's surface is assumed to continue under them at b's range, so d1 and d2 are
//     measured from the point at b's range on the last unknown pixel's ray. A shadow with nothing
//     nearer beyond it never makes an OBC.
//  4. A measured pixel within support_band_cells cell sizes of the context's plane is the table
//     the object stands on and never occludes it.
//  5. b is the mean position of the silhouette pixel's octree cell; f is the measured point. The
//     d1 / d2 rule above decides, with d2 also above the depth noise (noise_gap_at_1m_m).
struct OcclusionParams {
  // Measured pixels looked at outward from a silhouette pixel, in each direction [px].
  int search_radius_px = 3;
  // Unknown (no-depth) pixels crossed on the way [px].
  int max_unknown_gap_px = 8;
  // Points below this many cell sizes above the context are its surface, not occluders.
  double support_band_cells = 2.0;
  // Beyond the paper's d2 >= 2 cells, f must be nearer than b by this much at 1 m range,
  // growing with the range squared as the Kinect's depth noise does (about 3 sigma) [m]. At
  // table range the paper's rule decides; far away, noise alone makes no OBC.
  double noise_gap_at_1m_m = 0.006;

  // False, with a message naming the field and the rule, when a value is out of range.
  bool IsValid(std::string* error) const;
};

// The paper's line-of-sight distances for a background point b_C and a foreground point f_C,
// camera at the origin of C [m].
struct LineOfSight {
  double d1_m = 0.0;     // from f to the line camera -> b
  double d2_m = 0.0;     // |f - b|
  bool nearer = false;   // f projects on the line nearer the camera than b
};
LineOfSight MeasureLineOfSight(const Eigen::Vector3d& b_C, const Eigen::Vector3d& f_C);

// d1 <= sqrt(2) cell_size_m, d2 >= 2 cell_size_m and f nearer than b.
bool IsOcclusionBoundary(const LineOfSight& los, double cell_size_m);

// Where an occlusion sits, as seen from the camera: the image direction from the object toward
// its occluder.
enum class ImageSide { kLeft = 0, kRight = 1, kTop = 2, kBottom = 3 };
inline constexpr int kImageSideCount = 4;
// Layers of the object by height above its context: bottom third, middle, top third.
enum class Layer { kBottom = 0, kMiddle = 1, kTop = 2 };
inline constexpr int kLayerCount = 3;
std::string_view ToString(ImageSide side);
std::string_view ToString(Layer layer);

struct OcclusionBoundaryCell {
  int cell = 0;                                         // octree cell index of b
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();        // b's mean position [m]
  Eigen::Vector3d occluder_C = Eigen::Vector3d::Zero(); // one foreground point f [m]
  double d1_m = 0.0;
  double d2_m = 0.0;
  // Id of the occluding segment in the same context, 0 when the occluder is another surface.
  int occluder_segment_id = 0;
  ImageSide side = ImageSide::kLeft;
  Layer layer = Layer::kMiddle;
  double height_m = 0.0;  // of b above the context
};

// How much of each part of the object's outline borders an occluder. A fraction is the share
// of the silhouette cells on that side (or in that layer) that are OBCs, 0..1; 0 when the side
// has no silhouette cells.
struct OcclusionSummary {
  int silhouette_cell_count = 0;
  int boundary_cell_count = 0;
  std::array<double, kImageSideCount> side_fraction{};
  std::array<double, kLayerCount> layer_fraction{};
  // OBCs on the image top (the object's top may be hidden) or bottom (its foot may be hidden).
  bool top_occluded = false;
  bool bottom_occluded = false;
  // boundary_cell_count / silhouette_cell_count.
  double occluded_fraction = 0.0;

  double side(ImageSide s) const { return side_fraction[static_cast<int>(s)]; }
  double layer(Layer l) const { return layer_fraction[static_cast<int>(l)]; }
};

struct SegmentOcclusion {
  std::vector<OcclusionBoundaryCell> cells;
  OcclusionSummary summary;
};

// The OBCs of `segment`. `segments` are all segments of the same octree (to name occluders).
// Throws InputError when params are invalid.
SegmentOcclusion FindOcclusionBoundary(const OrganizedCloud& cloud,
                                       const CameraIntrinsics& intrinsics, const Context& context,
                                       const Octree& octree, const ObjectSegment& segment,
                                       const std::vector<ObjectSegment>& segments,
                                       const OcclusionParams& params = {});

// The features whose likelihoods occlusion moves toward 0.5: the nine geometric numbers of the
// paper's Table 1, then the photometric groups.
enum class Feature {
  kHeight = 0,         // top to context
  kTopArea,            // top-layer convex hull area
  kCircleSurface,      // share of cells outside the fitted circle
  kTopWidth,           // top shape
  kTopLength,          // top shape
  kBodyTopWidth,       // body shape
  kBodyMiddleWidth,    // body shape
  kVolume,             // body mass
  kTopConcaveIndex,    // body mass
  kColour,             // colour appearance vectors
  kSift,               // SIFT keypoints
};
inline constexpr int kFeatureCount = 11;
inline constexpr int kGeometricFeatureCount = 9;
std::string_view ToString(Feature feature);

// Confidence in [0, 1] of a feature measured on an object with this occlusion: 1 = unaffected,
// 0 = fully uncertain. With L, R, T, B the side fractions, t, m, b the layer fractions and o the
// occluded fraction:
//   height            1 - max(T, B)       hidden top or foot changes it
//   top area          1 - max(t, T)       any occlusion of the top layer or the top edge
//   top width/length  1 - t
//   body top width    1 - t
//   body middle width 1 - m
//   top concave index 1 - t
//   volume            1 - max(L, R, T, B) any side
//   circle surface    1 - max(L, R)       a side occlusion cuts the circular outline
//   colour, SIFT      1 - o               roughly the hidden share of the outline
double FeatureConfidence(Feature feature, const OcclusionSummary& summary);

// A likelihood is moved toward 0.5 by its confidence with ScaleTowardHalf (recognition/fusion.h).

}  // namespace cogrec::recognition
