#pragma once

#include <vector>

#include <Eigen/Core>

namespace cogrec::recognition {

// Plane polygons as their corners in order (either orientation unless stated) [m].

// The enclosed area [m^2] (shoelace formula); 0 for fewer than 3 corners.
double PolygonArea(const std::vector<Eigen::Vector2d>& polygon);

// The part of the convex polygon `polygon` inside the convex counter-clockwise `clip`
// (Sutherland-Hodgman: clipped by each edge's half-plane in turn); empty when they do not meet.
std::vector<Eigen::Vector2d> ClipConvex(std::vector<Eigen::Vector2d> polygon,
                                        const std::vector<Eigen::Vector2d>& clip);

}  // namespace cogrec::recognition
