#include "recognition/scene_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>

#include "recognition/geometric_features.h"
#include "recognition/polygon.h"

namespace cogrec::recognition {
namespace {

struct Rectangle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double width = 0.0, depth = 0.0, yaw = 0.0;
};

// Minimum-area enclosing rectangle of the points, its yaw in [-pi/4, pi/4).
Rectangle MinAreaRectangleOf(const std::vector<Eigen::Vector2d>& points) {
  const Rectangle2d r = MinAreaRectangle(ConvexHull(points));
  Rectangle best{r.center, r.along_m, r.across_m, std::atan2(r.axis.y(), r.axis.x())};
  // One box, four yaws: keep the one in [-pi/4, pi/4), swapping width and depth by quarter turns.
  while (best.yaw >= M_PI / 4.0) best.yaw -= M_PI / 2.0, std::swap(best.width, best.depth);
  while (best.yaw < -M_PI / 4.0) best.yaw += M_PI / 2.0, std::swap(best.width, best.depth);
  return best;
}

// Height of W's point (x, y) on the plane n . p + d = 0 (n with a positive z).
double PlaneZ(const Eigen::Vector3d& n_W, double d_W, const Eigen::Vector2d& xy) {
  return -(n_W.x() * xy.x() + n_W.y() * xy.y() + d_W) / n_W.z();
}

}  // namespace

RigidTransform LevelledCameraFrame(const Context& context) {
  const Eigen::Vector3d z = context.normal_C.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitZ() - z.z() * z;
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_CW;
  R_CW << x, y, z;
  const Eigen::Vector3d origin_C = -context.offset_m * z;
  RigidTransform X_WC = RigidTransform::Identity();
  X_WC.linear() = R_CW.transpose();
  X_WC.translation() = -(R_CW.transpose() * origin_C);
  return X_WC;
}

ObjectBox FitObjectBox(const Octree& octree, const Context& context, const ObjectSegment& segment,
                       const RigidTransform& X_WC) {
  std::vector<Eigen::Vector2d> xy_W;
  xy_W.reserve(segment.cells.size());
  for (int c : segment.cells) {
    xy_W.push_back((X_WC * octree.cell(c).mean_C.cast<double>()).head<2>());
  }
  // The top as the geometric features take it, so that a stray cell above a rim does not set it.
  const double top = SegmentTopHeight(octree, segment, context);
  const Rectangle rectangle = MinAreaRectangleOf(xy_W);
  const Eigen::Vector3d n_W = X_WC.linear() * context.normal_C;
  const double d_W = context.offset_m - n_W.dot(X_WC.translation());
  ObjectBox box;
  box.width_m = rectangle.width;
  box.depth_m = rectangle.depth;
  box.height_m = top;
  box.yaw_rad = rectangle.yaw;
  box.center_W << rectangle.center, PlaneZ(n_W, d_W, rectangle.center) + 0.5 * top;
  return box;
}

ContextObservation ObserveContext(const OrganizedCloud& cloud, const Context& context, int id,
                                  const RigidTransform& X_WC) {
  ContextObservation out;
  out.id = id;
  out.normal_W = X_WC.linear() * context.normal_C;
  out.offset_m = context.offset_m - out.normal_W.dot(X_WC.translation());
  out.height_m = (X_WC * context.origin_C).z();
  std::vector<Eigen::Vector2d> corners;
  for (const Eigen::Vector2d& q : context.hull_xy_P) {
    const Eigen::Vector3d p_C =
        context.origin_C + q.x() * context.axis_x_C + q.y() * context.axis_y_C;
    corners.push_back((X_WC * p_C).head<2>());
  }
  out.hull_xy_W = ConvexHull(corners);
  // One point per occupied square centimetre, the first seen.
  constexpr double kThinning_m = 0.01;
  std::unordered_set<std::int64_t> occupied;
  for (int i : context.inlier_pixels) {
    const Eigen::Vector3d p_C = cloud.p_C[i].cast<double>();
    const Eigen::Vector3d on_plane_C = p_C - context.HeightOf(p_C) * context.normal_C;
    const Eigen::Vector2d xy = (X_WC * on_plane_C).head<2>();
    // A square centimetre's key. A point farther than 10^7 m has none and is left out (the
    // readings are within kFarthestReadingM, but a frame's X_WC may be absurd); through int64
    // first, since a negative double cast straight to an unsigned is undefined (both found by
    // the sanitizers and fuzz/recognizer_fuzz).
    const double column_cm = std::floor(xy.x() / kThinning_m);
    const double row_cm = std::floor(xy.y() / kThinning_m);
    constexpr double kFarthest_cm = 1e9;
    if (!(std::abs(column_cm) < kFarthest_cm && std::abs(row_cm) < kFarthest_cm)) continue;
    const std::int64_t key = (static_cast<std::int64_t>(column_cm) << 32) ^
                             static_cast<std::uint32_t>(static_cast<std::int64_t>(row_cm));
    if (occupied.insert(key).second) out.seen_surface_xy_W.push_back(xy);
  }
  return out;
}

SceneObservation BuildSceneObservation(
    const OrganizedCloud& cloud, const std::vector<ContextSegments>& front_end,
    const std::vector<std::vector<SegmentOcclusion>>& occlusion, const RigidTransform& X_WC,
    const CameraIntrinsics& intrinsics, double illumination) {
  SceneObservation out;
  out.X_WC = X_WC;
  out.intrinsics = intrinsics;
  out.illumination = std::clamp(illumination, 0.0, 1.0);
  int object_id = 0;
  for (std::size_t c = 0; c < front_end.size(); ++c) {
    const ContextSegments& context = front_end[c];
    const int context_id = static_cast<int>(c) + 1;
    out.contexts.push_back(ObserveContext(cloud, context.context, context_id, X_WC));
    for (std::size_t s = 0; s < context.segments.size(); ++s) {
      const ObjectSegment& segment = context.segments[s];
      const ObjectBox box = FitObjectBox(context.octree, context.context, segment, X_WC);
      ObservedObject object;
      object.id = ++object_id;
      object.context_id = context_id;
      object.center_W = box.center_W;
      object.width_m = box.width_m;
      object.depth_m = box.depth_m;
      object.height_m = box.height_m;
      object.yaw_rad = box.yaw_rad;
      object.point_count = segment.point_count;
      if (c < occlusion.size() && s < occlusion[c].size()) {
        const SegmentOcclusion& o = occlusion[c][s];
        object.occluded = !o.cells.empty();
        for (const OcclusionBoundaryCell& cell : o.cells) {
          out.occlusion_boundary_cells_W.push_back(X_WC * cell.p_C);
        }
      }
      out.objects.push_back(object);
    }
  }
  return out;
}

}  // namespace cogrec::recognition
