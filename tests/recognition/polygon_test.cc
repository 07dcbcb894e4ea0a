// The plane-polygon helpers: the one convex hull and minimum-area rectangle of recognition/.
#include "recognition/polygon.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace cogrec::recognition {
namespace {

using Points = std::vector<Eigen::Vector2d>;

TEST(ConvexHullTest, SquareWithInnerAndEdgePointsIsItsFourCornersCounterClockwise) {
  const Points points = {{1, 1}, {0, 0}, {0.5, 0.5}, {1, 0}, {0.5, 0}, {0, 1}, {0.2, 0.7}};
  const Points hull = ConvexHull(points);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_EQ(hull[0], Eigen::Vector2d(0, 0));
  EXPECT_EQ(hull[1], Eigen::Vector2d(1, 0));
  EXPECT_EQ(hull[2], Eigen::Vector2d(1, 1));
  EXPECT_EQ(hull[3], Eigen::Vector2d(0, 1));
  EXPECT_DOUBLE_EQ(PolygonArea(hull), 1.0);
  for (std::size_t i = 0; i < hull.size(); ++i) {
    EXPECT_GT(Cross(hull[i], hull[(i + 1) % 4], hull[(i + 2) % 4]), 0.0) << "turns left at " << i;
  }
}

TEST(ConvexHullTest, DuplicatePointsAppearOnce) {
  const Points hull = ConvexHull({{0, 0}, {2, 0}, {0, 0}, {1, 2}, {2, 0}, {1, 2}, {0, 0}});
  ASSERT_EQ(hull.size(), 3u);
  EXPECT_EQ(hull[0], Eigen::Vector2d(0, 0));
  EXPECT_EQ(hull[1], Eigen::Vector2d(2, 0));
  EXPECT_EQ(hull[2], Eigen::Vector2d(1, 2));
  // One point many times is that point once.
  EXPECT_EQ(ConvexHull({{3, 4}, {3, 4}, {3, 4}}), (Points{{3, 4}}));
}

TEST(ConvexHullTest, CollinearPointsGiveTheTwoEnds) {
  EXPECT_EQ(ConvexHull({{1, 1}, {3, 3}, {0, 0}, {2, 2}, {3, 3}}), (Points{{0, 0}, {3, 3}}));
  EXPECT_EQ(ConvexHull({{0, 2}, {0, -1}, {0, 0}}), (Points{{0, -1}, {0, 2}}));
}

TEST(ConvexHullTest, FewerThanThreePointsComeBackSorted) {
  EXPECT_TRUE(ConvexHull({}).empty());
  EXPECT_EQ(ConvexHull({{1, 2}}), (Points{{1, 2}}));
  EXPECT_EQ(ConvexHull({{1, 2}, {0, 5}}), (Points{{0, 5}, {1, 2}}));
}

TEST(MinAreaRectangleTest, RotatedRectangleIsFoundAlongAnEdge) {
  // A 2 x 1 rectangle turned by 30 degrees about (0.5, -0.25).
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  Points corners;
  for (const Eigen::Vector2d& p : Points{{-1, -0.5}, {1, -0.5}, {1, 0.5}, {-1, 0.5}, {0, 0.5}}) {
    corners.push_back(Eigen::Vector2d(0.5, -0.25) + Eigen::Vector2d(c * p.x() - s * p.y(),
                                                                    s * p.x() + c * p.y()));
  }
  const Rectangle2d r = MinAreaRectangle(ConvexHull(corners));
  EXPECT_NEAR(r.along_m * r.across_m, 2.0, 1e-12);
  EXPECT_NEAR(std::max(r.along_m, r.across_m), 2.0, 1e-12);
  EXPECT_NEAR(std::min(r.along_m, r.across_m), 1.0, 1e-12);
  EXPECT_NEAR(r.center.x(), 0.5, 1e-12);
  EXPECT_NEAR(r.center.y(), -0.25, 1e-12);
  EXPECT_NEAR(r.axis.norm(), 1.0, 1e-12);
  // The axis lies along one of the rectangle's sides: at 30 or 120 degrees (either way round).
  const double angle = std::fmod(std::atan2(r.axis.y(), r.axis.x()) + 2 * M_PI, M_PI / 2);
  EXPECT_NEAR(angle, M_PI / 6, 1e-12);
}

TEST(MinAreaRectangleTest, AnObtuseTriangleLiesAlongItsLongestSide) {
  // Along (0,0)-(4,0) the box is 5 x 1; along the longest side, from (5,1) to (0,0), it is twice
  // the triangle's area of 2.
  const Rectangle2d r = MinAreaRectangle(ConvexHull({{0, 0}, {4, 0}, {5, 1}}));
  EXPECT_NEAR(r.along_m * r.across_m, 4.0, 1e-12);
  EXPECT_NEAR(r.along_m, std::sqrt(26.0), 1e-12);
  EXPECT_NEAR(r.axis.x(), -5.0 / std::sqrt(26.0), 1e-12);
  EXPECT_NEAR(r.axis.y(), -1.0 / std::sqrt(26.0), 1e-12);
}

TEST(MinAreaRectangleTest, DegenerateInputsGiveFlatOrEmptyRectangles) {
  const Rectangle2d none = MinAreaRectangle({});
  EXPECT_EQ(none.along_m, 0.0);
  EXPECT_EQ(none.across_m, 0.0);
  const Rectangle2d point = MinAreaRectangle(ConvexHull({{2, 3}, {2, 3}}));
  EXPECT_EQ(point.center, Eigen::Vector2d(2, 3));
  EXPECT_EQ(point.along_m, 0.0);
  EXPECT_EQ(point.across_m, 0.0);
  EXPECT_EQ(point.axis, Eigen::Vector2d(1, 0));
  // Collinear points: a segment of length 5, no width.
  const Rectangle2d segment = MinAreaRectangle(ConvexHull({{0, 0}, {3, 4}, {1.5, 2}}));
  EXPECT_DOUBLE_EQ(segment.along_m, 5.0);
  EXPECT_NEAR(segment.across_m, 0.0, 1e-12);
  EXPECT_NEAR(segment.center.x(), 1.5, 1e-12);
  EXPECT_NEAR(segment.center.y(), 2.0, 1e-12);
}

}  // namespace
}  // namespace cogrec::recognition
