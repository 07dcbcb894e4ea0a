#include "frame_io/preview.h"

#include <cmath>
#include <unordered_map>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/input_error.h"

namespace cogrec {
void WriteImage(const std::string& path, const cv::Mat& image) {
  if (!cv::imwrite(path, image)) throw InputError(path + ": cannot write image");
}

void CaptionImage(cv::Mat* image, const std::string& text) {
  cv::putText(*image, text, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 3, cv::LINE_AA);
  cv::putText(*image, text, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 1,
              cv::LINE_AA);
}

cv::Vec3b IdColour(int id) {
  // Hues a golden angle apart (68.75 of OpenCV's 180): the first eight ids at least 32 deg apart.
  const int hue = static_cast<int>(std::lround(id * 68.75)) % 180;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 200, 255));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

cv::Mat IdFalseColour(const std::vector<int>& id_of_pixel, int width, int height) {
  cv::Mat colour(height, width, CV_8UC3, cv::Scalar(0, 0, 0));
  // Each id's colour once, not once a pixel.
  std::unordered_map<int, cv::Vec3b> colour_of_id;
  for (int i = 0; i < width * height; ++i) {
    const int id = id_of_pixel[i];
    if (id == 0) continue;
    auto it = colour_of_id.find(id);
    if (it == colour_of_id.end()) it = colour_of_id.emplace(id, IdColour(id)).first;
    colour.at<cv::Vec3b>(i / width, i % width) = it->second;
  }
  return colour;
}

cv::Mat SegmentIdsOverRgb(const std::vector<std::uint8_t>& rgb, int width, int height,
                          const std::vector<int>& segment_of_pixel) {
  cv::Mat bgr;
  cv::cvtColor(cv::Mat(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data())), bgr,
               cv::COLOR_RGB2BGR);
  const cv::Mat colour = IdFalseColour(segment_of_pixel, width, height);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const int k = segment_of_pixel[v * width + u];
      if (k == 0) continue;
      const auto differs = [&](int uu, int vv) {
        return uu < 0 || vv < 0 || uu >= width || vv >= height ||
               segment_of_pixel[vv * width + uu] != k;
      };
      const bool edge = differs(u - 1, v) || differs(u + 1, v) || differs(u, v - 1) ||
                        differs(u, v + 1);
      cv::Vec3b& p = bgr.at<cv::Vec3b>(v, u);
      const cv::Vec3b c = colour.at<cv::Vec3b>(v, u);
      for (int ch = 0; ch < 3; ++ch) {
        p[ch] = edge ? c[ch] : static_cast<std::uint8_t>((p[ch] + c[ch]) / 2);
      }
    }
  }
  return bgr;
}

cv::Mat SegmentsOverRgb(const std::vector<std::uint8_t>& rgb, int width, int height,
                        const std::vector<std::vector<int>>& segments) {
  std::vector<int> segment_of_pixel(static_cast<std::size_t>(width) * height, 0);
  for (std::size_t k = 0; k < segments.size(); ++k) {
    for (const int i : segments[k]) segment_of_pixel[i] = static_cast<int>(k) + 1;
  }
  return SegmentIdsOverRgb(rgb, width, height, segment_of_pixel);
}

cv::Mat DepthFalseColour(const RgbdFrame& frame) {
  const int W = frame.rgb_intrinsics.width;
  const int H = frame.rgb_intrinsics.height;
  cv::Mat depth_u8(H, W, CV_8UC1);
  cv::Mat valid(H, W, CV_8UC1);
  for (int i = 0; i < W * H; ++i) {
    const float z = frame.depth_registered_m[i];
    const bool ok = std::isfinite(z) && z > 0.0f;
    valid.data[i] = ok ? 255 : 0;
    depth_u8.data[i] =
        ok ? static_cast<std::uint8_t>(std::clamp(255.0f * (4.5f - z) / 4.0f, 0.0f, 255.0f)) : 0;
  }
  cv::Mat depth_colour;
  cv::applyColorMap(depth_u8, depth_colour, cv::COLORMAP_JET);
  depth_colour.setTo(cv::Scalar(0, 0, 0), ~valid);
  return depth_colour;
}

void WriteFramePreview(const std::string& png_path, const RgbdFrame& frame,
                       const std::vector<std::uint16_t>& labels) {
  const int W = frame.rgb_intrinsics.width;
  const int H = frame.rgb_intrinsics.height;
  cv::Mat rgb(H, W, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  CaptionImage(&bgr, "RGB");

  cv::Mat depth_colour = DepthFalseColour(frame);
  CaptionImage(&depth_colour, "depth registered (0.5 m red .. 4.5 m blue, black: no reading)");

  std::vector<cv::Mat> panels = {bgr, depth_colour};
  if (!labels.empty()) {
    cv::Mat label_colour = IdFalseColour(std::vector<int>(labels.begin(), labels.end()), W, H);
    CaptionImage(&label_colour, "instance labels");
    panels.push_back(label_colour);
  }
  cv::Mat preview;
  cv::hconcat(panels, preview);
  WriteImage(png_path, preview);
}

}  // namespace cogrec
