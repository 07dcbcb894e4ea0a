#pragma once

#include <string>
#include <vector>

#include "core/rgbd_frame.h"
#include "sensor_stats/sensor_stats.h"

namespace cogrec::sensor_stats {

// The depth images a path names: an organized PCD file, a frame directory (as `cogrec render`
// writes it: a folder with frame.json), or a folder searched recursively for both, sorted by path.
// Throws InputError naming the path when it does not exist or holds neither.
std::vector<std::string> DepthSources(const std::string& path);

// One depth image: a PCD's z with intrinsics fitted to its points, or a frame directory's
// registered depth (depth.png, whole millimetres as OpenNI streams it) with its RGB intrinsics.
// Throws InputError naming the file when it is unreadable or not organized.
DepthImage LoadDepthImage(const std::string& source);

// A frame's registered depth with its RGB intrinsics, rounded to whole millimetres as a frame
// directory stores it (so a frame measures alike in memory and on disk).
DepthImage DepthImageFromFrame(const RgbdFrame& frame, const std::string& source);

}  // namespace cogrec::sensor_stats
