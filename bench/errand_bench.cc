// BM_CaseStudyRun: the whole paper case study as `cogrec run` does it (scenario and models read,
// physics settled, every frame rendered with the full Kinect model, recognition, planning, the
// report written). Goal: under 5 s on the 2-core development machine.
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "errand/scenario.h"
#include "errand/scenario_run.h"

namespace cogrec::errand {
namespace {

void BM_CaseStudyRun(benchmark::State& state) {
  const std::string out = (std::filesystem::temp_directory_path() / "cogrec_bench_case_study").string();
  std::filesystem::remove_all(out);
  RunOptions options;
  options.models_path = DefaultObjectModelsPath();
  options.out_dir = out;
  int poses = 0;
  bool found = false;
  for (auto _ : state) {
    const Scenario scenario =
        LoadScenario(COGREC_SOURCE_DIR "/scenarios/paper_case_study.yaml");
    const RunOutcome outcome = RunScenario(scenario, options);
    poses = static_cast<int>(outcome.result.steps.size());
    found = outcome.result.found;
  }
  std::filesystem::remove_all(out);
  state.counters["poses"] = poses;
  state.counters["found"] = found;
}
BENCHMARK(BM_CaseStudyRun)->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace
}  // namespace cogrec::errand
