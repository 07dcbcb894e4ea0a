#pragma once

// The paper's situation without rendering: on the 0.6 m table, two tall slabs form a 6 cm slot
// that runs along y, closed at its -y end by a third box and open towards +y. The robot starts in
// the room's corner at (0.3, 0.3).
#include <vector>

#include "search/search_world.h"

namespace cogrec::search::testing {

inline Box3d MakeBox(double x0, double x1, double y0, double y1, double height_m) {
  Box3d box;
  box.center_W = {0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.73 + 0.5 * height_m};
  box.size_m = {x1 - x0, y1 - y0, height_m};
  return box;
}

inline std::vector<Box3d> SlotBoxes() {
  return {MakeBox(1.24, 1.28, 1.80, 2.08, 0.30), MakeBox(1.34, 1.38, 1.80, 2.08, 0.30),
          MakeBox(1.24, 1.38, 1.77, 1.80, 0.30)};
}

// Whether p_W lies in the slot, below `top_z`.
inline bool InSlot(const Eigen::Vector3d& p, double top_z = 0.95) {
  return p.x() > 1.28 && p.x() < 1.34 && p.y() > 1.80 && p.y() < 2.08 && p.z() < top_z;
}

}  // namespace cogrec::search::testing
