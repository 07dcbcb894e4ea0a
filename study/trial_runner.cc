#include "study/trial_runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "core/input_error.h"
#include "errand/scenario.h"
#include "errand/scenario_run.h"
#include "search/detection_model.h"
#include "sim/test_bench.h"
#include "sim/world_writer.h"
#include "study/planning_trial.h"

namespace cogrec::study {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr double kDeg = 180.0 / M_PI;
// Draws of a world before its trials are given up as not runnable.
constexpr int kWorldAttempts = 10;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

nlohmann::json ViewJson(const std::optional<TargetView>& view) {
  if (!view) return nullptr;
  return {{"x_m", view->base.x_m},       {"y_m", view->base.y_m},
          {"yaw_deg", view->base.yaw_rad * kDeg}, {"pan_deg", view->pan_rad * kDeg},
          {"tilt_deg", view->tilt_rad * kDeg},    {"visible_fraction", view->visible_fraction()},
          {"visible_px", view->visible_px}};
}

}  // namespace

nlohmann::json TrialHead(const StudyConfig& study, const WorldKey& key, int planner) {
  return {{"study", study.name},
          {"trial", TrialIndex(study, key.world, planner)},
          {"world", key.world},
          {"run", key.run},
          {"seed", key.seed},
          {"condition", study.conditions[key.condition].name},
          {"target", study.targets[key.target]},
          {"planner", study.planners[planner]},
          {"findable", false},
          {"best_view", nullptr},
          {"found", false},
          {"wrong_object", false},
          {"poses", 0},
          {"max_poses", study.max_poses},
          {"path_length_m", 0.0},
          {"status", ""},
          {"error_m", nullptr},
          {"error", nullptr},
          {"wall_time_s", 0.0},
          {"world_time_s", 0.0},
          {"capture_s", 0.0},
          {"recognition_s", 0.0},
          {"planning_s", 0.0}};
}

namespace {

void WriteScenario(const StudyConfig& study, const WorldKey& key, const std::string& dir) {
  std::ofstream out(fs::path(dir) / "scenario.yaml");
  out << "# World " << key.world << " of study '" << study.name << "' (" << study.file
      << "): condition " << study.conditions[key.condition].name << ", run " << key.run
      << ".\n# Rerun one trial alone: cogrec run " << dir << "/scenario.yaml --planner P --out DIR\n";
  if (study.mode == StudyMode::kPlanningOnly) {
    out << "# The study ran its trials planning only (docs/studies.md); cogrec run renders and "
           "recognises.\n";
  }
  out << "name: " << study.name << "_w" << key.world << "\n";
  out << "world: world.yaml\n";
  out << "target: " << study.targets[key.target] << "\n";
  out << "seed: " << key.seed << "\n";
  out << "light_scale: 1.0\n";
  if (!study.detection_model_path.empty()) {
    out << "detection_model: " << fs::absolute(study.detection_model_path).string() << "\n";
  }
  char stop[160];
  std::snprintf(stop, sizeof(stop),
                "search:\n  planner: %s\n  stop: {confirmation_threshold: %.17g, max_poses: %d}\n",
                study.planners.front().c_str(), study.confirmation_threshold, study.max_poses);
  out << stop;
  out.close();
  if (!out) throw InputError(dir + "/scenario.yaml: cannot write it");
}

}  // namespace

TrialRunner::TrialRunner(const StudyConfig& study, std::string out_dir,
                         const recognition::ObjectModelSet* models, sim::GlContextKind context)
    : study_(study),
      out_dir_(std::move(out_dir)),
      models_(models),
      context_(context),
      footprints_(study.footprints) {}

TrialRunner::~TrialRunner() = default;

std::string TrialRunner::WorldDir(const std::string& out_dir, int world) {
  char name[32];
  std::snprintf(name, sizeof(name), "w%05d", world);
  return (fs::path(out_dir) / "worlds" / name).string();
}

const WorldGenerator& TrialRunner::GeneratorFor(const WorldKey& key) {
  auto& generator = generators_[{key.condition, key.target}];
  if (!generator) {
    generator = std::make_unique<WorldGenerator>(study_.conditions[key.condition].worlds,
                                                 study_.targets[key.target], &footprints_);
  }
  return *generator;
}

// `message` with the study directory's own paths relative to it, so that a trial's error reads
// the same whichever directory (a shard's, a local run's) it ran in.
std::string TrialRunner::Relative(std::string message) const {
  const std::string prefix = out_dir_ + "/";
  for (std::size_t at; (at = message.find(prefix)) != std::string::npos;) {
    message.erase(at, prefix.size());
  }
  return message;
}

PlanningTrialInputs TrialRunner::PlanningInputs(const errand::Scenario& scenario,
                                                const sim::TestBench& bench, const WorldKey& key,
                                                double light_scale) const {
  const sim::WorldConfig& world = bench.world();
  PlanningTrialInputs in;
  in.world = errand::SearchWorldOf(world);
  in.target = errand::TargetPriorOf(world, sim::LoadCatalogue(world.catalogue_path),
                                    scenario.target);
  in.camera = errand::CameraModelOf(bench);
  in.detection = search::LoadDetectionModel(scenario.detection_model_path);
  in.search = scenario.search;
  in.search.random.seed = scenario.seed;
  in.start = {world.robot.start_x_m, world.robot.start_y_m, world.robot.start_yaw_rad};
  in.boxes = TrueBoxes(bench, scenario.target, &in.target_box);
  // The world's lights are scaled by the draw; the recognizer's measure is 1 in an ordinary lit
  // room.
  in.light = light_scale;
  in.seed = key.seed;
  return in;
}

