#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/rgbd_frame.h"

namespace cogrec {

// Writes a picture of a frame for people: RGB | depth in false colour (near red, far blue,
// black = no reading) | instance labels (when given), side by side, each 640 x 480 with a caption.
void WriteFramePreview(const std::string& png_path, const RgbdFrame& frame,
                       const std::vector<std::uint16_t>& labels);

}  // namespace cogrec
