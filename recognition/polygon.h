#pragma once

#include <vector>

#include <Eigen/Core>

namespace cogrec::recognition {

// Plane polygons as their corners in order (either orientation unless stated) [m].

// The z of (a - o) x (b - o): positive when o, a, b turn counter-clockwise, 0 when collinear.
double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

// The convex hull of `points`, counter-clockwise from the lowest-x (then lowest-y) corner, without
// repeated or collinear points (Andrew's monotone chain). Fewer than 3 distinct points, or all on
// one line, give the distinct extreme points (1 or 2).
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points);

// The minimum-area rectangle around a convex polygon.
struct Rectangle2d {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  // unit direction of the `along_m` sides
  double along_m = 0.0, across_m = 0.0;             // side lengths along and across `axis` [m]
};

// The minimum-area rectangle around the convex polygon `hull` (as ConvexHull gives it): one of
// its sides lies along an edge of the polygon, the first such edge of least area. A single point
// gives a rectangle of no size at it along x; no point gives the default.
Rectangle2d MinAreaRectangle(const std::vector<Eigen::Vector2d>& hull);

// The enclosed area [m^2] (shoelace formula); 0 for fewer than 3 corners.
double PolygonArea(const std::vector<Eigen::Vector2d>& polygon);

// The part of the convex polygon `polygon` inside the convex counter-clockwise `clip`
// (Sutherland-Hodgman: clipped by each edge's half-plane in turn); empty when they do not meet.
std::vector<Eigen::Vector2d> ClipConvex(std::vector<Eigen::Vector2d> polygon,
                                        const std::vector<Eigen::Vector2d>& clip);

}  // namespace cogrec::recognition
