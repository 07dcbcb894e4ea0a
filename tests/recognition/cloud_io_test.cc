#include "recognition/cloud_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/input_error.h"

namespace cogrec::recognition {
namespace {

namespace fs = std::filesystem;

std::string MessageOf(const std::string& path) {
  try {
    LoadOrganizedPcd(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// A binary PCD with float fields `fields` (all zero but z = 1) of width x height.
fs::path WritePcd(const std::string& name, const std::string& fields, int width, int height) {
  const fs::path path = fs::temp_directory_path() / ("cogrec_cloud_io_test_" + name + ".pcd");
  int n_fields = 1;
  for (char c : fields) n_fields += c == ' ';
  std::ofstream out(path, std::ios::binary);
  out << "VERSION 0.7\nFIELDS " << fields << "\nSIZE";
  for (int k = 0; k < n_fields; ++k) out << " 4";
  out << "\nTYPE";
  for (int k = 0; k < n_fields; ++k) out << " F";
  out << "\nCOUNT";
  for (int k = 0; k < n_fields; ++k) out << " 1";
  out << "\nWIDTH " << width << "\nHEIGHT " << height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
      << width * height << "\nDATA binary\n";
  for (int i = 0; i < width * height; ++i) {
    for (int k = 0; k < n_fields; ++k) {
      const float value = k == 2 ? 1.0f : 0.0f;
      out.write(reinterpret_cast<const char*>(&value), 4);
    }
  }
  return path;
}

TEST(LoadOrganizedPcd, MissingFileIsOneLine) {
  EXPECT_EQ(MessageOf("/nonexistent/cloud.pcd"), "/nonexistent/cloud.pcd: no such file");
}

TEST(LoadOrganizedPcd, UnorganizedCloudIsRejected) {
  const fs::path path = WritePcd("unorganized", "x y z rgb", 100, 1);
  EXPECT_EQ(MessageOf(path.string()),
            path.string() +
                ": not organized (height 1); cogrec needs a 640 x 480 organized cloud");
  fs::remove(path);
}

TEST(LoadOrganizedPcd, WrongSizeIsRejected) {
  const fs::path path = WritePcd("small", "x y z rgb", 320, 240);
  EXPECT_EQ(MessageOf(path.string()),
            path.string() + ": is 320 x 240; cogrec needs a 640 x 480 organized cloud");
  fs::remove(path);
}

TEST(LoadOrganizedPcd, CloudWithoutColourIsRejected) {
  const fs::path path = WritePcd("no_colour", "x y z", 640, 480);
  EXPECT_EQ(MessageOf(path.string()), path.string() + ": has no rgb or rgba field");
  fs::remove(path);
}

// A PCD of `header` lines (each ended by a newline) and no data.
fs::path WriteHeader(const std::string& name, const std::string& header) {
  const fs::path path = fs::temp_directory_path() / ("cogrec_cloud_io_test_" + name + ".pcd");
  std::ofstream(path, std::ios::binary) << header;
  return path;
}

const std::string kFields = "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\n";

// Found by fuzz/pcd_reader_fuzz: PCL 1.13's reader dereferences a null pointer on this file (its
// header repeats, with a garbled FIELDS key and a WIDTH of non-digits). The header is checked
// first and the file rejected in one line.
TEST(LoadOrganizedPcd, AHeaderThatPclCrashesOnIsRejectedFirst) {
  const std::string path =
      std::string(COGREC_SOURCE_DIR) + "/fuzz/corpus/pcd/regression-repeated-header-lines.pcd";
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(MessageOf(path), path + ": its header has an unknown line 'FIEL?S'");
}

// Found by fuzz/pcd_reader_fuzz in the CI run of stop 28: a header line of a lone carriage return
// before FIELDS (the blank line of a file with CRLF line ends) makes PCL 1.13's reader read a null
// pointer; a blank line that is not empty is rejected anywhere in the header.
TEST(LoadOrganizedPcd, ABlankLineThatIsNotEmptyIsRejectedFirst) {
  const std::string path =
      std::string(COGREC_SOURCE_DIR) + "/fuzz/corpus/pcd/regression-carriage-return-line.pcd";
  ASSERT_TRUE(fs::exists(path));
  const std::string blank = " is blank but not empty (spaces, tabs or a carriage return); PCL "
                            "reads no further header there";
  EXPECT_EQ(MessageOf(path), path + ": its header's line 1" + blank);
  const std::string crlf = "# a file with CRLF line ends\r\n\r\nVERSION 0.7\r\nFIELDS x y z rgb\r\n";
  const fs::path written = WriteHeader("crlf_blank", crlf);
  EXPECT_EQ(MessageOf(written.string()), written.string() + ": its header's line 2" + blank);
  fs::remove(written);
  const fs::path spaces = WriteHeader("spaces", kFields + "  \t\nWIDTH 640\n");
  EXPECT_EQ(MessageOf(spaces.string()), spaces.string() + ": its header's line 5" + blank);
  fs::remove(spaces);
}

TEST(LoadOrganizedPcd, HeaderLinesMustBeKnownOnceAndInOrder) {
  const std::string tail = "WIDTH 640\nHEIGHT 480\nPOINTS 307200\nDATA binary\n";
  struct Case {
    std::string name, header, message;
  } cases[] = {
      {"twice", kFields + "WIDTH 640\n" + tail, "its header has two WIDTH lines"},
      {"size_first", "VERSION 0.7\nSIZE 4\nFIELDS x\n" + tail,
       "its header's SIZE line comes before FIELDS"},
      {"bad_size", "FIELDS x y z rgb\nSIZE 4 4 3 4\nTYPE F F F U\n" + tail,
       "its header's SIZE value '3' is not 1, 2, 4 or 8"},
      {"bad_type", "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F B\n" + tail,
       "its header's TYPE value 'B' is not I, U or F"},
      {"width_text", kFields + "WIDTH 64O\nHEIGHT 480\nPOINTS 307200\nDATA binary\n",
       "its header's WIDTH value '64O' is not a whole number in [0, 1048576]"},
      {"points", kFields + "WIDTH 640\nHEIGHT 480\nPOINTS 8\nDATA binary\n",
       "its header's POINTS 8 is not WIDTH x HEIGHT = 307200"},
      {"data", kFields + "WIDTH 640\nHEIGHT 480\nPOINTS 307200\nDATA zip\n",
       "its header's DATA 'zip' is not ascii, binary or binary_compressed"},
      {"unknown", kFields + "COLOUR 1\n" + tail, "its header has an unknown line 'COLOUR'"},
  };
  for (const Case& c : cases) {
    const fs::path path = WriteHeader(c.name, c.header);
    EXPECT_EQ(MessageOf(path.string()), path.string() + ": " + c.message) << c.name;
    fs::remove(path);
  }
}

TEST(LoadOrganizedPcd, ReadsAnOrganizedXyzRgbCloud) {
  const fs::path path = WritePcd("good", "x y z rgb", 640, 480);
  const OrganizedCloud cloud = LoadOrganizedPcd(path.string());
  EXPECT_EQ(cloud.width, 640);
  EXPECT_EQ(cloud.height, 480);
  EXPECT_TRUE(cloud.IsValid(0));
  EXPECT_FLOAT_EQ(cloud.p_C[0].z(), 1.0f);
  fs::remove(path);
}

TEST(CloudFromFrame, UnprojectsWithTheRgbIntrinsicsAndKeepsMissingDepth) {
  RgbdFrame frame;
  const int n = frame.rgb_intrinsics.width * frame.rgb_intrinsics.height;
  frame.rgb.assign(3 * n, 7);
  frame.depth_registered_m.assign(n, 2.0f);
  frame.depth_registered_m[1] = std::nanf("");
  frame.depth_registered_m[2] = 0.0f;
  const OrganizedCloud cloud = CloudFromFrame(frame);
  EXPECT_FALSE(cloud.IsValid(1));
  EXPECT_FALSE(cloud.IsValid(2));
  const CameraIntrinsics K = FitIntrinsics(cloud);
  EXPECT_NEAR(K.fx, 525.0, 1e-3);
  EXPECT_NEAR(K.fy, 525.0, 1e-3);
  EXPECT_NEAR(K.cx, 319.5, 1e-3);
  EXPECT_NEAR(K.cy, 239.5, 1e-3);
  frame.rgb.resize(3);
  EXPECT_THROW(CloudFromFrame(frame), InputError);
}

}  // namespace
}  // namespace cogrec::recognition
