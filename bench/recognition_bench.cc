// BM_Recognize/<stage>: the recognition front end on one real Kinect frame of mOSD
// (../shared/data/mOSD/learn/learn29.pcd, an occluded-objects scene), one core. contexts: table
// planes and volumes of interest; octree: the cells of the first context; segmentation: its
// segments; front_end: the three together, intrinsics fitted from the cloud.
// BM_ClassicPclPipeline: the comparison (RANSAC plane, polygonal prism, Euclidean clusters).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <benchmark/benchmark.h>

#include "recognition/baseline_pipeline.h"
#include "recognition/cloud_io.h"
#include "recognition/front_end.h"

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
