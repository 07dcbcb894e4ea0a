// BM_NextBestPose: one next-best-pose choice of the proposed planner in the paper's room (Ω at
// 2 cm over the 0.6 m x 0.6 m table up to 0.4 m, Ψ at 5 cm over the 2.2 m x 3.6 m floor, 8 pans x
// 3 tilts) with 10 registered boxes, A* to the chosen pose included.
// BM_BeliefUpdate: one full ObjectSearch::Update after a look (register the look's boxes, rebuild
// the occlusion ranges, d(c, s) for every cell, occluded-area detection and Bayes), with the time
// of each stage as counters: occlusion_map_ms, detection_ms, apply_ms.
#include <chrono>
#include <memory>
#include <random>

#include <benchmark/benchmark.h>

#include "search/object_search.h"
#include "search/utility.h"

namespace cogrec::search {
namespace {

std::vector<Box3d> TenBoxes() {
  std::mt19937 rng(1);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (rng() / 4294967296.0); };
  std::vector<Box3d> boxes;
  for (int i = 0; i < 10; ++i) {
    Box3d b;
    b.size_m = {uniform(0.05, 0.12), uniform(0.05, 0.12), uniform(0.08, 0.3)};
    b.center_W = {0.86 + 0.12 * (i % 5) + uniform(-0.02, 0.02),
                  1.62 + 0.3 * (i / 5) + uniform(-0.03, 0.03), 0.73 + 0.5 * b.size_m.z()};
    b.yaw_rad = uniform(-0.5, 0.5);
    boxes.push_back(b);
  }
  return boxes;
}

struct Scene {
  CameraModel camera;
  std::unique_ptr<ObjectSearch> search;
  std::vector<Box3d> boxes = TenBoxes();
  SceneObservation look;
  Action action;
};

std::unique_ptr<Scene> MakeScene() {
  auto scene = std::make_unique<Scene>();
  const DetectionModel detection =
      LoadDetectionModel(COGREC_SOURCE_DIR "/search/detection_model_provisional.yaml");
  SearchParams params;
  params.stop.max_poses = 1 << 30;
  params.stop.min_remaining_mass = 0.0;
  scene->search = std::make_unique<ObjectSearch>(PaperRoom(), TargetPrior{"mug", {{0, 1.0}}},
                                                 scene->camera, detection, params,
                                                 BasePose2d{0.3, 0.3, 0.0});
  // The first look from the corner registers every box.
  scene->action.base = {0.3, 0.3, std::atan2(1.5, 0.8)};
  AimAt(scene->camera, scene->action.base, {1.1, 1.8, 0.85}, &scene->action.pan_rad,
        &scene->action.tilt_rad);
  const RigidTransform X_WC = CameraPoseInWorld(scene->camera, scene->action.base,
                                                scene->action.pan_rad, scene->action.tilt_rad);
  scene->look = SynthesizeObservation(PaperRoom(), scene->boxes, scene->camera, X_WC);
  // Register all ten, seen or not, so that the benchmark has 10 boxes.
  scene->look.objects.clear();
  for (std::size_t i = 0; i < scene->boxes.size(); ++i) {
    ObservedObject o;
    o.id = static_cast<int>(i) + 1;
    o.center_W = scene->boxes[i].center_W;
    o.width_m = scene->boxes[i].size_m.x();
    o.depth_m = scene->boxes[i].size_m.y();
    o.height_m = scene->boxes[i].size_m.z();
    o.yaw_rad = scene->boxes[i].yaw_rad;
    scene->look.objects.push_back(o);
  }
  scene->search->Update(scene->action, scene->look);
  return scene;
}

void BM_NextBestPose(benchmark::State& state) {
  const std::unique_ptr<Scene> scene = MakeScene();
  ObjectSearch& search = *scene->search;
  PlanResult plan;
  for (auto _ : state) {
    plan = search.PlanNextPose();
    benchmark::ClobberMemory();
  }
  if (plan.status != PlanStatus::kPoseFound) {
    state.SkipWithError(plan.message.c_str());
    return;
  }
  state.counters["omega_cells"] = search.space().cell_count();
  state.counters["psi_cells"] = static_cast<double>(search.actions().cells().size());
  state.counters["boxes"] = static_cast<double>(search.registry().entries().size());
  state.counters["utility"] = plan.utility;
  state.counters["path_m"] = plan.path.length_m;
}
BENCHMARK(BM_NextBestPose)->Unit(benchmark::kMillisecond);

void BM_BeliefUpdate(benchmark::State& state) {
  const std::unique_ptr<Scene> scene = MakeScene();
  ObjectSearch& search = *scene->search;
  const DetectionModel detection =
      LoadDetectionModel(COGREC_SOURCE_DIR "/search/detection_model_provisional.yaml");
  using Clock = std::chrono::steady_clock;
  double map_s = 0.0, detection_s = 0.0, apply_s = 0.0;
  for (auto _ : state) {
    search.Update(scene->action, scene->look);
    // The stages on their own, outside the timed region.
    state.PauseTiming();
    SearchSpace space = search.space();
    const auto t0 = Clock::now();
    OcclusionMap map(space, search.occlusion().occluders());
    const auto t1 = Clock::now();
    const std::vector<double> d = DetectionProbabilities(space, &map, detection, 0, 1.0,
                                                         scene->camera, scene->look.X_WC);
    const auto t2 = Clock::now();
    ApplyLook(scene->look, d, search.registry(), map, scene->camera, &space);
    const auto t3 = Clock::now();
    map_s += std::chrono::duration<double>(t1 - t0).count();
    detection_s += std::chrono::duration<double>(t2 - t1).count();
    apply_s += std::chrono::duration<double>(t3 - t2).count();
    state.ResumeTiming();
  }
  state.counters["occlusion_map_ms"] = 1e3 * map_s / state.iterations();
  state.counters["detection_ms"] = 1e3 * detection_s / state.iterations();
  state.counters["apply_ms"] = 1e3 * apply_s / state.iterations();
}
BENCHMARK(BM_BeliefUpdate)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cogrec::search
