#include "recognition/cloud_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include "core/input_error.h"

namespace cogrec::recognition {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

const pcl::PCLPointField* FindField(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  for (const pcl::PCLPointField& field : cloud.fields) {
    if (field.name == name) return &field;
  }
  return nullptr;
}

// At most 20 characters of a header word, bytes that are not printable ASCII as '?', for a message.
std::string Shown(const std::string& word) {
  std::string shown = word.substr(0, 20);
  for (char& c : shown) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return shown;
}

// A header value that must be a whole number in [lo, hi]; InputError naming the key otherwise.
long HeaderInteger(const std::string& path, const std::string& key, const std::string& word,
                   long lo, long hi) {
  long value = 0;
  std::size_t used = 0;
  try {
    value = std::stol(word, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != word.size() || value < lo || value > hi) {
    throw InputError(path + ": its header's " + key + " value '" + Shown(word) +
                     "' is not a whole number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return value;
}

// Checks the PCD header (v0.7, as PCL writes it) before PCL reads the file: PCL 1.13's reader
// crashes on a file without one (an empty file, a binary one) and on headers whose lines repeat,
// come out of order or hold values of the wrong kind, and on a line of a lone "\r" before FIELDS
// (all found by fuzz/pcd_reader_fuzz). No blank line that is not empty (anywhere); every key
// at most once, FIELDS before SIZE, TYPE and COUNT, each of those with one value a field, sizes
// 1, 2, 4 or 8, types I, U or F, POINTS = WIDTH x HEIGHT, DATA ascii, binary or
// binary_compressed; nothing else but comments.
void CheckPcdHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::map<std::string, std::vector<std::string>> entries;  // header key -> its values
  std::string line;
  for (int k = 0; k < 64 && !entries.count("DATA") && std::getline(in, line); ++k) {
    // PCL skips only lines that are empty; it takes one of blanks for something else, and on a
    // lone carriage return (the blank line of a CRLF file) before FIELDS it crashes.
    if (!line.empty() && std::all_of(line.begin(), line.end(), [](unsigned char c) {
          return std::isspace(c) != 0;
        })) {
      throw InputError(path + ": its header's line " + std::to_string(k + 1) +
                       " is blank but not empty (spaces, tabs or a carriage return); PCL reads "
                       "no further header there");
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    static const char* const kKeys[] = {"VERSION", "FIELDS", "SIZE",   "TYPE", "COUNT",
                                        "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    if (std::none_of(std::begin(kKeys), std::end(kKeys),
                     [&](const char* known) { return key == known; })) {
      if (entries.empty()) throw InputError(path + ": is empty or not a PCD file (no header)");
      throw InputError(path + ": its header has an unknown line '" + Shown(key) + "'");
    }
    if (entries.count(key)) throw InputError(path + ": its header has two " + key + " lines");
    if ((key == "SIZE" || key == "TYPE" || key == "COUNT") && !entries.count("FIELDS")) {
      throw InputError(path + ": its header's " + key + " line comes before FIELDS");
    }
    std::vector<std::string>& values = entries[key];
    for (std::string value; words >> value;) values.push_back(value);
  }
  if (entries.empty()) throw InputError(path + ": is empty or not a PCD file (no header)");
  for (const char* key : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "POINTS", "DATA"}) {
    if (!entries.count(key) || entries[key].empty()) {
      throw InputError(path + ": not a PCD file: its header has no " + key + " line");
    }
  }
  const std::size_t fields = entries["FIELDS"].size();
  for (const char* key : {"SIZE", "TYPE", "COUNT"}) {
    if (entries.count(key) && entries[key].size() != fields) {
      throw InputError(path + ": its header's " + key + " line has " +
                       std::to_string(entries[key].size()) + " values for " +
                       std::to_string(fields) + " FIELDS");
    }
  }
  for (const std::string& size : entries["SIZE"]) {
    if (size != "1" && size != "2" && size != "4" && size != "8") {
      throw InputError(path + ": its header's SIZE value '" + Shown(size) +
                       "' is not 1, 2, 4 or 8");
    }
  }
  for (const std::string& type : entries["TYPE"]) {
    if (type != "I" && type != "U" && type != "F") {
      throw InputError(path + ": its header's TYPE value '" + Shown(type) + "' is not I, U or F");
    }
  }
  for (const std::string& count : entries["COUNT"]) HeaderInteger(path, "COUNT", count, 1, 1 << 16);
  for (const char* key : {"WIDTH", "HEIGHT", "POINTS", "DATA"}) {
    if (entries[key].size() != 1) {
      throw InputError(path + ": its header's " + key + " line must hold one value");
    }
  }
  const long width = HeaderInteger(path, "WIDTH", entries["WIDTH"][0], 0, 1 << 20);
  const long height = HeaderInteger(path, "HEIGHT", entries["HEIGHT"][0], 0, 1 << 20);
  const long points = HeaderInteger(path, "POINTS", entries["POINTS"][0], 0, 1L << 40);
  if (points != width * height) {
    throw InputError(path + ": its header's POINTS " + std::to_string(points) + " is not WIDTH x " +
                     "HEIGHT = " + std::to_string(width * height));
  }
  const std::string& data = entries["DATA"][0];
  if (data != "ascii" && data != "binary" && data != "binary_compressed") {
    throw InputError(path + ": its header's DATA '" + Shown(data) +
                     "' is not ascii, binary or binary_compressed");
  }
}

// Reads the file and checks that it is a 640 x 480 organized cloud.
pcl::PCLPointCloud2 ReadOrganized(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path + ": no such file");
  }
  CheckPcdHeader(path);
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  // PCL would print its own parse errors to stderr; ours is the one line, with PCL's reason.
  const pcl::console::VERBOSITY_LEVEL verbosity = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  const int status = reader.read(path, blob);
  pcl::console::setVerbosityLevel(verbosity);
  if (status < 0) {
    throw InputError(path + ": not a readable PCD file (truncated, or its header does not match "
                     "its data)");
  }
  const std::string needed = "; cogrec needs a 640 x 480 organized cloud";
  if (blob.height <= 1) {
    throw InputError(path + ": not organized (height " + std::to_string(blob.height) + ")" +
                     needed);
  }
  if (blob.width != kWidth || blob.height != kHeight) {
    throw InputError(path + ": is " + std::to_string(blob.width) + " x " +
                     std::to_string(blob.height) + needed);
  }
  // The header's layout must fit the bytes that were read: a truncated file or a header that lies
  // about its points would otherwise be read past its end.
  const std::size_t promised = static_cast<std::size_t>(blob.row_step) * blob.height;
  if (blob.point_step == 0 || blob.row_step < static_cast<std::size_t>(blob.width) * blob.point_step ||
      blob.data.size() < promised) {
    throw InputError(path + ": holds " + std::to_string(blob.data.size()) +
                     " bytes of points where its header promises " + std::to_string(promised) +
                     " (" + std::to_string(blob.width) + " x " + std::to_string(blob.height) +
                     " points of " + std::to_string(blob.point_step) +
                     " bytes): truncated, or a header that does not match the data");
  }
  for (const pcl::PCLPointField& field : blob.fields) {
    if (static_cast<std::size_t>(field.offset) + 4 > blob.point_step) {
      throw InputError(path + ": field " + field.name + " lies outside a point's " +
                       std::to_string(blob.point_step) + " bytes (its header does not add up)");
    }
  }
  return blob;
}

}  // namespace

