// The whole bench on the shipped HomeMate room: geometry against the world file, the two GL
// contexts against each other, light against the RGB sensor, and the backend contract.
#include "sim/test_bench.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "sim/sim_backend.h"

namespace cogrec::sim {
namespace {

const std::string kRoom = std::string(COGREC_SOURCE_DIR) + "/worlds/homemate_room.yaml";
const std::string kDimRoom = std::string(COGREC_SOURCE_DIR) + "/worlds/homemate_room_dim.yaml";

SimFrame CaptureAtStart(TestBench* bench) {
  const RobotConfig& robot = bench->world().robot;
  return bench->Capture({robot.start_x_m, robot.start_y_m, robot.start_yaw_rad},
                        robot.start_pan_rad, robot.start_tilt_rad);
}

double MeanOf(const std::vector<std::uint8_t>& values) {
  double sum = 0.0;
  for (auto v : values) sum += v;
  return sum / values.size();
}

TEST(TestBenchTest, TableTopHeightMatchesTheWorldFile) {
  TestBench bench(LoadWorldConfig(kRoom), {});
  const SimFrame shot = CaptureAtStart(&bench);
  const TableConfig& table = bench.world().tables.at(0);
  const CameraIntrinsics& K = shot.frame.rgb_intrinsics;
  std::vector<double> heights;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * K.width + u;
      const float z = shot.frame.depth_registered_m[i];
      if (!std::isfinite(z) || shot.labels[i] != 0) continue;
      const Eigen::Vector3d p_W = shot.frame.X_WC * K.Unproject(u, v, z);
      const auto p_T = InTableFrame(table, p_W.x(), p_W.y());
      if (std::abs(p_T[0]) < 0.25 && std::abs(p_T[1]) < 0.25 && p_W.z() > 0.5) {
        heights.push_back(p_W.z());
      }
    }
  }
  ASSERT_GT(heights.size(), 2000u) << "the table top must be in view from the start pose";
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  const double range_m = (shot.frame.X_WC.translation() - Eigen::Vector3d(1.1, 1.8, 0.73)).norm();
  EXPECT_NEAR(heights[heights.size() / 2], table.size_m[2],
              bench.kinect().QuantisationStepM(range_m));
}

TEST(TestBenchTest, FramePosesAreTheUrdfChain) {
  TestBench bench(LoadWorldConfig(kRoom), {});
  const SimFrame shot = CaptureAtStart(&bench);
  const RobotConfig& robot = bench.world().robot;
  const BasePose2d base{robot.start_x_m, robot.start_y_m, robot.start_yaw_rad};
  const RigidTransform X_WC =
      bench.robot().X_WRgb(base.ToTransform(), robot.start_pan_rad, robot.start_tilt_rad);
  const RigidTransform X_WD =
      bench.robot().X_WDepth(base.ToTransform(), robot.start_pan_rad, robot.start_tilt_rad);
  EXPECT_TRUE(shot.frame.X_WC.isApprox(X_WC, 1e-12));
  EXPECT_TRUE(shot.frame.X_WD.isApprox(X_WD, 1e-12));
  EXPECT_EQ(shot.frame.rgb_intrinsics.fx, 525.0);
  EXPECT_EQ(shot.frame.depth_intrinsics.fx, 580.0);
  EXPECT_EQ(shot.frame.rgb_intrinsics.width, 640);
  EXPECT_EQ(shot.frame.rgb_intrinsics.height, 480);
}

TEST(TestBenchTest, OsmesaAndEglRenderTheSameIdealFrame) {
  TestBenchOptions osmesa_options, egl_options;
  osmesa_options.ideal = egl_options.ideal = true;
  osmesa_options.context = GlContextKind::kOsmesa;
  egl_options.context = GlContextKind::kEgl;
  TestBench osmesa(LoadWorldConfig(kRoom), osmesa_options);
  TestBench egl(LoadWorldConfig(kRoom), egl_options);
  const SimFrame a = CaptureAtStart(&osmesa);
  const SimFrame b = CaptureAtStart(&egl);
  std::size_t agree = 0;
  const std::size_t pixels = a.frame.depth_registered_m.size();
  for (std::size_t i = 0; i < pixels; ++i) {
    const float za = a.frame.depth_registered_m[i], zb = b.frame.depth_registered_m[i];
    if ((std::isnan(za) && std::isnan(zb)) || std::abs(za - zb) <= 0.001f) ++agree;
  }
  EXPECT_GE(static_cast<double>(agree) / pixels, 0.999)
      << osmesa.renderer().context_description() << " vs "
      << egl.renderer().context_description();
}

