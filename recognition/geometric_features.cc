#include "recognition/geometric_features.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/input_error.h"
#include "recognition/polygon.h"

namespace cogrec::recognition {
namespace {

using Polygon = std::vector<Eigen::Vector2d>;

Eigen::Vector2d Centroid(const Polygon& polygon) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : polygon) mean += p;
  if (polygon.empty()) return mean;
  mean /= static_cast<double>(polygon.size());
  const double area = PolygonArea(polygon);
  if (polygon.size() < 3 || area <= 0.0) return mean;
  // Area centroid of the triangle fan around the vertex mean.
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    weighted += 0.5 * Cross(mean, a, b) * (mean + a + b) / 3.0;
  }
  return weighted / area;
}

bool ConvexContains(const Polygon& hull, const Eigen::Vector2d& p) {
  if (hull.size() < 3) return false;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    if (Cross(hull[i], hull[(i + 1) % hull.size()], p) < 0.0) return false;
  }
  return true;
}

// Sides (width <= length) of the minimum-area rectangle around a convex polygon.
std::pair<double, double> RectangleSides(const Polygon& hull) {
  const Rectangle2d r = MinAreaRectangle(hull);
  return {std::min(r.along_m, r.across_m), std::max(r.along_m, r.across_m)};
}

struct ColumnHash {
  std::size_t operator()(const std::pair<long, long>& column) const {
    return std::hash<long>()(column.first) * 1000003u ^ std::hash<long>()(column.second);
  }
};

std::pair<long, long> ColumnKey(const Eigen::Vector3d& p, double cell_size_m) {
  return {static_cast<long>(std::floor(p.x() / cell_size_m)),
          static_cast<long>(std::floor(p.y() / cell_size_m))};
}

}  // namespace

bool GeometricFeatureParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(top_layer_cells >= 0.0)) return fail("top_layer_cells: must be at least 0");
  if (!(middle_layer_cells >= 0.0)) return fail("middle_layer_cells: must be at least 0");
  if (!(circle_margin_cells >= 0.0)) return fail("circle_margin_cells: must be at least 0");
  if (top_cell_rank < 1) return fail("top_cell_rank: must be at least 1");
  return true;
}

double RankedTop(std::vector<double> heights, int rank) {
  std::erase_if(heights, [](double h) { return !std::isfinite(h); });
  if (heights.empty() || rank < 1) return 0.0;
  const auto k = std::min<std::size_t>(static_cast<std::size_t>(rank), heights.size()) - 1;
  std::nth_element(heights.begin(), heights.begin() + k, heights.end(), std::greater<>());
  return heights[k];
}

double SegmentTopHeight(const Octree& octree, const ObjectSegment& segment,
                        const Context& context, int rank) {
  std::vector<double> heights;
  heights.reserve(segment.cells.size());
  for (int c : segment.cells) {
    heights.push_back(context.HeightOf(octree.cell(c).mean_C.cast<double>()));
  }
  return std::max(0.0, RankedTop(std::move(heights), rank));
}

GeometricFeatures ComputeGeometricFeatures(std::span<const Eigen::Vector3d> cells_P,
                                           double cell_size_m,
                                           const GeometricFeatureParams& params) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("GeometricFeatureParams: " + error);
  if (!(cell_size_m > 0.0))
    throw InputError("ComputeGeometricFeatures: cell_size_m must be positive");
  GeometricFeatures f;
  if (cells_P.empty()) return f;
  const double s = cell_size_m;

  std::vector<double> heights;
  heights.reserve(cells_P.size());
  for (const Eigen::Vector3d& p : cells_P) heights.push_back(p.z());
  const double top_z = RankedTop(std::move(heights), params.top_cell_rank);
  f.height_m = top_z;

  Polygon top_xy, middle_xy, all_xy;
  all_xy.reserve(cells_P.size());
  std::vector<std::pair<long, long>> top_columns;
  // Each occupied column's highest cell, by column (unordered first, then sorted once by key).
  std::unordered_map<std::pair<long, long>, double, ColumnHash> column_top;
  for (const Eigen::Vector3d& p : cells_P) {
    all_xy.push_back(p.head<2>());
    const auto [it, added] = column_top.try_emplace(ColumnKey(p, s), p.z());
    if (!added) it->second = std::max(it->second, p.z());
    if (p.z() >= top_z - params.top_layer_cells * s) {
      top_xy.push_back(p.head<2>());
      top_columns.push_back(ColumnKey(p, s));
    }
    if (std::abs(p.z() - 0.5 * f.height_m) <= params.middle_layer_cells * s) {
      middle_xy.push_back(p.head<2>());
    }
  }

  const Polygon top_hull = ConvexHull(top_xy);
  f.top_area_m2 = PolygonArea(top_hull);
  std::tie(f.top_width_m, f.top_length_m) = RectangleSides(top_hull);
  f.middle_width_m = RectangleSides(ConvexHull(middle_xy)).first;

  // Circle of the top hull's area around its centroid.
  const Eigen::Vector2d centre = Centroid(top_hull);
  const double radius = std::sqrt(f.top_area_m2 / std::numbers::pi);
  int outside = 0;
  for (const Eigen::Vector2d& xy : all_xy) {
    if ((xy - centre).norm() > radius + params.circle_margin_cells * s) ++outside;
  }
  f.circle_surface = static_cast<double>(outside) / static_cast<double>(all_xy.size());

  // Mean column height over the occupied columns, each to its highest cell (summed in the
  // columns' order, so that the sum does not depend on the order of the cells).
  std::vector<std::pair<std::pair<long, long>, double>> column_tops(column_top.begin(),
                                                                    column_top.end());
  std::sort(column_tops.begin(), column_tops.end());
  double height_sum = 0.0;
  for (const auto& [column, top] : column_tops) height_sum += top;
  const int columns = static_cast<int>(column_tops.size());
  f.volume_m3 = PolygonArea(ConvexHull(all_xy)) * std::max(0.0, height_sum / columns);

  // Grid squares whose centres lie in the top hull, and how many of them hold a top cell.
  std::sort(top_columns.begin(), top_columns.end());
  if (top_hull.size() >= 3) {
    Eigen::Vector2d lo = top_hull.front(), hi = top_hull.front();
    for (const Eigen::Vector2d& p : top_hull) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    int inside = 0, occupied = 0;
    for (long x = static_cast<long>(std::floor(lo.x() / s)); x * s <= hi.x(); ++x) {
      for (long y = static_cast<long>(std::floor(lo.y() / s)); y * s <= hi.y(); ++y) {
        if (!ConvexContains(top_hull, {(x + 0.5) * s, (y + 0.5) * s})) continue;
        ++inside;
        if (std::binary_search(top_columns.begin(), top_columns.end(), std::pair{x, y})) {
          ++occupied;
        }
      }
    }
    if (inside > 0) f.concave_index = 1.0 - static_cast<double>(occupied) / inside;
  }
  return f;
}

GeometricFeatures ComputeGeometricFeatures(const Octree& octree, const ObjectSegment& segment,
                                           const Context& context,
                                           const GeometricFeatureParams& params) {
  std::vector<Eigen::Vector3d> cells_P;
  cells_P.reserve(segment.cells.size());
  for (int c : segment.cells) {
    cells_P.push_back(context.ToPlaneFrame(octree.cell(c).mean_C.cast<double>()));
  }
  return ComputeGeometricFeatures(cells_P, octree.params().cell_size_m, params);
}

}  // namespace cogrec::recognition
