// BM_RenderKinectFrame/<context>: one full Kinect frame of the HomeMate room (RGB, depth with
// every effect, labels, read back to host memory) as TestBench::Capture makes it, frames per
// second as items per second, with the time per stage as counters: each view drawn and read back
// (rgb_view_ms, depth_view_ms, projector_view_ms; gl_ms their sum), the depth stages of the Kinect
// model (depth_sensor_ms, on a worker while the RGB view is drawn) and its RGB stage
// (rgb_sensor_ms).
#include <memory>

#include <benchmark/benchmark.h>

#include "sim/test_bench.h"
#include "sim/world_config.h"

namespace cogrec::sim {
namespace {

void BM_RenderKinectFrame(benchmark::State& state, GlContextKind context) {
  std::unique_ptr<TestBench> bench;
  try {
    TestBenchOptions options;
    options.context = context;
    bench = std::make_unique<TestBench>(
        LoadWorldConfig(COGREC_SOURCE_DIR "/worlds/homemate_room.yaml"), options);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const RobotConfig& start = bench->world().robot;
  const BasePose2d base{start.start_x_m, start.start_y_m, start.start_yaw_rad};
  TestBench::Views views;
  TestBench::CaptureTimings timings, sum;
  double rgb_view_ms = 0.0, depth_view_ms = 0.0, projector_view_ms = 0.0;
  std::uint64_t frame = 0;
  SimFrame out;
  for (auto _ : state) {
    bench->CaptureInto(base, start.start_pan_rad, start.start_tilt_rad, ++frame, &views, &out,
                       &timings);
    benchmark::DoNotOptimize(out.frame.depth_registered_m.data());
    rgb_view_ms += views.rgb_ms;
    depth_view_ms += views.depth_ms;
    projector_view_ms += views.projector_ms;
    sum.depth_sensor_ms += timings.depth_sensor_ms;
    sum.rgb_sensor_ms += timings.rgb_sensor_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
  state.counters["rgb_view_ms"] = rgb_view_ms / n;
  state.counters["depth_view_ms"] = depth_view_ms / n;
  state.counters["projector_view_ms"] = projector_view_ms / n;
  state.counters["gl_ms"] = (rgb_view_ms + depth_view_ms + projector_view_ms) / n;
  state.counters["depth_sensor_ms"] = sum.depth_sensor_ms / n;
  state.counters["rgb_sensor_ms"] = sum.rgb_sensor_ms / n;
  state.SetLabel(bench->renderer().context_description());
}

BENCHMARK_CAPTURE(BM_RenderKinectFrame, osmesa, GlContextKind::kOsmesa)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderKinectFrame, egl, GlContextKind::kEgl)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace cogrec::sim

namespace cogrec::sim {
namespace {

// BM_KinectStage/<stage>: the Kinect model's CPU stages alone, on the room's rendered views.
enum class KinectStage { kDepth, kRegister, kRgb };

void BM_KinectStage(benchmark::State& state, KinectStage stage) {
  std::unique_ptr<TestBench> bench;
  try {
    bench = std::make_unique<TestBench>(
        LoadWorldConfig(COGREC_SOURCE_DIR "/worlds/homemate_room.yaml"), TestBenchOptions{});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const RobotConfig& start = bench->world().robot;
  TestBench::Views views;
  RigidTransform X_WC, X_WD;
  bench->RenderViews({start.start_x_m, start.start_y_m, start.start_yaw_rad}, start.start_pan_rad,
                     start.start_tilt_rad, &views, &X_WC, &X_WD);
  const KinectModel& kinect = bench->kinect();
  std::vector<std::uint16_t> raw;
  std::vector<float> depth, registered;
  std::vector<std::uint8_t> rgb;
  kinect.MakeDepth(views.depth, views.projector, 1, &raw, &depth);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    switch (stage) {
      case KinectStage::kDepth:
        kinect.MakeDepth(views.depth, views.projector, ++seed, &raw, &depth);
        break;
      case KinectStage::kRegister:
        kinect.RegisterDepth(depth, X_WC.inverse() * X_WD, &registered);
        break;
      case KinectStage::kRgb:
        kinect.MakeRgb(views.rgb, ++seed, &rgb);
        break;
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK_CAPTURE(BM_KinectStage, depth, KinectStage::kDepth)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_KinectStage, register, KinectStage::kRegister)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_KinectStage, rgb, KinectStage::kRgb)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace cogrec::sim
