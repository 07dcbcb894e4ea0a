#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "recognition/octree.h"
#include "recognition/sensor_model.h"

namespace cogrec::recognition {

// Displacement-based segmentation of an octree into candidate objects (paper section 2.1).
// Neighbouring cells join unless the displacement between them marks a boundary: a step along
// the line of sight, a concave fold or crease (where one object stands on or against another), or
// a sharp change of colour.
struct SegmentationParams {
  // Neighbouring cells whose normals fold concavely by more than this are a boundary [rad].
  double max_concave_angle_rad = 25.0 * 3.14159265358979 / 180.0;
  // A cell whose cells two apart (about 1 cm) rise off its tangent plane toward the camera by
  // more than this on average lies in a concave crease, where one object stands on or against
  // another; it and its neighbours join no segment directly but by the small-piece merge below.
  // Catches creases that depth smoothing has rounded below max_concave_angle_rad per cell pair
  // [rad]; 0 = off. The test reads a rise of 2 cells x sin(min_crease_rise_rad) (2.6 mm at 15 deg
  // and 5 mm cells), so it is applied only to cells whose depth the sensor resolves that finely:
  // where one depth quantisation step (SensorModelParams::DepthStepM) is larger, the steps of
  // quantised depth on a flat face rise like a crease (the Kinect v1 resolves 2.6 mm up to
  // 0.95 m). 15 deg finds 33 of the 35 mOSD objects (29 without; docs/recognition.md).
  double min_crease_rise_rad = 15.0 * 3.14159265358979 / 180.0;
  // Convex folds sharper than this are a boundary too; a box's own edges fold by 90 degrees [rad].
  double max_convex_angle_rad = 150.0 * 3.14159265358979 / 180.0;
  // A fold counts as convex (and so passes up to max_convex_angle_rad) only when the difference
  // of the two normals points along the step between the cells: (n_a - n_b) . step >= this
  // |n_a - n_b| |step|, a cosine. Cells in a concave fold hold both faces' points, their normals
  // are blended and their means sit off the faces, so that a diagonal pair across the fold can
  // lean convex by a little: with 0 such a pair joined two flush boxes. 0.4 left them joined; 0.5
  // and 0.6 split them with mOSD (33 of 35, 0.27 extra a scene) and the 528 tuning views (495)
  // unchanged; 0.8 added extra segments on mOSD (0.33 a scene).
  double min_convex_alignment = 0.6;
  // A step between neighbouring cells that runs closer to the line of sight than this angle is a
  // depth discontinuity (one surface seen behind another), not a surface [rad].
  double min_step_to_ray_angle_rad = 10.0 * 3.14159265358979 / 180.0;
  // Cells whose mean colours differ by more than this (Euclidean RGB, 0..441) are a boundary;
  // 0 turns the test off.
  double max_colour_distance = 0.0;
  // Segments with fewer points than this merge into the segment they touch most...
  int merge_below_points = 600;
  // ... and those still smaller than this afterwards are dropped as noise.
  int min_segment_points = 300;
  // Two segments join as parts of one occluded object when the straight gap between their
  // nearest cells is shorter than this and lies entirely behind nearer surfaces [m]; 0 = off.
  double max_occluded_gap_m = 0.4;
  // A gap point counts as hidden when the measured surface at its pixel is nearer by this much
  // at 1 m range (growing with the range squared) [m].
  double occlusion_margin_m = 0.005;

  bool IsValid(std::string* error) const;
};

// A candidate object. Camera optical frame C [m].
struct ObjectSegment {
  int id = 0;               // 1, 2, ... by decreasing point count
  std::vector<int> cells;   // octree cell indices
  std::vector<int> pixels;  // row-major pixel indices of its points
  int point_count = 0;
  Eigen::Vector3d centroid_C = Eigen::Vector3d::Zero();
};

// cloud and intrinsics: the frame the octree was built from, for the occlusion test; sensor: its
// depth resolution, for the crease test. Throws InputError when params are invalid; an empty
// result means nothing stands on the context.
std::vector<ObjectSegment> SegmentOctree(const Octree& octree, const OrganizedCloud& cloud,
                                         const CameraIntrinsics& intrinsics,
                                         const SegmentationParams& params = {},
                                         const SensorModelParams& sensor = {});

// The union of two segments of one octree: their cells and pixels (sorted), points and point-
// weighted centroid; its id is the smaller of theirs.
ObjectSegment JoinSegments(const ObjectSegment& a, const ObjectSegment& b);

// Orders segments by decreasing point count (ties keep their order) and sets their ids to 1, 2,
// ..., as SegmentOctree returns them.
void NumberByPointCount(std::vector<ObjectSegment>* segments);

}  // namespace cogrec::recognition
