#include "recognition/contexts.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>

#include <Eigen/Eigenvalues>

#include "core/input_error.h"
#include "recognition/polygon.h"

namespace cogrec::recognition {
namespace {

struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  double Distance(const Eigen::Vector3d& p) const { return n.dot(p) + d; }
};

// With the pose known, a supporting surface lies at least this far below the camera [m]: the
// camera cannot look down on a surface at or above its own height.
constexpr double kMinCameraClearanceM = 0.1;

// A supporting surface: at least kMinLevelShare of its points have a local normal within
// kMaxPointTiltRad of the plane's.
constexpr double kMaxPointTiltRad = 40.0 * 3.14159265358979 / 180.0;
constexpr double kMinLevelShare = 0.5;

double BandM(const ContextParams& params, double z_m) {
  return params.inlier_distance_m * std::max(1.0, z_m * z_m);
}

// Least-squares plane through points, normal oriented to the camera's side (d > 0).
Plane FitPlane(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& which) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : which) mean += points[i];
  mean /= static_cast<double>(which.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : which) {
    const Eigen::Vector3d q = points[i] - mean;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  Plane plane;
  plane.n = solver.eigenvectors().col(0).normalized();
  plane.d = -plane.n.dot(mean);
  if (plane.d < 0.0) plane.n = -plane.n, plane.d = -plane.d;
  return plane;
}

// The plane with normal n (unit, pointing to the camera's side) through the median of the points'
// heights along n: with gravity known, a table top is level, and a least-squares fit would be
// tilted by the object bottoms and edges inside the inlier band.
Plane FitLevelPlane(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& which,
                    const Eigen::Vector3d& n) {
  std::vector<double> heights;
  heights.reserve(which.size());
  for (int i : which) heights.push_back(n.dot(points[i]));
  auto mid = heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2);
  std::nth_element(heights.begin(), mid, heights.end());
  Plane plane;
  plane.n = n;
  plane.d = -*mid;
  return plane;
}

// Share of the points whose local surface normal (from their right and lower neighbours
// `step_px` away in the organized cloud) lies within kMaxPointTiltRad of n. A table top's points
// face up; a band of wall inside a level plane's inlier band at long range faces sideways.
double LevelPointShare(const OrganizedCloud& cloud, const std::vector<int>& pixels,
                       const Eigen::Vector3d& n, int step_px) {
  const double cos_max = std::cos(kMaxPointTiltRad);
  int measured = 0, level = 0;
  for (int i : pixels) {
    const int u = i % cloud.width, v = i / cloud.width;
    if (u + step_px >= cloud.width || v + step_px >= cloud.height) continue;
    const int right = i + step_px, down = i + step_px * cloud.width;
    if (!cloud.IsValid(right) || !cloud.IsValid(down)) continue;
    const Eigen::Vector3d p = cloud.p_C[i].cast<double>();
    const Eigen::Vector3d normal =
        (cloud.p_C[right].cast<double>() - p).cross(cloud.p_C[down].cast<double>() - p);
    const double norm = normal.norm();
    if (norm < 1e-12) continue;
    ++measured;
    if (std::abs(normal.dot(n)) / norm >= cos_max) ++level;
  }
  return measured == 0 ? 0.0 : static_cast<double>(level) / measured;
}

// The frame sampled every `stride` pixels of every `stride`-th row: grid cell -> sample index,
// -1 where the pixel has no reading or, with the pose known, cannot lie on a supporting surface.
struct SampleGrid {
  int stride = 1, width = 0, height = 0, image_width = 0;
  std::vector<Eigen::Vector3d> samples;
  std::vector<int> sample_pixel;
  std::vector<int> cell_sample;

  int CellOfPixel(int i) const {
    return ((i / image_width) / stride) * width + (i % image_width) / stride;
  }
  int PixelOfCell(int g) const { return (g / width) * stride * image_width + (g % width) * stride; }
};

SampleGrid SampleFrame(const OrganizedCloud& cloud, const std::optional<RigidTransform>& X_WC,
                       const ContextParams& params) {
  SampleGrid g;
  g.stride = params.sample_stride_px;
  g.width = (cloud.width + g.stride - 1) / g.stride;
  g.height = (cloud.height + g.stride - 1) / g.stride;
  g.image_width = cloud.width;
  g.cell_sample.assign(static_cast<std::size_t>(g.width) * g.height, -1);
  // With the pose known, points below min_height_m or too close under the camera's height to be
  // looked down on are left out, so that the share of inliers counts among the points that could.
  const double top_m = X_WC ? X_WC->translation().z() - kMinCameraClearanceM : 0.0;
  for (int cell = 0; cell < g.width * g.height; ++cell) {
    const int i = g.PixelOfCell(cell);
    if (!cloud.IsValid(i)) continue;
    if (X_WC) {
      const double z_W = (*X_WC * cloud.p_C[i].cast<double>()).z();
      const double band = BandM(params, cloud.p_C[i].z());
      if (z_W < params.min_height_m - band || z_W > top_m + band) continue;
    }
    g.cell_sample[cell] = static_cast<int>(g.samples.size());
    g.samples.push_back(cloud.p_C[i].cast<double>());
    g.sample_pixel.push_back(i);
  }
  return g;
}

