#include "errand/pictures.h"

#include <gtest/gtest.h>

#include "frame_io/preview.h"

namespace cogrec::errand {
namespace {

TEST(PicturesTest, DrawSegmentsTintsSegmentsAsEverySegmentPictureDoes) {
  constexpr int kWidth = 8, kHeight = 6;
  const std::vector<std::uint8_t> rgb(kWidth * kHeight * 3, 90);
  recognition::RecognitionResult result;
  result.segments_image.assign(kWidth * kHeight, 0);
  std::vector<int> ids(kWidth * kHeight, 0);
  for (int v = 1; v <= 4; ++v) {
    for (int u = 1; u <= 6; ++u) {
      const int id = u <= 3 ? 1 : 2;
      result.segments_image[v * kWidth + u] = static_cast<std::uint16_t>(id);
      ids[v * kWidth + u] = id;
    }
  }
  // No objects and no highlight: nothing is drawn over the segments.
  const cv::Mat drawn = DrawSegments(rgb, kWidth, kHeight, result);
  const cv::Mat expected = SegmentIdsOverRgb(rgb, kWidth, kHeight, ids);
  EXPECT_EQ(cv::norm(drawn, expected, cv::NORM_INF), 0.0);
  EXPECT_EQ(drawn.at<cv::Vec3b>(1, 1), IdColour(1));
  EXPECT_EQ(drawn.at<cv::Vec3b>(1, 6), IdColour(2));
}

}  // namespace
}  // namespace cogrec::errand
