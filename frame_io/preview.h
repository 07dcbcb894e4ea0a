#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/rgbd_frame.h"

namespace cogrec {

// Writes a picture of a frame for people: RGB | depth in false colour (near red, far blue,
// black = no reading) | instance labels (when given), side by side, each 640 x 480 with a caption.
// Registered depth between 0.5 and 4.5 m on the jet colour map (near red, far blue), black where
// there is no reading; BGR, on the RGB grid.
cv::Mat DepthFalseColour(const RgbdFrame& frame);

// The colour of id `id` (> 0) in IdFalseColour and the segment pictures: well-spread hues; BGR.
cv::Vec3b IdColour(int id);

// Per pixel (row-major, width x height) an id in its own colour, well-spread hues; black for 0.
cv::Mat IdFalseColour(const std::vector<int>& id_of_pixel, int width, int height);

// The RGB image (3 bytes a pixel, width x height) with each pixel's segment (segment_of_pixel,
// row-major, 0 = none) tinted in its IdColour and outlined in it; BGR.
cv::Mat SegmentIdsOverRgb(const std::vector<std::uint8_t>& rgb, int width, int height,
                          const std::vector<int>& segment_of_pixel);

// SegmentIdsOverRgb with segment k + 1 made of the pixel indices segments[k].
cv::Mat SegmentsOverRgb(const std::vector<std::uint8_t>& rgb, int width, int height,
                        const std::vector<std::vector<int>>& segments);

// Writes an image file (format from the extension). Throws InputError "path: cannot write image".
void WriteImage(const std::string& path, const cv::Mat& image);

// Writes `text` at the top left of an image, white on a black outline.
void CaptionImage(cv::Mat* image, const std::string& text);

void WriteFramePreview(const std::string& png_path, const RgbdFrame& frame,
                       const std::vector<std::uint16_t>& labels);

}  // namespace cogrec
