// The recognizer's model of the Kinect (recognition/sensor_model.h) and the test bench's
// (sim/kinect_params.h) are two copies of the same constants, since recognition/ may not include
// sim/: this test, which sees both, keeps them equal.
#include <gtest/gtest.h>

#include "recognition/sensor_model.h"
#include "sim/kinect_params.h"

namespace cogrec {
namespace {

TEST(SensorModelsAgree, RecognitionModelsTheBenchsKinect) {
  const recognition::SensorModelParams recognizer;
  const sim::KinectParams bench;
  EXPECT_EQ(recognizer.rgb_gamma, bench.rgb_gamma);
  EXPECT_EQ(recognizer.rgb_shot_noise, bench.rgb_shot_noise);
  EXPECT_EQ(recognizer.rgb_read_noise, bench.rgb_read_noise);
  EXPECT_EQ(recognizer.axial_noise_a_m, bench.axial_noise_a_m);
  EXPECT_EQ(recognizer.axial_noise_b, bench.axial_noise_b);
  EXPECT_EQ(recognizer.axial_noise_c_m, bench.axial_noise_c_m);
  EXPECT_EQ(recognizer.depth_focal_px, bench.depth_focal_px);
  EXPECT_EQ(recognizer.baseline_m, bench.baseline_m);
  EXPECT_EQ(recognizer.disparity_subpixels, bench.disparity_subpixels);
}

}  // namespace
}  // namespace cogrec
