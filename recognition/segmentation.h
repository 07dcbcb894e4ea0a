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
  // Two objects side by side fold by 15 to 25 degrees a cell pair where they touch. Chosen on all
  // 53 mOSD scenes and rendered clutter (seeds 3 and 5): 25 deg (the former value, set on 15
  // mOSD scenes) finds 171 of 189 mOSD objects, 20 deg 172 to 174, 12.6 to 17.2 deg 177; the
  // touching pairs of seed 5 84 at 25 deg, 90 at 17.2, 91 at 14.9 of 112 (docs/recognition.md,
  // "Clutter"). 17 deg, the top of the flat range, leaves one object's own concavities the most.
  double max_concave_angle_rad = 17.0 * 3.14159265358979 / 180.0;
  // A cell whose cells k apart rise off its tangent plane toward the camera by more than this
  // on average lies in a concave crease, where one object stands on or against another; it and
  // its neighbours join no segment directly but by the small-piece merge below. Catches creases
  // that depth smoothing has rounded below max_concave_angle_rad per cell pair [rad]; 0 = off.
  // The baseline k is the fewest cells (at least 2) over which the rise, k x cell x
  // sin(min_crease_rise_rad), exceeds one depth quantisation step (SensorModelParams::DepthStepM)
  // at the cell's range, so that the steps of quantised depth on a flat face do not read as a
  // crease; cells that would need more than max_crease_baseline_cells are not tested. 15 deg
  // finds 33 of the 35 mOSD objects of the 15 scenes it was chosen on (29 without;
  // docs/recognition.md).
  double min_crease_rise_rad = 15.0 * 3.14159265358979 / 180.0;
  // 2 (1 cm at 5 mm cells) reaches 0.95 m on a Kinect v1, 3 about 1.15 m. On mOSD the 45 learn
  // scenes find 106 of 112 objects at 2 to 6 and the mixed test scenes 26 of 31 at 2, 28 at 3 to
  // 6; but 3 lost rendered views (tuning views 490 -> 487 of 528, held-out 88 -> 87 of 88: a
  // bowl's inside split off), so 2 is kept (docs/recognition.md).
  int max_crease_baseline_cells = 2;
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
  // Segments are split where patches of about this size meet concavely: the cells of a segment
  // are grouped into cubes of this edge and PCL's LCCP (locally convex connected patches) cuts
  // the patch pairs whose normals fold concavely by more than max_patch_concave_angle_rad and
  // those where convexity is not defined (its sanity criterion). A round object against a flat
  // one, or two round ones side by side, fold over centimetres, not within one cell pair; 0 =
  // off [m]. Chosen on all 53 mOSD scenes and rendered clutter of seeds 3 and 5 (40 and 80
  // views): off finds 177 of 189 mOSD objects and 360 + 178 rendered ones; 2 cm with 15 deg 181
  // and 368 + 181 (touching pairs of seed 5 90 -> 99 of 112); 10 deg 178, 20 or 25 deg 181 and
  // 367 or 366; 1.5 cm 179 and 366, 3 cm 176 and 364 (docs/recognition.md, "Clutter").
  double convexity_patch_m = 0.02;
  double max_patch_concave_angle_rad = 15.0 * 3.14159265358979 / 180.0;
  // A segment is cut at the height where the colour of its sides changes most, when it does so
  // by more than this and the side cells below and above each hold merge_below_points points
  // (of a segment of twice that at least): one object stacked on another of another colour,
  // whose flush sides fold nowhere. The colour is the point-weighted
  // mean chromaticity (r, g, b) / (r + g + b), times 255, of the side cells (normals within 45
  // degrees of the horizontal: a box's top, seen from above, reaches back and is lit otherwise)
  // in the seam_band_m below and above; 0 = off. Chosen on the rendered views of seeds 3 and 5
  // (30 stacked, touching and apart each) and all 53 mOSD scenes: stacked recall 0.649 / 0.679
  // off, 0.894 / 0.871 at 25, 0.808 / 0.799 at 40, 0.745 / 0.777 at 50, 0.707 / 0.768 at 60;
  // apart and touching unchanged from 25 up; mOSD 181 of 189 off (precision 0.842), 179 at 25
  // (0.775), 180 at 40 (0.811), 181 at 50 (0.826): 50 is the lowest that loses no real object,
  // printed real boxes split below it (docs/recognition.md, "Measured with stacked clutter").
  double min_seam_colour_distance = 50.0;
  double seam_band_m = 0.03;
  // ... and where the mean outline of the band above (its bounds in the plane's x and y) differs
  // from the band below's by this much on some side: a bottle's printed label changes colour,
  // not outline [m].
  double min_seam_outline_step_m = 0.01;
  // A seam just above a ledge (cells facing up, within 25 degrees, holding at least
  // min_seam_ledge_points points in the seam_band_m below the seam or in its own layer: the lower
  // object's top) needs only this colour distance; 0 = no ledge rule. Chosen with the two below
  // on the tuning seeds 3 and 5 (30 stacked, touching and apart views each) and all 53 mOSD
  // scenes: 15 or 25 with 50 points cut as much, 150 or 400 points less (docs/recognition.md,
  // "Turned and same-colour stacks").
  double min_ledge_seam_colour_distance = 25.0;
  double min_seam_ledge_points = 50.0;
  // Where the middle of the band above lies within the band below's outline, the colour distance
  // needed falls in proportion to the outline's step, from min_seam_colour_distance at a step of
  // min_seam_outline_step_m down to this: a wide object on a narrow one, or a narrow on a wide,
  // of close colours; 0 = off. Without the centring test a real box's top, rising above the box
  // before it, was cut off. Chosen on the tuning seeds 3 and 5 (30 stacked, touching and apart
  // views each) and all 53 mOSD scenes: 25, 30 and 35 found as many stacked objects (+10 and
  // +4), 35 fewer extra mOSD segments (docs/recognition.md, "Stepped seams").
  double min_stepped_seam_colour_distance = 35.0;
  // ... or where the directions its sides face change by this much (total variation between the
  // bands' histograms of side-normal azimuths, 0..1: a box turned on another of its colour) while
  // the band above stands within the outline of the band below, give or take
  // min_seam_outline_step_m (not the top of an object that rises above a nearer one); 0 = off.
  // 0.15 and 0.2 found a few more rendered objects for more extra segments on mOSD, 0.3 and up
  // fewer; without the outline test touching and apart objects were cut too.
  double min_seam_facing_change = 0.25;
  // Segments with fewer points than this merge into the segment they touch most...
  int merge_below_points = 600;
  // ... unless they hold min_segment_points and their mean chromaticity (times 255, as the seam's)
  // differs from that segment's by more than this: the visible sliver of an object that a nearer
  // one hides; 0 = off. Chosen on the tuning seeds 3 and 5 and all mOSD: 20 and 35 found as many
  // touching objects, 20 cost mOSD precision (0.808 against 0.823), 50 one touching object.
  double min_kept_piece_colour_distance = 35.0;
  // ... and those still smaller than this afterwards are dropped as noise.
  int min_segment_points = 300;
  // Two segments join as parts of one occluded object when the straight gap between their
  // nearest cells is shorter than this [m] and the gap and the parts show it (below); 0 = off.
  double max_occluded_gap_m = 0.25;
  // The gap is sampled every cell. A sample whose pixel is one of the two parts' own points says
  // nothing (the parts touch there or one hides the other); one whose measured surface is
  // nearer by occlusion_margin_m at 1 m (growing with the range squared) is hidden by a third
  // surface; one whose measured surface lies behind it shows the gap empty [m].
  double occlusion_margin_m = 0.01;
  // At least this many samples hidden by a third surface...
  int min_hidden_gap_samples = 3;
  // ... and at most this share of the hidden and empty samples empty.
  double max_visible_gap_fraction = 0.12;
  // The parts continue one surface across the occluder: their tops differ by at most this [m]
  // and the mean normals of their cells within 2 cm of the gap by at most acos of the cosine.
  double max_occluded_top_difference_m = 0.01;
  double min_occluded_normal_cos = 0.5;

  bool IsValid(std::string* error) const;
};

