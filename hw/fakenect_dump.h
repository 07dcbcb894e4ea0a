#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cogrec::hw {

// libfreenect's "fakenect" dump, as Debian's libfreenect 0.5.3 records (fakenect-record) and
// replays it (fakenect/fakenect.c): a directory of
//   INDEX.txt             one file name a line, replayed in that order
//   a-<time>-<ts>.dump    the raw freenect_raw_tilt_state (12 bytes)
//   r-<time>-<ts>.ppm     "P6 640 480 255\n" and 640 x 480 x 3 bytes of RGB
//   d-<time>-<ts>.pgm     "P5 640 480 65535\n" and 640 x 480 raw 11-bit disparities as uint16 in
//                         the host's byte order (little-endian here, not PGM's big-endian:
//                         fakenect copies the bytes as they are), 2047 = no reading
// <time> is the host time [s] (printf %f) that paces the replay, <ts> the device timestamp.

constexpr int kFakenectWidth = 640;
constexpr int kFakenectHeight = 480;
// freenect_raw_tilt_state's layout: int16 x, y, z; int8 tilt angle [0.5 deg]; int32 status.
constexpr std::size_t kTiltStateBytes = 12;
constexpr double kAccelCountsPerG = 819.0;  // FREENECT_COUNTS_PER_G
constexpr double kStandardGravity = 9.80665;

// The accelerometer's axes are taken as x left, y up, z forward of the depth optical frame D
// (x right, y down, z forward): a device lying level reads +1 g on y. It reads the specific force
// -g. These convert between gravity in D [m/s^2] and what the device reports [m/s^2].
Eigen::Vector3d AccelFromGravityD(const Eigen::Vector3d& gravity_D);
Eigen::Vector3d GravityDFromAccel(const Eigen::Vector3d& accel);

// Writes a dump frame by frame; INDEX.txt is written by Finish(). Throws InputError when a file
// cannot be written.
class FakenectDumpWriter {
 public:
  // `dir` must exist.
  explicit FakenectDumpWriter(std::filesystem::path dir);

  struct FrameFiles {
    std::string accel, rgb, depth;
  };
  // One look: the accelerometer (gravity in D [m/s^2], the tilt motor at `tilt_deg`), then the
  // RGB image (640 x 480 x 3), then the raw disparity (640 x 480), all at host time `time_s` and
  // device timestamp `timestamp`.
  FrameFiles Append(double time_s, std::uint32_t timestamp,
                    const std::vector<std::uint16_t>& raw_disparity,
                    const std::vector<std::uint8_t>& rgb, const Eigen::Vector3d& gravity_D,
                    double tilt_deg = 0.0);
  void Finish();

 private:
  std::string Write(char type, double time_s, std::uint32_t timestamp, const char* extension,
                    const std::string& header, const void* data, std::size_t bytes);

  std::filesystem::path dir_;
  std::vector<std::string> index_;
};

}  // namespace cogrec::hw