// Flood fill over the grid's 8-neighbours from the seed cells through the cells `passable` lets
// through and `reached` (one entry a grid cell) does not yet mark; returns the cells it reached
// and marks them. Fills that share `reached` never cross each other's cells.
template <typename Passable>
std::vector<int> FloodFill(const SampleGrid& g, const std::vector<int>& seeds,
                           const Passable& passable, std::vector<char>* reached_cells) {
  std::vector<char>& reached = *reached_cells;
  std::vector<int> out, stack;
  for (int seed : seeds) {
    if (!reached[seed]) reached[seed] = 1, stack.push_back(seed);
  }
  while (!stack.empty()) {
    const int cell = stack.back();
    stack.pop_back();
    out.push_back(cell);
    const int gu = cell % g.width, gv = cell / g.width;
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        const int u = gu + du, v = gv + dv;
        if (u < 0 || v < 0 || u >= g.width || v >= g.height) continue;
        const int next = v * g.width + u;
        if (reached[next] || !passable(next)) continue;
        reached[next] = 1;
        stack.push_back(next);
      }
    }
  }
  return out;
}

// The plane's 8-connected patches of inlier samples, as sample indices, largest first.
std::vector<std::vector<int>> InlierPatches(const SampleGrid& g, const std::vector<char>& is_inlier,
                                            const std::vector<int>& inliers) {
  // One `reached` for all patches: they are disjoint, and a seed already reached is skipped.
  std::vector<char> reached(g.cell_sample.size(), 0);
  std::vector<std::vector<int>> patches;
  for (int seed : inliers) {
    const int seed_cell = g.CellOfPixel(g.sample_pixel[seed]);
    if (reached[seed_cell]) continue;
    const std::vector<int> cells = FloodFill(
        g, {seed_cell},
        [&](int cell) {
          const int k = g.cell_sample[cell];
          return k >= 0 && is_inlier[k];
        },
        &reached);
    patches.emplace_back();
    for (int cell : cells) patches.back().push_back(g.cell_sample[cell]);
  }
  std::stable_sort(patches.begin(), patches.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return patches;
}

// The inlier samples of one supporting surface: the largest patch and every level inlier patch
// joined to it through cells whose point stands on the plane (an object on it hides the surface
// or cuts it into pieces), never through a point below the plane (the floor seen past the table's
// edge) or one without a reading. A band of wall crossing the plane's inlier band far behind the
// table is reached through the wall above it, but is not level.
std::vector<int> SupportingSurface(const OrganizedCloud& cloud, const SampleGrid& g,
                                   const std::vector<char>& is_inlier, const Plane& plane,
                                   const std::vector<std::vector<int>>& patches,
                                   const ContextParams& params) {
  std::vector<int> seeds;
  for (int k : patches.front()) seeds.push_back(g.CellOfPixel(g.sample_pixel[k]));
  std::vector<char> reached_cells(g.cell_sample.size(), 0);
  const std::vector<int> cells = FloodFill(
      g, seeds,
      [&](int cell) {
        const int k = g.cell_sample[cell];
        if (k >= 0 && is_inlier[k]) return true;
        const int i = g.PixelOfCell(cell);
        if (!cloud.IsValid(i)) return false;
        const double h = plane.Distance(cloud.p_C[i].cast<double>());
        return h > -BandM(params, cloud.p_C[i].z()) && h < params.max_object_height_m;
      },
      &reached_cells);
  std::vector<char> reached(g.samples.size(), 0);
  for (int cell : cells) {
    if (g.cell_sample[cell] >= 0) reached[g.cell_sample[cell]] = 1;
  }
  std::vector<int> members = patches.front();
  for (std::size_t p = 1; p < patches.size(); ++p) {
    if (!reached[patches[p].front()]) continue;
    std::vector<int> pixels;
    for (int k : patches[p]) pixels.push_back(g.sample_pixel[k]);
    if (LevelPointShare(cloud, pixels, plane.n, 2 * g.stride) < kMinLevelShare) continue;
    members.insert(members.end(), patches[p].begin(), patches[p].end());
  }
  return members;
}

// The best plane of the free samples by RANSAC, refined by least squares on its inliers twice;
// nullopt when none holds min_inliers.
template <typename Acceptable, typename Fit>
std::optional<Plane> RansacPlane(const SampleGrid& g, const std::vector<int>& free,
                                 const Acceptable& acceptable, const Fit& fit,
                                 const ContextParams& params, int min_inliers, std::mt19937_64* rng,
                                 std::vector<int>* inliers) {
  auto count_inliers = [&](const Plane& plane, std::vector<int>* out) {
    int count = 0;
    for (int k : free) {
      const Eigen::Vector3d& p = g.samples[k];
      if (std::abs(plane.Distance(p)) < BandM(params, p.z())) {
        ++count;
        if (out != nullptr) out->push_back(k);
      }
    }
    return count;
  };
  std::uniform_int_distribution<std::size_t> pick(0, free.size() - 1);
  Plane best;
  int best_count = 0;
  for (int iteration = 0; iteration < params.ransac_iterations; ++iteration) {
    const Eigen::Vector3d& a = g.samples[free[pick(*rng)]];
    const Eigen::Vector3d& b = g.samples[free[pick(*rng)]];
    const Eigen::Vector3d& c = g.samples[free[pick(*rng)]];
    Plane plane;
    plane.n = (b - a).cross(c - a);
    const double norm = plane.n.norm();
    if (norm < 1e-9) continue;
    plane.n /= norm;
    plane.d = -plane.n.dot(a);
    if (plane.d < 0.0) plane.n = -plane.n, plane.d = -plane.d;
    if (!acceptable(plane)) continue;
    const int count = count_inliers(plane, nullptr);
    if (count > best_count) best = plane, best_count = count;
  }
  if (best_count < min_inliers) return std::nullopt;
  for (int round = 0; round < 2; ++round) {
    inliers->clear();
    count_inliers(best, inliers);
    const Plane refined = fit(*inliers);
    if (acceptable(refined)) best = refined;
  }
  inliers->clear();
  count_inliers(best, inliers);
  return best;
}

// The context of a supporting surface: its plane frame, the hull of its member samples, its
// full-resolution inliers and the volume of interest above it.
Context MakeContext(const OrganizedCloud& cloud, const SampleGrid& g, const Plane& plane,
                    const std::vector<int>& members, const ContextParams& params) {
  Context context;
  context.normal_C = plane.n;
  context.offset_m = plane.d;
  context.max_object_height_m = params.max_object_height_m;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k : members) mean += g.samples[k];
  mean /= static_cast<double>(members.size());
  context.origin_C = mean - plane.Distance(mean) * plane.n;
  // x axis: the camera's x projected on the plane (any in-plane direction would do).
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - plane.n.x() * plane.n;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - plane.n.y() * plane.n;
  context.axis_x_C = x.normalized();
  context.axis_y_C = plane.n.cross(context.axis_x_C);
  std::vector<Eigen::Vector2d> xy;
  for (int k : members) xy.push_back(context.ToPlaneFrame(g.samples[k]).head<2>());
  context.hull_xy_P = ConvexHull(std::move(xy));

  std::vector<char> in_surface(g.cell_sample.size(), 0);
  for (int k : members) in_surface[g.CellOfPixel(g.sample_pixel[k])] = 1;
  for (int i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    const Eigen::Vector3d p = cloud.p_C[i].cast<double>();
    const double h = plane.Distance(p);
    const double band = BandM(params, p.z());
    if (std::abs(h) < band) {
      if (in_surface[g.CellOfPixel(i)]) context.inlier_pixels.push_back(i);
    } else if (h > band && h < params.max_object_height_m &&
               context.HullContains(context.ToPlaneFrame(p).head<2>())) {
      context.voi_pixels.push_back(i);
    }
  }
  return context;
}

}  // namespace