std::vector<std::uint32_t> LoadPcdUintField(const std::string& path, const std::string& name) {
  const pcl::PCLPointCloud2 blob = ReadOrganized(path);
  const pcl::PCLPointField* field = FindField(blob, name);
  if (field == nullptr) throw InputError(path + ": has no " + name + " field");
  if (field->datatype != pcl::PCLPointField::UINT32) {
    throw InputError(path + ": field " + name + " is not uint32");
  }
  std::vector<std::uint32_t> values(static_cast<std::size_t>(kWidth) * kHeight);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      std::memcpy(&values[v * kWidth + u],
                  blob.data.data() + static_cast<std::size_t>(v) * blob.row_step +
                      static_cast<std::size_t>(u) * blob.point_step + field->offset,
                  4);
    }
  }
  return values;
}

OrganizedCloud LoadOrganizedPcd(const std::string& path) {
  const pcl::PCLPointCloud2 blob = ReadOrganized(path);
  const pcl::PCLPointField* fields[3] = {FindField(blob, "x"), FindField(blob, "y"),
                                         FindField(blob, "z")};
  for (int k = 0; k < 3; ++k) {
    if (fields[k] == nullptr || fields[k]->datatype != pcl::PCLPointField::FLOAT32) {
      throw InputError(path + ": has no float32 " + std::string(1, "xyz"[k]) + " field");
    }
  }
  const pcl::PCLPointField* colour = FindField(blob, "rgb");
  if (colour == nullptr) colour = FindField(blob, "rgba");
  if (colour == nullptr) throw InputError(path + ": has no rgb or rgba field");
  if (colour->datatype != pcl::PCLPointField::FLOAT32 &&
      colour->datatype != pcl::PCLPointField::UINT32 &&
      colour->datatype != pcl::PCLPointField::INT32) {
    throw InputError(path + ": field " + colour->name + " is not a packed 4-byte colour");
  }

  OrganizedCloud cloud;
  cloud.width = kWidth;
  cloud.height = kHeight;
  cloud.p_C.resize(cloud.size());
  cloud.rgb.resize(3 * cloud.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < kHeight; ++v) {
    const std::uint8_t* row = blob.data.data() + static_cast<std::size_t>(v) * blob.row_step;
    for (int u = 0; u < kWidth; ++u) {
      const std::uint8_t* point = row + static_cast<std::size_t>(u) * blob.point_step;
      const int i = v * kWidth + u;
      float xyz[3];
      for (int k = 0; k < 3; ++k) std::memcpy(&xyz[k], point + fields[k]->offset, 4);
      // Zero depth is the other common "no reading" mark; keep one convention.
      if (!(std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2])) ||
          xyz[2] <= 0.0f) {
        cloud.p_C[i] = Eigen::Vector3f(nan, nan, nan);
      } else {
        cloud.p_C[i] = Eigen::Vector3f(xyz[0], xyz[1], xyz[2]);
      }
      std::uint32_t packed;
      std::memcpy(&packed, point + colour->offset, 4);
      cloud.rgb[3 * i + 0] = static_cast<std::uint8_t>((packed >> 16) & 0xff);
      cloud.rgb[3 * i + 1] = static_cast<std::uint8_t>((packed >> 8) & 0xff);
      cloud.rgb[3 * i + 2] = static_cast<std::uint8_t>(packed & 0xff);
    }
  }
  return cloud;
}

