// The registration file's gap-fill key, and the registration with and without the fill.
#include "hw/kinect_registration.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/input_error.h"

namespace cogrec::hw {
namespace {

namespace fs = std::filesystem;

class KinectRegistrationTest : public ::testing::Test {
 protected:
  void TearDown() override { fs::remove(file_); }

  // The written file with `edit` applied to its JSON, read back.
  template <typename Edit>
  KinectRegistration ReadEdited(const Edit& edit) {
    nlohmann::json j;
    std::ifstream(file_) >> j;
    edit(j);
    std::ofstream(file_) << j.dump(2);
    return ReadKinectRegistration(file_);
  }

  const fs::path file_ = fs::temp_directory_path() /
                         ("cogrec_kinect_registration_test_" + std::to_string(::getpid()) + ".json");
};

TEST_F(KinectRegistrationTest, FillGapsIsWrittenReadAndDefaultsToTheDevicesBehaviour) {
  KinectRegistration r;
  EXPECT_TRUE(r.fill_gaps);
  r.fill_gaps = false;
  WriteKinectRegistration(r, file_);
  EXPECT_FALSE(ReadKinectRegistration(file_).fill_gaps);
  // A file from before the key: the device's behaviour.
  EXPECT_TRUE(ReadEdited([](nlohmann::json& j) { j.erase("fill_gaps"); }).fill_gaps);
  WriteKinectRegistration(r, file_);
  try {
    ReadEdited([](nlohmann::json& j) { j["fill_gaps"] = "no"; });
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file_.string() + ": fill_gaps: wrong type, got \"no\"");
  }
}

TEST_F(KinectRegistrationTest, TheFillClosesTheReprojectionsGapsOnASlantedSurface) {
  // A surface seen nearly edge-on, receding to the right: its plane n . p = 0.15 m passes 15 cm
  // from the depth camera (n = (-0.982, 0, 0.1875), 0.8 m deep at the image centre). Seen from
  // the RGB camera 2.5 cm to the left, its points spread wider than the depth pixels they come
  // from (0.905 of a pixel each, plus the parallax of 13.1 px m / z, which falls as z grows), so
  // the reprojection leaves columns without a sample.
  KinectRegistration r;
  r.X_CD.translation() = Eigen::Vector3d(-0.025, 0.0, 0.0);
  std::vector<float> depth(static_cast<std::size_t>(r.depth.width) * r.depth.height, NAN);
  for (int v = 0; v < r.depth.height; ++v) {
    for (int u = 0; u < r.depth.width; ++u) {
      const double x = (u - r.depth.cx) / r.depth.fx;
      const double denominator = -0.982 * x + 0.1875;
      if (denominator > 0.01) {
        depth[static_cast<std::size_t>(v) * r.depth.width + u] =
            static_cast<float>(0.15 / denominator);
      }
    }
  }
  auto gaps = [&](bool fill) {
    r.fill_gaps = fill;
    std::vector<float> registered;
    RegisterDepthToRgb(r, depth, &registered);
    int count = 0;
    // RGB columns 100 to 350 see the surface from about 0.3 to 1.3 m deep in every row.
    for (int v = 40; v < r.rgb.height - 40; ++v) {
      for (int u = 100; u < 350; ++u) {
        count += std::isnan(registered[static_cast<std::size_t>(v) * r.rgb.width + u]);
      }
    }
    return count;
  };
  const int without = gaps(false);
  std::printf("gaps on the surface: %d without the fill, %d with it\n", without, gaps(true));
  EXPECT_GT(without, 400 * 8) << "the plain reprojection leaves gap columns";
  EXPECT_EQ(gaps(true), 0);
}

}  // namespace
}  // namespace cogrec::hw
