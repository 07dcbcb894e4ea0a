// Table contexts on rendered Kinect frames of the room, with the camera pose known: the table top
// is the one context (not the floor, not bands of the far walls), found level, from near and far.
#include "recognition/contexts.h"

#include <cmath>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "recognition/cloud_io.h"
#include "sim/test_bench.h"
#include "sim/world_config.h"

namespace cogrec::recognition {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct View {
  const char* name;
  BasePose2d base;
  double pan_rad, tilt_rad;
};

void PrintTo(const View& view, std::ostream* os) { *os << view.name; }

class ContextsOnTheBench : public ::testing::TestWithParam<View> {};

TEST_P(ContextsOnTheBench, TheTableTopIsTheOnlyContextAndItIsLevel) {
  const View view = GetParam();
  sim::TestBench bench(
      sim::LoadWorldConfig(std::string(COGREC_SOURCE_DIR) + "/worlds/homemate_room.yaml"), {});
  const sim::SimFrame frame = bench.Capture(view.base, view.pan_rad, view.tilt_rad);
  const OrganizedCloud cloud = CloudFromFrame(frame.frame);
  const RigidTransform& X_WC = frame.frame.X_WC;
  const std::vector<Context> contexts = FindContexts(cloud, X_WC, ContextParams{});
  ASSERT_GE(contexts.size(), 1u) << view.name;
  const double table_top_m = bench.world().tables[0].size_m[2];
  for (const Context& context : contexts) {
    // Height of the plane above the floor: the camera's height minus its distance to the plane.
    const double height_m = X_WC.translation().z() - context.offset_m;
    EXPECT_NEAR(height_m, table_top_m, 0.01) << view.name;
    const Eigen::Vector3d normal_W = X_WC.linear() * context.normal_C;
    EXPECT_GT(normal_W.z(), std::cos(0.5 * kDeg)) << view.name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Views, ContextsOnTheBench,
    ::testing::Values(View{"start corner, tilt -18", {0.4, 0.4, 63.4 * kDeg}, 0.0, -18 * kDeg},
                      View{"start corner, tilt -10", {0.4, 0.4, 63.4 * kDeg}, 1 * kDeg, -10 * kDeg},
                      View{"south-east side", {1.93, 1.33, 150 * kDeg}, -5 * kDeg, -25 * kDeg},
                      View{"north side", {1.5, 2.9, -110 * kDeg}, -5 * kDeg, -10 * kDeg}),
    [](const ::testing::TestParamInfo<View>& info) { return std::to_string(info.index); });

}  // namespace
}  // namespace cogrec::recognition
