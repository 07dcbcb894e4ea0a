#include "search/navigation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "core/input_error.h"

namespace cogrec::search {
namespace {

constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

// Whether the step in direction `d` from (ix, iy) stays on free cells without cutting a corner.
bool CanStep(const OccupancyGrid2d& grid, int ix, int iy, int d) {
  const int jx = ix + kDx[d], jy = iy + kDy[d];
  if (jx < 0 || jy < 0 || jx >= grid.nx() || jy >= grid.ny()) return false;
  if (!grid.IsFree(grid.Index(jx, jy))) return false;
  if (d >= 4) {
    return grid.IsFree(grid.Index(ix + kDx[d], iy)) && grid.IsFree(grid.Index(ix, iy + kDy[d]));
  }
  return true;
}

}  // namespace

OccupancyGrid2d::OccupancyGrid2d(const SearchWorld& world, double resolution_m,
                                 double robot_radius_m)
    : resolution_m_(resolution_m), robot_radius_m_(robot_radius_m), room_size_m_(world.room_size_m) {
  if (!(resolution_m > 0.0)) throw InputError("action_space.cell_size_m: must be positive");
  if (!(robot_radius_m >= 0.0)) throw InputError("camera.base_radius_m: must be zero or positive");
  nx_ = static_cast<int>(std::floor(room_size_m_.x() / resolution_m_ + 1e-9));
  ny_ = static_cast<int>(std::floor(room_size_m_.y() / resolution_m_ + 1e-9));
  for (const TableLayout& table : world.tables) furniture_.push_back(table.AsBox());
  obstacle_.assign(static_cast<std::size_t>(nx_ * ny_), 0);
  Inflate();
}

Eigen::Vector2d OccupancyGrid2d::CellCenter(int index) const {
  return {(index % nx_ + 0.5) * resolution_m_, (index / nx_ + 0.5) * resolution_m_};
}

int OccupancyGrid2d::CellAt(const Eigen::Vector2d& xy_W) const {
  const int ix = static_cast<int>(std::floor(xy_W.x() / resolution_m_));
  const int iy = static_cast<int>(std::floor(xy_W.y() / resolution_m_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return -1;
  return Index(ix, iy);
}

void OccupancyGrid2d::AddObstaclePoints(const std::vector<Eigen::Vector2d>& points_xy_W) {
  for (const Eigen::Vector2d& p : points_xy_W) {
    const int cell = CellAt(p);
    if (cell >= 0) obstacle_[cell] = 1;
  }
  Inflate();
}

void OccupancyGrid2d::Inflate() {
  free_.assign(static_cast<std::size_t>(nx_ * ny_), 1);
  const double r = robot_radius_m_;
  for (int i = 0; i < nx_ * ny_; ++i) {
    const Eigen::Vector2d c = CellCenter(i);
    if (c.x() < r || c.y() < r || c.x() > room_size_m_.x() - r || c.y() > room_size_m_.y() - r) {
      free_[i] = 0;
      continue;
    }
    for (const Box3d& box : furniture_) {
      // Distance from the centre to the footprint rectangle, in the box frame.
      const Eigen::Vector3d p = box.ToBoxFrame({c.x(), c.y(), box.center_W.z()});
      const double dx = std::max(0.0, std::abs(p.x()) - 0.5 * box.size_m.x());
      const double dy = std::max(0.0, std::abs(p.y()) - 0.5 * box.size_m.y());
      if (dx * dx + dy * dy < r * r) {
        free_[i] = 0;
        break;
      }
    }
  }
  // Obstacle cells block every cell centre within the radius of any point of the cell.
  const int reach = static_cast<int>(std::ceil(r / resolution_m_)) + 1;
  const double half = 0.5 * resolution_m_;
  for (int i = 0; i < nx_ * ny_; ++i) {
    if (!obstacle_[i]) continue;
    const int ox = i % nx_, oy = i / nx_;
    const Eigen::Vector2d oc = CellCenter(i);
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const int x = ox + dx, y = oy + dy;
        if (x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
        const Eigen::Vector2d c = CellCenter(Index(x, y));
        const double ex = std::max(0.0, std::abs(c.x() - oc.x()) - half);
        const double ey = std::max(0.0, std::abs(c.y() - oc.y()) - half);
        if (ex * ex + ey * ey < r * r) free_[Index(x, y)] = 0;
      }
    }
  }
}

std::vector<double> OccupancyGrid2d::DistancesFrom(int start) const {
  std::vector<double> dist(static_cast<std::size_t>(nx_ * ny_),
                           std::numeric_limits<double>::infinity());
  if (start < 0 || !IsFree(start)) return dist;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[start] = 0.0;
  open.push({0.0, start});
  while (!open.empty()) {
    const auto [d, cell] = open.top();
    open.pop();
    if (d > dist[cell]) continue;
    const int ix = cell % nx_, iy = cell / nx_;
    for (int k = 0; k < 8; ++k) {
      if (!CanStep(*this, ix, iy, k)) continue;
      const int next = Index(ix + kDx[k], iy + kDy[k]);
      const double nd = d + resolution_m_ * (k >= 4 ? M_SQRT2 : 1.0);
      if (nd < dist[next]) {
        dist[next] = nd;
        open.push({nd, next});
      }
    }
  }
  return dist;
}

GridPath FindPath(const OccupancyGrid2d& grid, int start, int goal) {
  GridPath path;
  const int n = grid.nx() * grid.ny();
  if (start < 0 || goal < 0 || start >= n || goal >= n || !grid.IsFree(start) ||
      !grid.IsFree(goal)) {
    return path;
  }
  const double res = grid.resolution_m();
  const int gx = goal % grid.nx(), gy = goal / grid.nx();
  auto heuristic = [&](int cell) {
    const double dx = std::abs(cell % grid.nx() - gx), dy = std::abs(cell / grid.nx() - gy);
    return res * (std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy));
  };
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  g[start] = 0.0;
  open.push({heuristic(start), start});
  while (!open.empty()) {
    const auto [f, cell] = open.top();
    open.pop();
    if (cell == goal) break;
    if (f > g[cell] + heuristic(cell) + 1e-12) continue;
    const int ix = cell % grid.nx(), iy = cell / grid.nx();
    for (int k = 0; k < 8; ++k) {
      if (!CanStep(grid, ix, iy, k)) continue;
      const int next = grid.Index(ix + kDx[k], iy + kDy[k]);
      const double ng = g[cell] + res * (k >= 4 ? M_SQRT2 : 1.0);
      if (ng < g[next]) {
        g[next] = ng;
        parent[next] = cell;
        open.push({ng + heuristic(next), next});
      }
    }
  }
  if (!std::isfinite(g[goal])) return path;
  for (int cell = goal; cell != -1; cell = parent[cell]) path.cells.push_back(cell);
  std::reverse(path.cells.begin(), path.cells.end());
  path.found = true;
  path.length_m = g[goal];
  return path;
}

}  // namespace cogrec::search