bool ContextParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(inlier_distance_m > 0.0)) return fail("inlier_distance_m: must be positive");
  if (!(max_tilt_rad > 0.0 && max_tilt_rad < 1.5)) {
    return fail("max_tilt_rad: must be in (0, 1.5)");
  }
  if (!(min_image_up_component >= 0.0 && min_image_up_component < 1.0)) {
    return fail("min_image_up_component: must be in [0, 1)");
  }
  if (sample_stride_px < 1) return fail("sample_stride_px: must be at least 1");
  if (ransac_iterations < 1) return fail("ransac_iterations: must be at least 1");
  if (!(min_inlier_fraction > 0.0 && min_inlier_fraction < 1.0)) {
    return fail("min_inlier_fraction: must be in (0, 1)");
  }
  if (max_contexts < 1) return fail("max_contexts: must be at least 1");
  if (!(min_height_m >= 0.0)) return fail("min_height_m: must be >= 0");
  if (!(max_object_height_m > 0.0)) return fail("max_object_height_m: must be positive");
  return true;
}

bool Context::HullContains(const Eigen::Vector2d& q) const {
  if (hull_xy_P.size() < 3) return false;
  for (std::size_t i = 0; i < hull_xy_P.size(); ++i) {
    const Eigen::Vector2d& a = hull_xy_P[i];
    const Eigen::Vector2d& b = hull_xy_P[(i + 1) % hull_xy_P.size()];
    if ((b.x() - a.x()) * (q.y() - a.y()) - (b.y() - a.y()) * (q.x() - a.x()) < 0.0) return false;
  }
  return true;
}

