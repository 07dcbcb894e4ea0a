// BM_Recognize/<stage>: the recognition front end on one real Kinect frame of mOSD
// (../shared/data/mOSD/learn/learn29.pcd, an occluded-objects scene), one core. contexts: table
// planes and volumes of interest; octree: the cells of the first context; segmentation: its
// segments; front_end: the three together, intrinsics fitted from the cloud.
// BM_ClassicPclPipeline: the comparison (RANSAC plane, polygonal prism, Euclidean clusters).
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <benchmark/benchmark.h>

#include "errand/scenario.h"
#include "recognition/baseline_pipeline.h"
#include "recognition/cloud_io.h"
#include "recognition/feature_models.h"
#include "recognition/front_end.h"
#include "recognition/recognizer.h"
#include "sim/test_bench.h"

namespace cogrec::recognition {
namespace {

const std::string kFrame = COGREC_SOURCE_DIR "/../shared/data/mOSD/learn/learn29.pcd";

// The frame, loaded once; null (and the benchmark skipped) when the data is absent.
const OrganizedCloud* Frame(benchmark::State& state) {
  static const std::unique_ptr<OrganizedCloud> cloud = []() -> std::unique_ptr<OrganizedCloud> {
    if (!std::filesystem::exists(kFrame)) return nullptr;
    return std::make_unique<OrganizedCloud>(LoadOrganizedPcd(kFrame));
  }();
  if (cloud == nullptr) state.SkipWithError((kFrame + " not found").c_str());
  return cloud.get();
}

void BM_RecognizeContexts(benchmark::State& state) {
  const OrganizedCloud* cloud = Frame(state);
  if (cloud == nullptr) return;
  for (auto _ : state) benchmark::DoNotOptimize(FindContexts(*cloud, std::nullopt));
}

void BM_RecognizeOctree(benchmark::State& state) {
  const OrganizedCloud* cloud = Frame(state);
  if (cloud == nullptr) return;
  const std::vector<Context> contexts = FindContexts(*cloud, std::nullopt);
  if (contexts.empty()) return state.SkipWithError("no context found");
  for (auto _ : state) {
    Octree octree(*cloud, contexts[0]);
    benchmark::DoNotOptimize(octree.cell_count());
  }
}

void BM_RecognizeSegmentation(benchmark::State& state) {
  const OrganizedCloud* cloud = Frame(state);
  if (cloud == nullptr) return;
  const std::vector<Context> contexts = FindContexts(*cloud, std::nullopt);
  if (contexts.empty()) return state.SkipWithError("no context found");
  const Octree octree(*cloud, contexts[0]);
  const CameraIntrinsics K = FitIntrinsics(*cloud);
  for (auto _ : state) benchmark::DoNotOptimize(SegmentOctree(octree, *cloud, K));
}

void BM_RecognizeFrontEnd(benchmark::State& state) {
  const OrganizedCloud* cloud = Frame(state);
  if (cloud == nullptr) return;
  for (auto _ : state) benchmark::DoNotOptimize(RunFrontEnd(*cloud, std::nullopt, std::nullopt));
}

void BM_ClassicPclPipeline(benchmark::State& state) {
  const OrganizedCloud* cloud = Frame(state);
  if (cloud == nullptr) return;
  for (auto _ : state) benchmark::DoNotOptimize(RunClassicPclPipeline(*cloud));
}

BENCHMARK(BM_RecognizeContexts)->Name("BM_Recognize/contexts")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RecognizeOctree)->Name("BM_Recognize/octree")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RecognizeSegmentation)
    ->Name("BM_Recognize/segmentation")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RecognizeFrontEnd)->Name("BM_Recognize/front_end")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClassicPclPipeline)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cogrec::recognition

// BM_Recognize/total/<frame>: the whole recognizer (front end, occlusion boundary cells, the
// features of every object, the scene observation) on the mOSD frame and on a rendered frame of
// the HomeMate room from the robot's start, with the time of each stage as counters [ms]; without
// models, so no object is classified. BM_Recognize/total_with_models/<frame>: the same with the
// build's trained object models and the yellow cup as target, so fusion (SIFT matching against
// every model's bank, the geometric and colour likelihoods, equation (1)) is timed too.
// BM_Recognize/with_models_no_cuts/<frame>: with models, the stack and side cuts off, to show in
// the same run what trying the cuts costs.
namespace cogrec::recognition {
namespace {

struct RecognizerInput {
  OrganizedCloud cloud;
  std::optional<RigidTransform> X_WC;
  std::optional<CameraIntrinsics> intrinsics;
};

const RecognizerInput* RoomFrame() {
  static const std::unique_ptr<RecognizerInput> input = [] {
    sim::TestBench bench(sim::LoadWorldConfig(COGREC_SOURCE_DIR "/worlds/homemate_room.yaml"), {});
    const sim::RobotConfig& start = bench.world().robot;
    const RgbdFrame frame = bench.Capture({start.start_x_m, start.start_y_m, start.start_yaw_rad},
                                          start.start_pan_rad, start.start_tilt_rad)
                                .frame;
    return std::make_unique<RecognizerInput>(
        RecognizerInput{CloudFromFrame(frame), frame.X_WC, frame.rgb_intrinsics});
  }();
  return input.get();
}

void BM_RecognizeTotal(benchmark::State& state, bool room, bool with_models, bool cuts = true) {
  RecognizerInput mosd;
  const RecognizerInput* input = nullptr;
  if (room) {
    input = RoomFrame();
  } else {
    const OrganizedCloud* cloud = Frame(state);
    if (cloud == nullptr) return;
    mosd.cloud = *cloud;
    input = &mosd;
  }
  std::optional<ObjectModelSet> models;
  if (with_models) {
    try {
      models = ReadObjectModels(errand::DefaultObjectModelsPath());
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  RecognizerParams params;
  params.split_stacked_objects = cuts;
  params.split_touching_objects = cuts;
  const Recognizer recognizer(params, models, with_models ? "yellow_cup" : "");
  std::map<std::string, double> stage_ms;
  for (auto _ : state) {
    const RecognitionResult result = recognizer.Recognize(input->cloud, input->X_WC, input->intrinsics);
    for (const StageTiming& t : result.timings) stage_ms[t.stage] += t.ms;
    benchmark::DoNotOptimize(result.objects.size());
  }
  for (const auto& [stage, ms] : stage_ms) state.counters[stage + "_ms"] = ms / state.iterations();
}

BENCHMARK_CAPTURE(BM_RecognizeTotal, mosd, false, false)
    ->Name("BM_Recognize/total/mosd")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecognizeTotal, room, true, false)
    ->Name("BM_Recognize/total/room")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecognizeTotal, mosd_models, false, true)
    ->Name("BM_Recognize/total_with_models/mosd")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecognizeTotal, room_models, true, true)
    ->Name("BM_Recognize/total_with_models/room")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecognizeTotal, mosd_no_cuts, false, true, false)
    ->Name("BM_Recognize/with_models_no_cuts/mosd")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecognizeTotal, room_no_cuts, true, true, false)
    ->Name("BM_Recognize/with_models_no_cuts/room")
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cogrec::recognition