CameraIntrinsics FitIntrinsics(const OrganizedCloud& cloud) {
  // Two independent 1-D linear fits: u against x/z and v against y/z.
  double n = 0, sa = 0, saa = 0, su = 0, sau = 0, sb = 0, sbb = 0, sv = 0, sbv = 0;
  for (int v = 0; v < cloud.height; ++v) {
    for (int u = 0; u < cloud.width; ++u) {
      const int i = v * cloud.width + u;
      if (!cloud.IsValid(i)) continue;
      const Eigen::Vector3f& p = cloud.p_C[i];
      const double a = p.x() / p.z(), b = p.y() / p.z();
      n += 1;
      sa += a, saa += a * a, su += u, sau += a * u;
      sb += b, sbb += b * b, sv += v, sbv += b * v;
    }
  }
  if (n < 100) {
    throw InputError("organized cloud: only " + std::to_string(static_cast<int>(n)) +
                     " valid points, too few to fit intrinsics (needs 100)");
  }
  CameraIntrinsics K;
  K.width = cloud.width;
  K.height = cloud.height;
  K.fx = (n * sau - sa * su) / (n * saa - sa * sa);
  K.cx = (su - K.fx * sa) / n;
  K.fy = (n * sbv - sb * sv) / (n * sbb - sb * sb);
  K.cy = (sv - K.fy * sb) / n;
  return K;
}

namespace {

bool Implausible(const Eigen::Vector3f& p) {
  return p.z() > 0.0f && !(p.allFinite() && p.norm() <= kFarthestReadingM);
}

}  // namespace

const OrganizedCloud& PlausibleCloud(const OrganizedCloud& input,
                                     std::optional<OrganizedCloud>* cleaned) {
  const std::size_t n = input.width > 0 && input.height > 0
                            ? static_cast<std::size_t>(input.width) * input.height
                            : 0;
  if (n == 0 || input.p_C.size() != n || input.rgb.size() != 3 * n) {
    throw InputError("organized cloud: " + std::to_string(input.width) + " x " +
                     std::to_string(input.height) + " pixels, but " +
                     std::to_string(input.p_C.size()) + " points and " +
                     std::to_string(input.rgb.size()) + " colour bytes");
  }
  if (std::none_of(input.p_C.begin(), input.p_C.end(), Implausible)) return input;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  *cleaned = input;
  for (Eigen::Vector3f& p : (*cleaned)->p_C) {
    if (Implausible(p)) p = Eigen::Vector3f(nan, nan, nan);
  }
  return **cleaned;
}

OrganizedCloud CloudFromFrame(const RgbdFrame& frame) {
  const CameraIntrinsics& K = frame.rgb_intrinsics;
  const std::size_t n = static_cast<std::size_t>(K.width) * K.height;
  if (frame.depth_registered_m.size() != n || frame.rgb.size() != 3 * n) {
    throw InputError("RGB-D frame: depth has " + std::to_string(frame.depth_registered_m.size()) +
                     " pixels and rgb " + std::to_string(frame.rgb.size() / 3) +
                     ", rgb_intrinsics say " + std::to_string(K.width) + " x " +
                     std::to_string(K.height));
  }
  OrganizedCloud cloud;
  cloud.width = K.width;
  cloud.height = K.height;
  cloud.rgb = frame.rgb;
  cloud.p_C.resize(n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const int i = v * K.width + u;
      const float z = frame.depth_registered_m[i];
      cloud.p_C[i] = std::isfinite(z) && z > 0.0f
                         ? K.Unproject(u, v, z).cast<float>()
                         : Eigen::Vector3f(nan, nan, nan);
    }
  }
  return cloud;
}

}  // namespace cogrec::recognition