std::vector<Context> FindContexts(const OrganizedCloud& cloud,
                                  const std::optional<RigidTransform>& X_WC,
                                  const ContextParams& params) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("ContextParams: " + error);
  const SampleGrid g = SampleFrame(cloud, X_WC, params);
  std::vector<Context> contexts;
  if (g.samples.size() < 3) return contexts;
  const int min_inliers =
      static_cast<int>(std::ceil(params.min_inlier_fraction * static_cast<double>(g.samples.size())));

  std::optional<Eigen::Vector3d> up_C;
  if (X_WC) up_C = X_WC->linear().transpose() * Eigen::Vector3d::UnitZ();
  const double cos_tilt = std::cos(params.max_tilt_rad);
  auto acceptable = [&](const Plane& plane) {
    if (X_WC) return plane.n.dot(*up_C) >= cos_tilt && plane.d >= kMinCameraClearanceM;
    if (up_C) return plane.n.dot(*up_C) >= cos_tilt;
    return -plane.n.y() >= params.min_image_up_component;
  };
  // With gravity known planes are fitted level; otherwise by least squares.
  auto fit = [&](const std::vector<int>& which) {
    return X_WC ? FitLevelPlane(g.samples, which, *up_C) : FitPlane(g.samples, which);
  };

  std::vector<char> taken(g.samples.size(), 0);
  std::mt19937_64 rng(params.seed);
  while (static_cast<int>(contexts.size()) < params.max_contexts) {
    std::vector<int> free;
    for (int k = 0; k < static_cast<int>(g.samples.size()); ++k) {
      if (!taken[k]) free.push_back(k);
    }
    if (static_cast<int>(free.size()) < min_inliers) break;
    std::vector<int> inliers;
    const std::optional<Plane> ransac =
        RansacPlane(g, free, acceptable, fit, params, min_inliers, &rng, &inliers);
    if (!ransac) break;
    std::vector<char> is_inlier(g.samples.size(), 0);
    for (int k : inliers) is_inlier[k] = 1;
    const std::vector<std::vector<int>> patches = InlierPatches(g, is_inlier, inliers);
    const std::vector<int>& largest = patches.front();
    if (static_cast<int>(largest.size()) < min_inliers) {
      // The plane is real but fragmented; do not let it be found again.
      for (int k : inliers) taken[k] = 1;
      continue;
    }
    // The largest patch's own plane: a piece of a tilted or vertical surface (a wall meeting the
    // floor, a band of wall inside a level plane's inlier band at long range) can hold the most
    // inliers of an acceptable plane and still not be one; its least-squares plane tells. Only
    // that patch is set aside when it fails, so that a table it touches can still be found.
    for (int k : largest) taken[k] = 1;
    const Plane plane = fit(largest);
    if (!acceptable(plane) || (X_WC && !acceptable(FitPlane(g.samples, largest)))) continue;
    std::vector<int> member_pixels;
    for (int k : largest) member_pixels.push_back(g.sample_pixel[k]);
    if (LevelPointShare(cloud, member_pixels, plane.n, 2 * g.stride) < kMinLevelShare) continue;
    const std::vector<int> members =
        SupportingSurface(cloud, g, is_inlier, *ransac, patches, params);
    for (int k : members) taken[k] = 1;
    // A plane inside an earlier context's volume of interest is the top of an object on it.
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int k : members) centre += g.samples[k];
    centre /= static_cast<double>(members.size());
    const bool on_an_object = std::any_of(contexts.begin(), contexts.end(), [&](const Context& c) {
      const double h = c.HeightOf(centre);
      return h > 0.0 && h < c.max_object_height_m && c.HullContains(c.ToPlaneFrame(centre).head<2>());
    });
    if (on_an_object) continue;
    if (X_WC && (*X_WC * centre).z() < params.min_height_m) continue;
    if (!up_C) up_C = plane.n;
    contexts.push_back(MakeContext(cloud, g, plane, members, params));
  }
  return contexts;
}

}  // namespace cogrec::recognition
