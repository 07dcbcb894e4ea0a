#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "recognition/contexts.h"
#include "recognition/octree.h"
#include "recognition/segmentation.h"

namespace cogrec::recognition {

// The nine-number shape descriptor of paper Table 1, measured on a segment's cells in its
// context's plane frame P (x, y in the plane, z the height above it) [m].
//
// Each cell stands for the mean of the points in it (Cell::mean_C). Definitions, with s the cell
// size and "footprint" a set of cells projected on the plane:
// - top: the height of the top_cell_rank-th highest cell (the lowest when there are fewer; see
//   RankedTop);
// - top layer: cells whose height is at least the top less top_layer_cells * s;
// - middle layer: cells whose height is within middle_layer_cells * s of half the object height;
// - a layer's hull: the 2D convex hull of its cells' (x, y). Cell means on a straight edge that
//   runs off the cell grid reach the edge itself, so the hull is not grown; on an edge aligned
//   with the grid they lie up to half a cell inside it;
// - a layer's width and length: the sides of the minimum-area rectangle around its hull, width
//   <= length.
struct GeometricFeatureParams {
  // The object's top is the height of its top_cell_rank-th highest cell (1 = the highest), so
  // that a cell or two of stray depth above a rim do not set it: one flying pixel 7 mm above a
  // can's lid left half the lid below the top layer and read it as a ring. On rendered views no
  // test scores (seeds 3 and 4, 528 views) ranks 1, 2, 3, 4 and 6 gave 474, 482, 482, 482 and
  // 481 at posterior >= 0.9.
  int top_cell_rank = 3;
  double top_layer_cells = 2.0;
  double middle_layer_cells = 1.0;
  // A cell lies outside the fitted circle when its (x, y) is farther than the radius plus this
  // many cells from the centre.
  double circle_margin_cells = 0.5;

  bool IsValid(std::string* error) const;
};

struct GeometricFeatures {
  // Height of the top above the plane [m].
  double height_m = 0.0;
  // Area of the top layer's hull [m^2].
  double top_area_m2 = 0.0;
  // Share of all cells whose (x, y) lies outside the circle of the top hull's area centred at
  // the top hull's centroid, in [0, 1]: about 0 for a cylinder, more for a box.
  double circle_surface = 0.0;
  double top_width_m = 0.0;
  double top_length_m = 0.0;
  double middle_width_m = 0.0;
  // The footprint hull's area (all cells) times the mean height of the occupied (x, y) cell
  // columns (each column measured to its highest cell) [m^3].
  double volume_m3 = 0.0;
  // 1 - (share of the s x s grid squares whose centres lie in the top hull that hold a top-layer
  // cell), in [0, 1]: 0 for a convex top, more for a ring or a C.
  double concave_index = 0.0;

  static constexpr int kCount = 9;
  // Table 1's order: height, top area, circle surface, top shape (width, length), body shape
  // (top width, middle width), body mass (volume, concave index).
  std::array<double, kCount> AsArray() const {
    return {height_m,    top_area_m2,    circle_surface, top_width_m,  top_length_m,
            top_width_m, middle_width_m, volume_m3,      concave_index};
  }
  static constexpr std::array<const char*, kCount> kNames = {
      "height_m",         "top_area_m2",    "circle_surface", "top_width_m",  "top_length_m",
      "body_top_width_m", "middle_width_m", "volume_m3",      "concave_index"};
};

// cells_P: cell means in the plane frame P [m]; cell_size_m: the octree's cell edge [m/cell].
// An empty span gives all zeros. Throws InputError when params are invalid or cell_size_m is not
// positive.
GeometricFeatures ComputeGeometricFeatures(std::span<const Eigen::Vector3d> cells_P,
                                           double cell_size_m,
                                           const GeometricFeatureParams& params = {});

// The segment's cells (octree cell means) moved to the context's plane frame.
GeometricFeatures ComputeGeometricFeatures(const Octree& octree, const ObjectSegment& segment,
                                           const Context& context,
                                           const GeometricFeatureParams& params = {});

// The top as GeometricFeatureParams::top_cell_rank defines it: the rank-th highest of the finite
// heights (1 = the highest; the lowest when there are fewer than rank); 0 when there are none.
double RankedTop(std::vector<double> heights, int rank);

// The segment's top above its context as the geometric features take it (RankedTop of its cell
// means' heights), at least 0: for the occlusion layers and the reported box.
double SegmentTopHeight(const Octree& octree, const ObjectSegment& segment,
                        const Context& context,
                        int rank = GeometricFeatureParams{}.top_cell_rank);

}  // namespace cogrec::recognition
