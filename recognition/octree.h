#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "recognition/cloud_io.h"
#include "recognition/contexts.h"

namespace cogrec::recognition {

struct OctreeParams {
  // Edge of a leaf cell [m/cell].
  double cell_size_m = 0.005;
  // Pixel normals come from the points this many pixels away on either side [px].
  int normal_step_px = 3;
  // Neighbouring pixels whose depths differ by more than this at 1 m range (growing with the
  // range squared) lie across a depth discontinuity and give no normal [m].
  double depth_jump_m = 0.02;

  bool IsValid(std::string* error) const;
};

// An occupied leaf cell. Positions in the camera optical frame C [m], colour 0..255.
struct Cell {
  std::array<int, 3> key{};  // cell coordinates in the context's plane frame (z = height)
  int point_count = 0;
  Eigen::Vector3f mean_C = Eigen::Vector3f::Zero();
  // Unit surface normal facing the camera, averaged over the cell's pixels and its neighbours';
  // zero when none of them had one.
  Eigen::Vector3f normal_C = Eigen::Vector3f::Zero();
  Eigen::Vector3f mean_rgb = Eigen::Vector3f::Zero();
};

// The paper's "rapid voxel representation" of one volume of interest: an octree cut to two
// levels, a dense grid of 8 x 8 x 8-cell bricks over the occupied bounding box with bricks
// allocated only where points fall, so that finding a cell, or any of its 26 neighbours, is two
// array look-ups. Cells are axis-aligned with the context's plane frame (z up).
class Octree {
 public:
  static constexpr int kBrick = 8;

  // Builds the cells of the context's volume-of-interest pixels. Throws InputError when params
  // are invalid.
  Octree(const OrganizedCloud& cloud, const Context& context, const OctreeParams& params = {});

  const OctreeParams& params() const { return params_; }
  // The context plane's unit normal in C, the direction of rising key[2].
  const Eigen::Vector3f& up_C() const { return up_C_; }
  int cell_count() const { return static_cast<int>(cells_.size()); }
  const Cell& cell(int c) const { return cells_[c]; }
  const std::vector<Cell>& cells() const { return cells_; }
  // Pixel indices (row-major in the cloud) of the points in cell c.
  std::span<const int> CellPixels(int c) const {
    return {pixels_.data() + pixel_begin_[c], pixels_.data() + pixel_begin_[c + 1]};
  }
  // The cell at integer coordinates (x, y, z), or -1 when it is empty or outside.
  int CellAt(int x, int y, int z) const {
    x -= origin_[0], y -= origin_[1], z -= origin_[2];
    if (x < 0 || y < 0 || z < 0 || x >= dims_[0] * kBrick || y >= dims_[1] * kBrick ||
        z >= dims_[2] * kBrick) {
      return -1;
    }
    const int brick = bricks_[(z / kBrick * dims_[1] + y / kBrick) * dims_[0] + x / kBrick];
    if (brick < 0) return -1;
    return brick_cells_[static_cast<std::size_t>(brick) * kBrick * kBrick * kBrick +
                        ((z % kBrick) * kBrick + y % kBrick) * kBrick + x % kBrick];
  }
  // Calls f(neighbour) for each occupied cell of the 26 around cell c.
  template <typename F>
  void ForEachNeighbour(int c, F&& f) const {
    const std::array<int, 3>& k = cells_[c].key;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int n = CellAt(k[0] + dx, k[1] + dy, k[2] + dz);
          if (n >= 0) f(n);
        }
      }
    }
  }

 private:
  OctreeParams params_;
  Eigen::Vector3f up_C_ = Eigen::Vector3f::UnitZ();
  std::vector<Cell> cells_;
  std::vector<int> pixel_begin_;  // cell_count() + 1 offsets into pixels_
  std::vector<int> pixels_;
  std::array<int, 3> origin_{};   // cell coordinates of the grid's first cell
  std::array<int, 3> dims_{};     // grid size in bricks
  std::vector<int> bricks_;       // brick index or -1
  std::vector<int> brick_cells_;  // kBrick^3 cell indices (or -1) per allocated brick
};

}  // namespace cogrec::recognition
