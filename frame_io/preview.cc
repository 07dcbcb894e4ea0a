#include "frame_io/preview.h"

#include <cmath>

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
    cv::Mat label_colour(H, W, CV_8UC3, cv::Scalar(0, 0, 0));
    for (int i = 0; i < W * H; ++i) {
      if (labels[i] == 0) continue;
      // Well-spread hues per id.
      cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar((labels[i] * 47) % 180, 200, 255));
      cv::Mat out;
      cv::cvtColor(hsv, out, cv::COLOR_HSV2BGR);
      label_colour.at<cv::Vec3b>(i / W, i % W) = out.at<cv::Vec3b>(0, 0);
    }
    CaptionImage(&label_colour, "instance labels");
    panels.push_back(label_colour);
  }
  cv::Mat preview;
  cv::hconcat(panels, preview);
  WriteImage(png_path, preview);
}

}  // namespace cogrec
