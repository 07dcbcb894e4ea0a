#include "recognition/octree.h"

#include <algorithm>
#include <climits>
#include <cmath>

#include "core/input_error.h"

namespace cogrec::recognition {
namespace {

// Camera-facing unit normal at pixel i from its neighbours step pixels away; zero when the
// neighbours are missing or lie across a depth discontinuity.
Eigen::Vector3f PixelNormal(const OrganizedCloud& cloud, int i, int step, double jump_at_1m_m) {
  const int u = i % cloud.width, v = i / cloud.width;
  const Eigen::Vector3f& p = cloud.p_C[i];
  const float jump = static_cast<float>(jump_at_1m_m * std::max(1.0f, p.z() * p.z()));
  auto at = [&](int uu, int vv, Eigen::Vector3f* q) {
    if (uu < 0 || vv < 0 || uu >= cloud.width || vv >= cloud.height) return false;
    const int j = vv * cloud.width + uu;
    if (!cloud.IsValid(j) || std::abs(cloud.p_C[j].z() - p.z()) > jump) return false;
    *q = cloud.p_C[j];
    return true;
  };
  auto difference = [&](int du, int dv, Eigen::Vector3f* d) {
    Eigen::Vector3f a, b;
    const bool has_a = at(u + du, v + dv, &a), has_b = at(u - du, v - dv, &b);
    if (has_a && has_b) *d = a - b;
    else if (has_a) *d = a - p;
    else if (has_b) *d = p - b;
    else return false;
    return true;
  };
  Eigen::Vector3f dx, dy;
  if (!difference(step, 0, &dx) || !difference(0, step, &dy)) return Eigen::Vector3f::Zero();
  Eigen::Vector3f n = dx.cross(dy);
  const float norm = n.norm();
  if (norm <= 0.0f) return Eigen::Vector3f::Zero();
  n /= norm;
  return n.dot(p) > 0.0f ? Eigen::Vector3f(-n) : n;
}

}  // namespace

bool OctreeParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(cell_size_m >= 0.001 && cell_size_m <= 0.1)) {
    return fail("cell_size_m: must be in [0.001, 0.1] m");
  }
  if (normal_step_px < 1) return fail("normal_step_px: must be at least 1");
  if (!(depth_jump_m > 0.0)) return fail("depth_jump_m: must be positive");
  return true;
}

Octree::Octree(const OrganizedCloud& cloud, const Context& context, const OctreeParams& params)
    : params_(params), up_C_(context.normal_C.cast<float>()) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("OctreeParams: " + error);
  const std::vector<int>& pixels = context.voi_pixels;
  pixel_begin_.assign(1, 0);
  if (pixels.empty()) return;

  const double inverse_cell = 1.0 / params.cell_size_m;
  std::vector<std::array<int, 3>> keys(pixels.size());
  std::array<int, 3> lo{INT_MAX, INT_MAX, INT_MAX}, hi{INT_MIN, INT_MIN, INT_MIN};
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const Eigen::Vector3d q = context.ToPlaneFrame(cloud.p_C[pixels[k]].cast<double>());
    for (int a = 0; a < 3; ++a) {
      keys[k][a] = static_cast<int>(std::floor(q[a] * inverse_cell));
      lo[a] = std::min(lo[a], keys[k][a]);
      hi[a] = std::max(hi[a], keys[k][a]);
    }
  }
  origin_ = lo;
  for (int a = 0; a < 3; ++a) dims_[a] = (hi[a] - lo[a]) / kBrick + 1;
  bricks_.assign(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2], -1);

  // Cells in order of first appearance; pixel_cell maps each VOI pixel to its cell.
  constexpr int kBrickCells = kBrick * kBrick * kBrick;
  std::vector<int> pixel_cell(pixels.size());
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const int x = keys[k][0] - lo[0], y = keys[k][1] - lo[1], z = keys[k][2] - lo[2];
    int& brick = bricks_[(z / kBrick * dims_[1] + y / kBrick) * dims_[0] + x / kBrick];
    if (brick < 0) {
      brick = static_cast<int>(brick_cells_.size() / kBrickCells);
      brick_cells_.resize(brick_cells_.size() + kBrickCells, -1);
    }
    int& c = brick_cells_[static_cast<std::size_t>(brick) * kBrickCells +
                          ((z % kBrick) * kBrick + y % kBrick) * kBrick + x % kBrick];
    if (c < 0) {
      c = static_cast<int>(cells_.size());
      cells_.emplace_back().key = keys[k];
    }
    pixel_cell[k] = c;
  }

  // Pixel lists by counting sort; means and raw normal sums.
  const int n_cells = cell_count();
  pixel_begin_.assign(n_cells + 1, 0);
  for (int c : pixel_cell) ++pixel_begin_[c + 1];
  for (int c = 0; c < n_cells; ++c) pixel_begin_[c + 1] += pixel_begin_[c];
  pixels_.resize(pixels.size());
  std::vector<int> fill(pixel_begin_.begin(), pixel_begin_.end() - 1);
  std::vector<Eigen::Vector3f> normal_sum(n_cells, Eigen::Vector3f::Zero());
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const int c = pixel_cell[k], i = pixels[k];
    pixels_[fill[c]++] = i;
    Cell& cell = cells_[c];
    ++cell.point_count;
    cell.mean_C += cloud.p_C[i];
    cell.mean_rgb += Eigen::Vector3f(cloud.rgb[3 * i], cloud.rgb[3 * i + 1], cloud.rgb[3 * i + 2]);
    normal_sum[c] += PixelNormal(cloud, i, params.normal_step_px, params.depth_jump_m);
  }
  for (int c = 0; c < n_cells; ++c) {
    Cell& cell = cells_[c];
    cell.mean_C /= static_cast<float>(cell.point_count);
    cell.mean_rgb /= static_cast<float>(cell.point_count);
  }
  // One smoothing pass over the 26-neighbourhood: single cells hold only a few noisy pixels.
  for (int c = 0; c < n_cells; ++c) {
    Eigen::Vector3f sum = normal_sum[c];
    ForEachNeighbour(c, [&](int n) { sum += normal_sum[n]; });
    const float norm = sum.norm();
    if (norm > 0.0f) cells_[c].normal_C = sum / norm;
  }
}

}  // namespace cogrec::recognition