// A candidate object. Camera optical frame C [m].
struct ObjectSegment {
  int id = 0;               // 1, 2, ... by decreasing point count
  std::vector<int> cells;   // octree cell indices
  std::vector<int> pixels;  // row-major pixel indices of its points
  int point_count = 0;
  Eigen::Vector3d centroid_C = Eigen::Vector3d::Zero();
  // Height above the context of what the segment stands on: 0 on the context; the lower
  // object's top for the upper part of a stack the recognizer cut (Recognizer, split).
  double base_height_m = 0.0;
  // True for the lower part of a stack the recognizer cut: another object stands on its top and
  // hides it, so what is measured of its top layer is the other's foot, not its own top.
  bool carries_object = false;
};

// cloud and intrinsics: the frame the octree was built from, for the occlusion test; sensor: its
// depth resolution, for the crease test. Throws InputError when params are invalid; an empty
// result means nothing stands on the context.
std::vector<ObjectSegment> SegmentOctree(const Octree& octree, const OrganizedCloud& cloud,
                                         const CameraIntrinsics& intrinsics,
                                         const SegmentationParams& params = {},
                                         const SensorModelParams& sensor = {});

// The union of two segments of one octree: their cells and pixels (sorted), points and point-
// weighted centroid; its id and base height are the smaller of theirs.
ObjectSegment JoinSegments(const ObjectSegment& a, const ObjectSegment& b);

// Orders segments by decreasing point count (ties keep their order) and sets their ids to 1, 2,
// ..., as SegmentOctree returns them.
void NumberByPointCount(std::vector<ObjectSegment>* segments);

}  // namespace cogrec::recognition
