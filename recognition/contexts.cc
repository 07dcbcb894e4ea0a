#include "recognition/contexts.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <Eigen/Eigenvalues>

#include "core/input_error.h"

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

// Andrew's monotone chain; counter-clockwise, no repeated first point.
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> pts) {
  if (pts.size() < 3) return pts;
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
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
  const int s = params.sample_stride_px;
  const int gw = (cloud.width + s - 1) / s, gh = (cloud.height + s - 1) / s;

  // The sampled grid: grid cell -> sample index (-1 = no reading). With the pose known, points
  // that cannot lie on a supporting surface (below min_height_m, or too close under the camera's
  // height to be looked down on) are left out, so that the share of inliers counts among the
  // points that could.
  std::vector<Eigen::Vector3d> samples;
  std::vector<int> sample_pixel;
  std::vector<int> grid(static_cast<std::size_t>(gw) * gh, -1);
  const double top_m = X_WC ? X_WC->translation().z() - kMinCameraClearanceM : 0.0;
  for (int gv = 0; gv < gh; ++gv) {
    for (int gu = 0; gu < gw; ++gu) {
      const int i = gv * s * cloud.width + gu * s;
      if (!cloud.IsValid(i)) continue;
      if (X_WC) {
        const double z_W = (*X_WC * cloud.p_C[i].cast<double>()).z();
        const double band = BandM(params, cloud.p_C[i].z());
        if (z_W < params.min_height_m - band || z_W > top_m + band) continue;
      }
      grid[gv * gw + gu] = static_cast<int>(samples.size());
      samples.push_back(cloud.p_C[i].cast<double>());
      sample_pixel.push_back(i);
    }
  }
  std::vector<Context> contexts;
  if (samples.size() < 3) return contexts;
  const int min_inliers =
      static_cast<int>(std::ceil(params.min_inlier_fraction * static_cast<double>(samples.size())));

  std::optional<Eigen::Vector3d> up_C;
  if (X_WC) up_C = X_WC->linear().transpose() * Eigen::Vector3d::UnitZ();
  const double cos_tilt = std::cos(params.max_tilt_rad);

  std::vector<char> taken(samples.size(), 0);
  std::mt19937_64 rng(params.seed);
  while (static_cast<int>(contexts.size()) < params.max_contexts) {
    std::vector<int> free;
    for (int k = 0; k < static_cast<int>(samples.size()); ++k) {
      if (!taken[k]) free.push_back(k);
    }
    if (static_cast<int>(free.size()) < min_inliers) break;
    auto acceptable = [&](const Plane& plane) {
      if (X_WC) return plane.n.dot(*up_C) >= cos_tilt && plane.d >= kMinCameraClearanceM;
      if (up_C) return plane.n.dot(*up_C) >= cos_tilt;
      return -plane.n.y() >= params.min_image_up_component;
    };
    // With gravity known planes are fitted level; otherwise by least squares.
    auto fit = [&](const std::vector<int>& which) {
      return X_WC ? FitLevelPlane(samples, which, *up_C) : FitPlane(samples, which);
    };
    auto count_inliers = [&](const Plane& plane, std::vector<int>* inliers) {
      int count = 0;
      for (int k : free) {
        const Eigen::Vector3d& p = samples[k];
        if (std::abs(plane.Distance(p)) < BandM(params, p.z())) {
          ++count;
          if (inliers != nullptr) inliers->push_back(k);
        }
      }
      return count;
    };
    std::uniform_int_distribution<std::size_t> pick(0, free.size() - 1);
    Plane best;
    int best_count = 0;
    for (int iteration = 0; iteration < params.ransac_iterations; ++iteration) {
      const Eigen::Vector3d& a = samples[free[pick(rng)]];
      const Eigen::Vector3d& b = samples[free[pick(rng)]];
      const Eigen::Vector3d& c = samples[free[pick(rng)]];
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
    if (best_count < min_inliers) break;
    // Least-squares refinement on the inliers, twice.
    std::vector<int> inliers;
    for (int round = 0; round < 2; ++round) {
      inliers.clear();
      count_inliers(best, &inliers);
      const Plane refined = fit(inliers);
      if (acceptable(refined)) best = refined;
    }
    inliers.clear();
    count_inliers(best, &inliers);

    // Keep the largest 8-connected component of the inliers on the sampled grid.
    std::vector<char> is_inlier(samples.size(), 0);
    for (int k : inliers) is_inlier[k] = 1;
    std::vector<int> component(samples.size(), -1);
    std::vector<int> best_members, members, stack;
    for (int seed : inliers) {
      if (component[seed] >= 0) continue;
      members.clear();
      stack.assign(1, seed);
      component[seed] = seed;
      while (!stack.empty()) {
        const int k = stack.back();
        stack.pop_back();
        members.push_back(k);
        const int gu = (sample_pixel[k] % cloud.width) / s, gv = (sample_pixel[k] / cloud.width) / s;
        for (int dv = -1; dv <= 1; ++dv) {
          for (int du = -1; du <= 1; ++du) {
            const int u = gu + du, v = gv + dv;
            if (u < 0 || v < 0 || u >= gw || v >= gh) continue;
            const int q = grid[v * gw + u];
            if (q < 0 || !is_inlier[q] || component[q] >= 0) continue;
            component[q] = seed;
            stack.push_back(q);
          }
        }
      }
      if (members.size() > best_members.size()) best_members = members;
    }
    if (static_cast<int>(best_members.size()) < min_inliers) {
      // The plane is real but fragmented; do not let it be found again.
      for (int k : inliers) taken[k] = 1;
      continue;
    }
    for (int k : best_members) taken[k] = 1;
    // The component's own plane: a piece of a tilted or vertical surface (a wall meeting the
    // floor, a band of wall inside a level plane's inlier band at long range) can hold the most
    // inliers of an acceptable plane and still not be one; its least-squares plane tells.
    const Plane plane = fit(best_members);
    if (!acceptable(plane) || (X_WC && !acceptable(FitPlane(samples, best_members)))) continue;
    std::vector<int> member_pixels;
    member_pixels.reserve(best_members.size());
    for (int k : best_members) member_pixels.push_back(sample_pixel[k]);
    if (LevelPointShare(cloud, member_pixels, plane.n, 2 * s) < kMinLevelShare) continue;
    // A plane inside an earlier context's volume of interest is the top of an object on it.
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int k : best_members) centre += samples[k];
    centre /= static_cast<double>(best_members.size());
    const bool on_an_object = std::any_of(contexts.begin(), contexts.end(), [&](const Context& c) {
      const double h = c.HeightOf(centre);
      return h > 0.0 && h < c.max_object_height_m && c.HullContains(c.ToPlaneFrame(centre).head<2>());
    });
    if (on_an_object) continue;
    if (X_WC && (*X_WC * centre).z() < params.min_height_m) continue;
    if (!up_C) up_C = plane.n;

    Context context;
    context.normal_C = plane.n;
    context.offset_m = plane.d;
    context.max_object_height_m = params.max_object_height_m;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int k : best_members) mean += samples[k];
    mean /= static_cast<double>(best_members.size());
    context.origin_C = mean - plane.Distance(mean) * plane.n;
    // x axis: the camera's x projected on the plane (any in-plane direction would do).
    Eigen::Vector3d x = Eigen::Vector3d::UnitX() - plane.n.x() * plane.n;
    if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - plane.n.y() * plane.n;
    context.axis_x_C = x.normalized();
    context.axis_y_C = plane.n.cross(context.axis_x_C);
    std::vector<Eigen::Vector2d> xy;
    xy.reserve(best_members.size());
    for (int k : best_members) xy.push_back(context.ToPlaneFrame(samples[k]).head<2>());
    context.hull_xy_P = ConvexHull(std::move(xy));

    // Full resolution: inliers near the component's samples, and the volume of interest.
    std::vector<char> in_component(grid.size(), 0);
    for (int k : best_members) {
      in_component[((sample_pixel[k] / cloud.width) / s) * gw + (sample_pixel[k] % cloud.width) / s] = 1;
    }
    for (int i = 0; i < cloud.size(); ++i) {
      if (!cloud.IsValid(i)) continue;
      const Eigen::Vector3d p = cloud.p_C[i].cast<double>();
      const double h = plane.Distance(p);
      const double band = BandM(params, p.z());
      if (std::abs(h) < band) {
        const int u = (i % cloud.width) / s, v = (i / cloud.width) / s;
        if (in_component[v * gw + u]) context.inlier_pixels.push_back(i);
      } else if (h > band && h < params.max_object_height_m &&
                 context.HullContains(context.ToPlaneFrame(p).head<2>())) {
        context.voi_pixels.push_back(i);
      }
    }
    contexts.push_back(std::move(context));
  }
  return contexts;
}

}  // namespace cogrec::recognition