void TrialRunner::RunPlanningOnly(PlanningTrialInputs in, int planner,
                                  nlohmann::json* line) const {
  in.search.planner = study_.planners[planner];
  const PlanningTrialResult r = RunPlanningTrial(in);
  (*line)["found"] = r.found;
  (*line)["poses"] = r.poses;
  (*line)["path_length_m"] = r.path_length_m;
  (*line)["status"] = search::ToString(r.status);
  if (r.estimate_W && in.target_box >= 0) {
    const double error_m = (*r.estimate_W - in.boxes[in.target_box].center_W).norm();
    (*line)["error_m"] = error_m;
    (*line)["wrong_object"] = error_m > study_.wrong_object_m;
  }
  (*line)["capture_s"] = r.observation_ms / 1000.0;
  (*line)["planning_s"] = r.planning_ms / 1000.0;
}

void TrialRunner::RunWorld(int world, const std::vector<int>& planners, const Emit& emit) {
  const WorldKey key = KeyOf(study_, world);
  const std::string dir = WorldDir(out_dir_, world);
  const std::string target = study_.targets[key.target];
  auto fail_all = [&](const std::string& why) {
    for (int p : planners) {
      nlohmann::json line = TrialHead(study_, key, p);
      line["error"] = Relative(why);
      emit(line);
    }
  };

  // The world, settled by the bench; the ground truth from the files the trials read.
  const auto world_start = Clock::now();
  Findability findability;
  std::string rejected;
  bool settled = false;
  // The scenario every planner runs, read from the file a rerun reads, and its settled world:
  // the bench of the findability renders, which every trial of the world then runs on.
  std::optional<errand::Scenario> scenario;
  std::unique_ptr<sim::TestBench> bench;
  double light_scale = 1.0;
  try {
    fs::create_directories(dir);
    WriteScenario(study_, key, dir);
    const WorldGenerator& generator = GeneratorFor(key);
    for (int attempt = 0; attempt < kWorldAttempts && !settled; ++attempt) {
      const GeneratedWorld drawn = generator.Make(key.seed, attempt);
      char comment[256];
      std::snprintf(comment, sizeof(comment),
                    "World %d of study '%s', drawn from seed %u (draw %d): target %s on %s, %d "
                    "clutter objects, %d occluders, light x%.3f.",
                    world, study_.name.c_str(), key.seed, attempt + 1, target.c_str(),
                    drawn.target_table.c_str(), drawn.clutter, drawn.occluders,
                    drawn.light_scale);
      sim::WriteWorldFile(drawn.world, (fs::path(dir) / "world.yaml").string(), comment);
      try {
        scenario = errand::LoadScenario((fs::path(dir) / "scenario.yaml").string());
        // The bench a run of the scenario would start (errand::RunOptions::bench); the last
        // draw's is gone first, so that two GL contexts never overlap.
        bench.reset();
        sim::TestBenchOptions options;
        options.context = context_;
        options.seed = scenario->seed;
        bench = std::make_unique<sim::TestBench>(scenario->world, options);
        findability = EvaluateFindability(bench.get(), target, drawn.target_table,
                                          study_.findable);
        light_scale = drawn.light_scale;
        settled = true;
      } catch (const InputError& e) {
        rejected = e.what();
      }
    }
    if (!settled) {
      fail_all("no world of " + std::to_string(kWorldAttempts) + " draws settled; the last: " +
               rejected);
      return;
    }
  } catch (const std::exception& e) {
    fail_all(e.what());
    return;
  }

  const double world_time_s = SecondsSince(world_start);
  // What a planning-only trial knows of the world, read once for all its planners.
  std::optional<PlanningTrialInputs> planning;
  for (int p : planners) {
    nlohmann::json line = TrialHead(study_, key, p);
    line["findable"] = findability.findable;
    line["best_view"] = ViewJson(findability.best);
    const auto start = Clock::now();
    try {
      if (study_.mode == StudyMode::kPlanningOnly) {
        if (!planning) planning = PlanningInputs(*scenario, *bench, key, light_scale);
        RunPlanningOnly(*planning, p, &line);
      } else {
        RunFull(*scenario, bench.get(), p, &line);
      }
    } catch (const std::exception& e) {
      line["error"] = Relative(e.what());
    }
    line["wall_time_s"] = SecondsSince(start);
    line["world_time_s"] = world_time_s;
    emit(line);
  }
}

void TrialRunner::RunFull(const errand::Scenario& scenario, sim::TestBench* bench, int planner,
                          nlohmann::json* out) const {
  nlohmann::json& line = *out;
  errand::RunOptions options;
  options.planner = study_.planners[planner];
  options.context = context_;
  options.models = models_;
  // The bench of the ground truth: the world is settled once for all its planners.
  options.bench = bench;
  const errand::RunOutcome outcome = errand::RunScenario(scenario, options);
  const errand::ErrandResult& r = outcome.result;
  line["found"] = r.found;
  line["wrong_object"] = r.found && (!outcome.error_m || *outcome.error_m > study_.wrong_object_m);
  line["poses"] = r.steps.size();
  line["path_length_m"] = r.path_length_m;
  line["status"] = search::ToString(r.status);
  if (outcome.error_m) line["error_m"] = *outcome.error_m;
  double capture_ms = 0.0, recognition_ms = 0.0, planning_ms = 0.0;
  for (const errand::ErrandStep& step : r.steps) {
    capture_ms += step.capture_ms;
    recognition_ms += step.recognition_ms;
    planning_ms += step.planning_ms;
  }
  line["capture_s"] = capture_ms / 1000.0;
  line["recognition_s"] = recognition_ms / 1000.0;
  line["planning_s"] = planning_ms / 1000.0;
}

}  // namespace cogrec::study