TEST(TestBenchTest, DimLightGivesDarkerNoisierRgbAndTheSameDepth) {
  TestBench bright(LoadWorldConfig(kRoom), {});
  TestBench dim(LoadWorldConfig(kDimRoom), {});
  // Two captures from the same pose differ only by sensor noise.
  const SimFrame bright_a = CaptureAtStart(&bright), bright_b = CaptureAtStart(&bright);
  const SimFrame dim_a = CaptureAtStart(&dim), dim_b = CaptureAtStart(&dim);
  auto noise = [](const SimFrame& x, const SimFrame& y) {
    double sum2 = 0.0;
    for (std::size_t i = 0; i < x.frame.rgb.size(); ++i) {
      const double d = double(x.frame.rgb[i]) - y.frame.rgb[i];
      sum2 += d * d;
    }
    return std::sqrt(sum2 / x.frame.rgb.size() / 2.0);
  };
  const double bright_mean = MeanOf(bright_a.frame.rgb), dim_mean = MeanOf(dim_a.frame.rgb);
  EXPECT_LT(dim_mean, 0.8 * bright_mean);
  EXPECT_GT(noise(dim_a, dim_b) / dim_mean, 1.5 * noise(bright_a, bright_b) / bright_mean);
  // Depth does not see the light: same seed, same depth, bit for bit.
  ASSERT_EQ(bright_a.frame.depth_registered_m.size(), dim_a.frame.depth_registered_m.size());
  EXPECT_EQ(0, std::memcmp(bright_a.frame.depth_registered_m.data(),
                           dim_a.frame.depth_registered_m.data(),
                           bright_a.frame.depth_registered_m.size() * sizeof(float)));
}

TEST(TestBenchTest, SameSeedSameFrames) {
  TestBench first(LoadWorldConfig(kRoom), {});
  TestBench second(LoadWorldConfig(kRoom), {});
  const SimFrame a = CaptureAtStart(&first), b = CaptureAtStart(&second);
  EXPECT_EQ(a.frame.rgb, b.frame.rgb);
  EXPECT_EQ(a.frame.raw_disparity, b.frame.raw_disparity);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(0, std::memcmp(a.frame.depth_registered_m.data(), b.frame.depth_registered_m.data(),
                           a.frame.depth_registered_m.size() * sizeof(float)));
}

