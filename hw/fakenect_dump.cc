#include "hw/fakenect_dump.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/input_error.h"

namespace cogrec::hw {
namespace {

std::int16_t Counts(double accel_mps2) {
  return static_cast<std::int16_t>(std::lround(accel_mps2 / kStandardGravity * kAccelCountsPerG));
}

}  // namespace

Eigen::Vector3d AccelFromGravityD(const Eigen::Vector3d& gravity_D) {
  // specific force f_D = -g_D; axes (x, y, z)_A = (-x, -y, z)_D
  return {gravity_D.x(), gravity_D.y(), -gravity_D.z()};
}

Eigen::Vector3d GravityDFromAccel(const Eigen::Vector3d& accel) {
  return {accel.x(), accel.y(), -accel.z()};
}

FakenectDumpWriter::FakenectDumpWriter(std::filesystem::path dir) : dir_(std::move(dir)) {}

std::string FakenectDumpWriter::Write(char type, double time_s, std::uint32_t timestamp,
                                      const char* extension, const std::string& header,
                                      const void* data, std::size_t bytes) {
  char name[96];
  std::snprintf(name, sizeof(name), "%c-%f-%u.%s", type, time_s, timestamp, extension);
  std::ofstream out(dir_ / name, std::ios::binary);
  out << header;
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  out.close();
  if (!out) throw InputError((dir_ / name).string() + ": cannot write");
  index_.push_back(name);
  return name;
}

FakenectDumpWriter::FrameFiles FakenectDumpWriter::Append(
    double time_s, std::uint32_t timestamp, const std::vector<std::uint16_t>& raw_disparity,
    const std::vector<std::uint8_t>& rgb, const Eigen::Vector3d& gravity_D, double tilt_deg) {
  constexpr std::size_t kPixels = std::size_t{kFakenectWidth} * kFakenectHeight;
  if (raw_disparity.size() != kPixels || rgb.size() != 3 * kPixels) {
    throw InputError("fakenect dump: a frame must be 640 x 480 (got " +
                     std::to_string(raw_disparity.size()) + " depth pixels)");
  }
  FrameFiles files;
  const Eigen::Vector3d accel = AccelFromGravityD(gravity_D);
  unsigned char state[kTiltStateBytes] = {};
  const std::int16_t xyz[3] = {Counts(accel.x()), Counts(accel.y()), Counts(accel.z())};
  std::memcpy(state, xyz, sizeof(xyz));
  state[6] = static_cast<unsigned char>(static_cast<std::int8_t>(std::lround(2.0 * tilt_deg)));
  // status 0: TILT_STATUS_STOPPED
  files.accel = Write('a', time_s, timestamp, "dump", "", state, sizeof(state));
  files.rgb = Write('r', time_s, timestamp, "ppm", "P6 640 480 255\n", rgb.data(), rgb.size());
  files.depth = Write('d', time_s, timestamp, "pgm", "P5 640 480 65535\n", raw_disparity.data(),
                      raw_disparity.size() * sizeof(std::uint16_t));
  return files;
}

void FakenectDumpWriter::Finish() {
  std::ofstream out(dir_ / "INDEX.txt");
  for (const std::string& name : index_) out << name << "\n";
  out.close();
  if (!out) throw InputError((dir_ / "INDEX.txt").string() + ": cannot write");
}

}  // namespace cogrec::hw
