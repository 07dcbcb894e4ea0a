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
  At(image, 3, 1) = NAN;  // left 1.01, right 1.00: 1 % apart, the right one nearer
  At(image, 6, 3) = 0.995f;
  At(image, 5, 3) = NAN;  // left 1.00, right 0.995: the left one farther
  At(image, 1, 4) = 0.99f;
  At(image, 2, 4) = NAN;  // left 0.99, right 1.00: the left one nearer
  FillRegistrationGaps(kW, kH, &image);
  EXPECT_FLOAT_EQ(At(image, 3, 1), 1.0f);
  EXPECT_FLOAT_EQ(At(image, 5, 3), 0.995f);
  EXPECT_FLOAT_EQ(At(image, 2, 4), 0.99f);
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
  // Two gaps side by side, (3, 2) and (4, 2). The left one is bridged by its column (1.005 above,
  // 1.0 below); the right one has a gap for its left neighbour and a jump in its column (1.5
  // above), so it stays empty. A fill that read its own output would have bridged it by its row
  // from the left one's new value.
  std::vector<float> image = Plane(1.0f);
  At(image, 3, 2) = At(image, 4, 2) = NAN;
  At(image, 3, 1) = 1.005f;
  At(image, 4, 1) = 1.5f;
  FillRegistrationGaps(kW, kH, &image);
  EXPECT_FLOAT_EQ(At(image, 3, 2), 1.0f);
  EXPECT_TRUE(std::isnan(At(image, 4, 2)));
}

}  // namespace
}  // namespace cogrec