// Capture overlaps the depth stages with the RGB view on two threads; the frame must be the one
// the stages make one after another, bit for bit, and no stage may depend on its thread count.
TEST(TestBenchTest, PipelinedCaptureEqualsTheStagesInTurn) {
  TestBench bench(LoadWorldConfig(kRoom), {});
  const RobotConfig& robot = bench.world().robot;
  const BasePose2d base{robot.start_x_m, robot.start_y_m, robot.start_yaw_rad};
  constexpr std::uint64_t kSeed = 12345;
  TestBench::Views views;
  RigidTransform X_WC, X_WD;
  bench.RenderViews(base, robot.start_pan_rad, robot.start_tilt_rad, &views, &X_WC, &X_WD);
  SimFrame in_turn;
  bench.ApplySensor(views, X_WC, X_WD, kSeed, &in_turn);
  TestBench::Views pipelined_views;
  SimFrame pipelined;
  TestBench::CaptureTimings timings;
  bench.CaptureInto(base, robot.start_pan_rad, robot.start_tilt_rad, kSeed, &pipelined_views,
                    &pipelined, &timings);
  EXPECT_EQ(in_turn.frame.rgb, pipelined.frame.rgb);
  EXPECT_EQ(in_turn.frame.raw_disparity, pipelined.frame.raw_disparity);
  EXPECT_EQ(in_turn.labels, pipelined.labels);
  ASSERT_EQ(in_turn.frame.depth_registered_m.size(), pipelined.frame.depth_registered_m.size());
  EXPECT_EQ(0, std::memcmp(in_turn.frame.depth_registered_m.data(),
                           pipelined.frame.depth_registered_m.data(),
                           in_turn.frame.depth_registered_m.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(in_turn.frame.depth_raw_m.data(), pipelined.frame.depth_raw_m.data(),
                           in_turn.frame.depth_raw_m.size() * sizeof(float)));
  EXPECT_GT(timings.depth_sensor_ms, 0.0);
  EXPECT_GT(pipelined_views.rgb_ms, 0.0);

  const KinectModel& kinect = bench.kinect();
  for (const int threads : {1, 3}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    std::vector<std::uint16_t> raw;
    std::vector<float> depth, registered;
    std::vector<std::uint8_t> rgb;
    kinect.MakeDepth(views.depth, views.projector, kSeed, &raw, &depth, threads);
    kinect.RegisterDepth(depth, X_WC.inverse() * X_WD, &registered, threads);
    kinect.MakeRgb(views.rgb, kSeed, &rgb, threads);
    EXPECT_EQ(in_turn.frame.raw_disparity, raw);
    EXPECT_EQ(0, std::memcmp(in_turn.frame.depth_registered_m.data(), registered.data(),
                             registered.size() * sizeof(float)));
    EXPECT_EQ(in_turn.frame.rgb, rgb);
  }
}

TEST(TestBenchTest, EveryObjectInViewIsLabelled) {
  TestBench bench(LoadWorldConfig(kRoom), {});
  const SimFrame shot = CaptureAtStart(&bench);
  std::vector<int> pixels(bench.physics().objects().size() + 1, 0);
  for (std::uint16_t label : shot.labels) {
    ASSERT_LT(label, pixels.size());
    ++pixels[label];
  }
  // The occluders and the clutter in front are seen; the cup between the boxes is not.
  int visible = 0;
  for (const SettledObject& object : bench.physics().objects()) {
    if (pixels[object.label_id] > 50) ++visible;
    if (object.model == "yellow_cup") {
      EXPECT_LT(pixels[object.label_id], 50) << "the cup is hidden from the start corner";
    }
  }
  EXPECT_GE(visible, 4);
}

// The ground-truth views draw through one path: the cup hidden from the start corner is large
// when drawn alone, and the scene is whole again afterwards.
TEST(TestBenchTest, GroundTruthViewsLeaveTheSceneWhole) {
  TestBench bench(LoadWorldConfig(kRoom), {});
  const SimFrame shot = CaptureAtStart(&bench);
  const RigidTransform& X_WC = shot.frame.X_WC;
  const std::vector<std::uint16_t> before = bench.RenderLabels(X_WC);
  EXPECT_EQ(before, shot.labels) << "the labels of a capture are the RGB camera's";
  int cup = 0;
  for (const SettledObject& object : bench.physics().objects()) {
    if (object.model == "yellow_cup") cup = object.label_id;
  }
  ASSERT_GT(cup, 0);
  const int seen = static_cast<int>(std::count(before.begin(), before.end(), cup));
  const int alone = bench.UnoccludedPixelCount(cup, X_WC);
  EXPECT_GT(alone, 300) << "the cup is in the field of view";
  EXPECT_GT(alone, 10 * seen + 100) << "and hidden in the scene";
  EXPECT_EQ(bench.RenderLabels(X_WC), before);
  EXPECT_EQ(CaptureAtStart(&bench).labels, shot.labels);
  EXPECT_EQ(bench.UnoccludedPixelCount(65000, X_WC), 0) << "no such object";
}

// What the bench adds to the backend contract (tests/sim/sim_backend_contract_test.cc): the
// base stops at furniture, frames come on the Kinect's 30 Hz clock, the camera pose is the URDF's.
TEST(SimBackendTest, StopsAtFurnitureAndFramesComeOnTheKinectClock) {
  TestBench bench(LoadWorldConfig(kRoom), {});
  SimBackend robot(&bench);
  const BasePose2d start = robot.base_pose();
  EXPECT_DOUBLE_EQ(start.x_m, bench.world().robot.start_x_m);
  // Into the table: stops before it and says why.
  MoveGoal goal;
  goal.pose = {1.1, 1.8, 0.0};
  const MoveResult blocked = robot.MoveBase(goal);
  EXPECT_EQ(blocked.status, MoveResult::Status::kAborted);
  EXPECT_NE(blocked.message.find("table"), std::string::npos) << blocked.message;
  EXPECT_FALSE(bench.physics().BaseCollides(robot.base_pose()));
  // A free move gets there.
  goal.pose = {0.5, 0.6, 1.0};
  const MoveResult free_move = robot.MoveBase(goal);
  EXPECT_EQ(free_move.status, MoveResult::Status::kSucceeded) << free_move.message;
  EXPECT_NEAR(robot.base_pose().x_m, 0.5, 1e-9);
  // The head reports the angles it reached; a capture carries the camera pose.
  const HeadResult head = robot.SetPanTilt(0.2, -0.3);
  EXPECT_EQ(head.status, HeadResult::Status::kReached);
  EXPECT_DOUBLE_EQ(head.tilt_rad, -0.3);
  const CaptureResult capture = robot.Capture();
  ASSERT_EQ(capture.status, CaptureResult::Status::kOk);
  // On the simulated clock the frame comes after both motions, on the Kinect's 30 Hz grid.
  EXPECT_GT(free_move.duration_s, 0.0);
  EXPECT_GE(capture.frame.rgb_time_s, blocked.duration_s + free_move.duration_s + head.duration_s);
  EXPECT_DOUBLE_EQ(capture.frame.depth_time_s, capture.frame.rgb_time_s);
  EXPECT_NEAR(std::remainder(capture.frame.rgb_time_s * 30.0, 1.0), 0.0, 1e-6);
  EXPECT_TRUE(capture.frame.X_WC.isApprox(
      bench.robot().X_WRgb(robot.base_pose().ToTransform(), 0.2, -0.3), 1e-12));
  EXPECT_THROW(SimBackend(&bench, BasePose2d{1.1, 1.8, 0.0}), InputError);
}

}  // namespace
}  // namespace cogrec::sim
