// BM_StudyThroughput: trials a minute of `cogrec study --jobs 2` on case-study-sized trials
// (bench/data/throughput_study.yaml), the whole study as the command runs it: worker processes
// forked once with the object models read once, each world drawn, written, settled and its ground
// truth rendered, then the errand. Goal (issue 13): at least 60 trials a minute on the 2-core
// development machine. The counters say where a trial's time goes, summed over the study's
// trials and divided by the trials: the world (drawing, settling, findability), the bench's start
// and settling for the run, rendering, recognition, planning.
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "errand/scenario.h"
#include "study/study_file.h"
#include "study/study_runner.h"

namespace cogrec::study {
namespace {

void BM_StudyThroughput(benchmark::State& state) {
  const std::string out = (std::filesystem::temp_directory_path() / "cogrec_bench_study").string();
  const StudyConfig study = LoadStudy(COGREC_SOURCE_DIR "/bench/data/throughput_study.yaml");
  StudyRunOptions options;
  options.out_dir = out;
  options.jobs = static_cast<int>(state.range(0));
  options.models_path = errand::DefaultObjectModelsPath();
  options.progress = false;
  double wall_s = 0.0;
  int trials = 0;
  for (auto _ : state) {
    std::filesystem::remove_all(out);
    const StudyRunSummary summary = RunStudy(study, options);
    wall_s += summary.wall_time_s;
    trials += summary.ran;
  }
  double world = 0, run = 0, capture = 0, recognition = 0, planning = 0;
  int found = 0;
  const std::vector<nlohmann::json> lines = ReadTrialLines(out);
  for (const nlohmann::json& t : lines) {
    world += t["world_time_s"].get<double>();
    run += t["wall_time_s"].get<double>();
    capture += t["capture_s"].get<double>();
    recognition += t["recognition_s"].get<double>();
    planning += t["planning_s"].get<double>();
    found += t["found"].get<bool>();
  }
  const double n = std::max<std::size_t>(1, lines.size());
  std::filesystem::remove_all(out);
  state.counters["trials_per_min"] = 60.0 * trials / wall_s;
  state.counters["found"] = found;
  state.counters["world_s"] = world / n;
  state.counters["run_s"] = run / n;
  state.counters["start_settle_report_s"] = (run - capture - recognition - planning) / n;
  state.counters["capture_s"] = capture / n;
  state.counters["recognition_s"] = recognition / n;
  state.counters["planning_s"] = planning / n;
}
BENCHMARK(BM_StudyThroughput)->Arg(2)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace cogrec::study
