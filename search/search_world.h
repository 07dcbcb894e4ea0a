#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace cogrec::search {

// The static layout the search reasons about, filled by the CLI from the world file (the search
// never reads sim/). World frame W: origin at a floor corner, x and y along the room's sides, z up;
// metres and radians throughout.

// An upright box: centre, extent along its own axes, yaw about +z. Registered objects, tables.
struct Box3d {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // width (x), depth (y), height (z)
  double yaw_rad = 0.0;

  // p_W in the box frame: origin at the centre, axes along width, depth, height.
  Eigen::Vector3d ToBoxFrame(const Eigen::Vector3d& p_W) const;
  bool Contains(const Eigen::Vector3d& p_W) const;
  bool FootprintContains(const Eigen::Vector2d& p_xy_W) const;
  double BottomZ() const { return center_W.z() - 0.5 * size_m.z(); }
  double TopZ() const { return center_W.z() + 0.5 * size_m.z(); }
};

// Clips [*t0, *t1] to the parameters t for which the line a + t d lies within every slab
// |x_k| <= half_k, k < dims (the slab test for boxes in their own frame). False when empty.
bool ClipToSlabs(const double* a, const double* d, const double* half, int dims, double* t0,
                 double* t1);

// Exact ray test: whether the open segment from a_W to b_W passes through the box (slab method).
bool SegmentHitsBox(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, const Box3d& box);

// Entry and exit distances [m] of the 2D ray from `origin_xy_W` along unit `direction_xy` through
// the box's footprint; false when the ray misses it.
bool RayFootprintInterval(const Eigen::Vector2d& origin_xy_W, const Eigen::Vector2d& direction_xy,
                          const Box3d& box, double* enter_m, double* exit_m);

// A table standing on the floor: its top is a context the target may be found on.
struct TableLayout {
  int id = 0;
  Eigen::Vector2d center_xy_W{1.1, 1.8};
  Eigen::Vector2d size_xy_m{0.6, 0.6};
  double yaw_rad = 0.0;
  double top_height_m = 0.73;

  // The table as a solid box from the floor to its top.
  Box3d AsBox() const;
};

// Where the catalogue says the target is found, with a relative weight per context.
struct ContextPrior {
  int table_id = 0;
  double weight = 1.0;
};

struct TargetPrior {
  std::string name;
  std::vector<ContextPrior> contexts;
};

struct SearchWorld {
  Eigen::Vector2d room_size_m{2.2, 3.6};  // the floor is [0, x] x [0, y]
  std::vector<TableLayout> tables;

  // The table with `id`, or nullptr.
  const TableLayout* FindTable(int id) const;
};

// The paper's room: 2.2 m x 3.6 m with one 0.6 m x 0.6 m table (top at 0.73 m) in the middle.
SearchWorld PaperRoom();

}  // namespace cogrec::search
