#include "frame_io/preview.h"

#include <algorithm>
#include <cstdlib>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace cogrec {
namespace {

constexpr int kWidth = 6, kHeight = 5;

std::vector<std::uint8_t> GreyRgb() { return std::vector<std::uint8_t>(kWidth * kHeight * 3, 100); }

TEST(PreviewTest, SegmentIdsAreTintedInsideOutlinedAtTheirEdgeAndTheRestKept) {
  // Segment 3 fills columns 1..4 of rows 1..3; everything else is no segment.
  std::vector<int> ids(kWidth * kHeight, 0);
  for (int v = 1; v <= 3; ++v) {
    for (int u = 1; u <= 4; ++u) ids[v * kWidth + u] = 3;
  }
  const cv::Mat bgr = SegmentIdsOverRgb(GreyRgb(), kWidth, kHeight, ids);
  const cv::Vec3b colour = IdColour(3);
  // The outline is the segment's colour, the inside halfway between it and the image.
  EXPECT_EQ(bgr.at<cv::Vec3b>(1, 1), colour);
  EXPECT_EQ(bgr.at<cv::Vec3b>(3, 4), colour);
  for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(bgr.at<cv::Vec3b>(2, 2)[ch], (100 + colour[ch]) / 2);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(100, 100, 100));
  EXPECT_EQ(bgr.at<cv::Vec3b>(4, 5), cv::Vec3b(100, 100, 100));
}

TEST(PreviewTest, SegmentListsDrawAsTheirIds) {
  const std::vector<std::vector<int>> segments = {{0, 1, 7}, {20, 21, 26, 27}};
  std::vector<int> ids(kWidth * kHeight, 0);
  for (std::size_t k = 0; k < segments.size(); ++k) {
    for (int i : segments[k]) ids[i] = static_cast<int>(k) + 1;
  }
  const cv::Mat from_lists = SegmentsOverRgb(GreyRgb(), kWidth, kHeight, segments);
  const cv::Mat from_ids = SegmentIdsOverRgb(GreyRgb(), kWidth, kHeight, ids);
  EXPECT_EQ(cv::norm(from_lists, from_ids, cv::NORM_INF), 0.0);
}

TEST(PreviewTest, IdFalseColourUsesIdColourAndBlackForNone) {
  const cv::Mat colour = IdFalseColour({0, 1, 2, 1}, 2, 2);
  EXPECT_EQ(colour.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(colour.at<cv::Vec3b>(0, 1), IdColour(1));
  EXPECT_EQ(colour.at<cv::Vec3b>(1, 0), IdColour(2));
  EXPECT_NE(IdColour(1), IdColour(2));
}

// Segments 1 to 8 of one picture are told apart by hue: no two within 30 deg (15 in OpenCV's 180;
// the palette keeps 32, less a step of rounding through HSV and back).
TEST(PreviewTest, TheFirstEightIdsHaveDistinctHues) {
  std::vector<int> hues;
  for (int id = 1; id <= 8; ++id) {
    cv::Mat bgr(1, 1, CV_8UC3, cv::Scalar::all(0));
    bgr.at<cv::Vec3b>(0, 0) = IdColour(id);
    cv::Mat hsv;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    hues.push_back(hsv.at<cv::Vec3b>(0, 0)[0]);
  }
  for (std::size_t a = 0; a < hues.size(); ++a) {
    for (std::size_t b = a + 1; b < hues.size(); ++b) {
      const int d = std::abs(hues[a] - hues[b]);
      EXPECT_GE(std::min(d, 180 - d), 15) << "ids " << a + 1 << " and " << b + 1;
    }
  }
}

}  // namespace
}  // namespace cogrec
