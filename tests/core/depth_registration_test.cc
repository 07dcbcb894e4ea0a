// Registration's gap fill on images whose answer is known.
#include "core/depth_registration.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace cogrec {
namespace {

constexpr int kW = 8, kH = 6;

std::vector<float> Plane(float z) { return std::vector<float>(kW * kH, z); }
float& At(std::vector<float>& image, int u, int v) { return image[v * kW + u]; }

TEST(FillRegistrationGaps, AOnePixelGapOnASurfaceTakesTheNearerNeighbour) {
  std::vector<float> image = Plane(1.0f);
  At(image, 2, 1) = 1.01f;
  At(image, 3, 1) = NAN;  // left 1.01, right 1.00: 1 % apart
  At(image, 5, 3) = NAN;  // a column gap only: the row neighbours are both readings too
  FillRegistrationGaps(kW, kH, &image);
  EXPECT_FLOAT_EQ(At(image, 3, 1), 1.0f);
  EXPECT_FLOAT_EQ(At(image, 5, 3), 1.0f);
}

TEST(FillRegistrationGaps, GapsAtDepthEdgesShadowsAndTheBorderStay) {
  std::vector<float> image = Plane(2.0f);
  for (int v = 0; v < kH; ++v) {
    for (int u = 4; u < kW; ++u) At(image, u, v) = 1.0f;  // a near board on the right
  }
  for (int v = 0; v < kH; ++v) At(image, 3, v) = NAN;     // the gap at its edge: 2 m | 1 m
  for (int v = 1; v < 5; ++v) At(image, 1, v) = At(image, 2, v) = NAN;  // a 2 px wide shadow
  for (int v = 0; v < kH; ++v) At(image, 0, v) = NAN;      // a band along the image's border
  FillRegistrationGaps(kW, kH, &image);
  for (int v = 0; v < kH; ++v) EXPECT_TRUE(std::isnan(At(image, 3, v))) << "row " << v;
  // The shadow's pixels have a reading on one side only, in their rows and in their columns.
  for (int v = 1; v < 5; ++v) {
    EXPECT_TRUE(std::isnan(At(image, 1, v))) << "row " << v;
    EXPECT_TRUE(std::isnan(At(image, 2, v))) << "row " << v;
  }
  for (int v = 0; v < kH; ++v) EXPECT_TRUE(std::isnan(At(image, 0, v))) << "row " << v;
}

TEST(FillRegistrationGaps, FillsReadTheImageAsItWas) {
  // Two gaps side by side: each has a gap for a row neighbour, so neither is filled from the row,
  // whichever is visited first; the rows above and below bridge each of them.
  std::vector<float> image = Plane(1.0f);
  At(image, 3, 2) = At(image, 4, 2) = NAN;
  At(image, 3, 1) = 1.005f;
  FillRegistrationGaps(kW, kH, &image);
  EXPECT_FLOAT_EQ(At(image, 3, 2), 1.0f);  // from the column: 1.005 above, 1.0 below
  EXPECT_FLOAT_EQ(At(image, 4, 2), 1.0f);
  std::vector<float> edge = Plane(1.0f);
  for (int u = 0; u < kW; ++u) At(edge, u, 1) = 1.5f;  // the row above a jump away
  At(edge, 3, 2) = At(edge, 4, 2) = NAN;
  FillRegistrationGaps(kW, kH, &edge);
  EXPECT_TRUE(std::isnan(At(edge, 3, 2)));
  EXPECT_TRUE(std::isnan(At(edge, 4, 2)));
}

}  // namespace
}  // namespace cogrec
