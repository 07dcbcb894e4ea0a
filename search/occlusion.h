#pragma once

#include <vector>

#include <Eigen/Core>

#include "search/search_space.h"
#include "search/search_world.h"

namespace cogrec::search {

struct OcclusionParams {
  // The azimuth range of each box is split into this many sectors, each with its own elevation
  // bounds. 1 is the paper's literal range (bounded by the box's extreme corners); more sectors
  // follow the box's silhouette more closely.
  int azimuth_sectors = 8;
};

// The paper's fast occlusion test (section 3.3). For every column of Ω and every box, the range of
// directions from which the box hides the column's cells is computed once: an azimuth range (from
// the column, between the box's left-most and right-most corners), split into sectors that each
// hold where the horizontal line of sight enters and leaves the box's footprint. With the box's
// bottom and top these give, for a cell of height z, the elevation range that is hidden. Testing a
// camera position is then a few comparisons per box, with no transform of cells or boxes.
// All cells of a column share their azimuth ranges; only the elevation bound depends on the
// cell's height. Boxes are upright (yaw only). Each sector keeps its nearest entry and farthest
// exit, and tops are raised by 1 mm, so that the test errs towards "hidden" where it is not exact.
class OcclusionMap {
 public:
  OcclusionMap() = default;
  // Throws InputError when params.azimuth_sectors < 1. `reuse`, when given, is an earlier map:
  // the ranges of each box equal to one of its boxes (same centre, size and yaw, bit for bit) are
  // copied from it instead of computed again, when it was built on the same columns with the same
  // sectors (its space must still exist). Either way the map is the one computed from scratch.
  OcclusionMap(const SearchSpace& space, std::vector<Box3d> occluders,
               const OcclusionParams& params = {}, const OcclusionMap* reuse = nullptr);

  const std::vector<Box3d>& occluders() const { return occluders_; }

  // Whether `cell` of the space is hidden from a camera at camera_W by any box.
  bool IsOccluded(int cell, const Eigen::Vector3d& camera_W) const;

  // IsOccluded for every cell of `column` at once, into hidden (resized to cells_per_column):
  // the boxes' azimuth ranges are looked up once for the column instead of once per cell.
  void HiddenCells(int column, const Eigen::Vector3d& camera_W, std::vector<char>* hidden) const;

  // The lowest cell-centre height [m] of `column` that a camera at camera_W sees past every box;
  // cells of the column below it are hidden. -infinity when nothing hides the column. Assumes
  // each box stands no higher than the column's base (objects on the table, other tables).
  double ClearHeight(int column, const Eigen::Vector3d& camera_W) const;

 private:
  struct Entry {
    int box = 0;
    float d0_x = 0, d0_y = 0;  // unit direction (from the column) of the range's first edge
    float span = 0;            // pseudo-angle of the range's second edge
    float bottom_z = 0, top_z = 0;
    int samples = 0;           // offset of azimuth_sectors + 1 (enter, exit) pairs in samples_
  };
  // Finds the entry's entry/exit distances towards `v` (column to camera, horizontal); false when
  // the direction is outside the box's azimuth range.
  bool Interval(const Entry& e, double vx, double vy, double* enter_m, double* exit_m) const;
  // Appends the entry of box `b` for `column` (or nothing when the box stands around the column).
  void AddEntry(const SearchSpace::Column& column, int b, const Eigen::Vector2d& ax,
                const Eigen::Vector2d& ay);
  // Whether `other` holds ranges for the same columns and sectors, so that they can be copied.
  bool SameColumns(const OcclusionMap& other) const;

  const SearchSpace* space_ = nullptr;
  std::vector<Box3d> occluders_;
  int sectors_ = 8;
  std::vector<int> column_begin_;  // entries_[column_begin_[j] .. column_begin_[j + 1])
  std::vector<Entry> entries_;
  std::vector<float> samples_;
};

// Exact reference: whether the segment from p_W to camera_W passes through any of the boxes.
bool IsOccludedExact(const Eigen::Vector3d& p_W, const Eigen::Vector3d& camera_W,
                     const std::vector<Box3d>& boxes);

}  // namespace cogrec::search
