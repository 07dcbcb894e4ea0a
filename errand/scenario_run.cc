#include "errand/scenario_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/atomic_output.h"
#include "core/input_error.h"
#include "errand/pictures.h"
#include "errand/target_in_view.h"
#include "frame_io/preview.h"
#include "hw/hw_backend.h"
#include "search/detection_model.h"
#include "sim/sim_backend.h"
#include "sim/test_bench.h"

namespace cogrec::errand {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kDeg = 180.0 / M_PI;

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// One column of summary.png: the RGB picture over the map, each 320 px wide (an empty `rgb`
// leaves its place blank).
cv::Mat SummaryColumn(const cv::Mat& rgb, const cv::Mat& map) {
  constexpr int kWidth = 320;
  cv::Mat top(kWidth * 3 / 4, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  if (!rgb.empty()) cv::resize(rgb, top, top.size(), 0, 0, cv::INTER_AREA);
  cv::Mat bottom;
  cv::resize(map, bottom, cv::Size(kWidth, map.rows * kWidth / map.cols), 0, 0, cv::INTER_AREA);
  cv::Mat column;
  cv::vconcat(top, bottom, column);
  return column;
}

std::string PoseName(int pose) {
  char name[16];
  std::snprintf(name, sizeof(name), "pose_%02d", pose);
  return name;
}

nlohmann::json StepJson(const ErrandStep& step, const std::optional<TargetInView>& truth) {
  nlohmann::json path = nlohmann::json::array();
  for (const Eigen::Vector2d& p : step.path_xy_W) path.push_back({p.x(), p.y()});
  return {{"pose", step.pose},
          {"robot", {{"x_m", step.base.x_m}, {"y_m", step.base.y_m},
                     {"yaw_deg", step.base.yaw_rad * kDeg}}},
          {"pan_deg", step.pan_rad * kDeg},
          {"tilt_deg", step.tilt_rad * kDeg},
          {"camera_W", Vec(step.X_WC.translation())},
          {"head", step.head},
          {"robot_time_s", step.robot_time_s},
          {"motion", step.motion},
          {"motion_s", step.motion_s},
          {"travel_m", step.travel_m},
          {"path_m", path},
          {"utility", step.utility},
          {"target_posterior", step.target_posterior},
          {"target_object", step.target_object},
          {"objects", step.objects},
          {"occluded_cells", step.occluded_cells},
          {"occlusion_boundary_cells", step.boundary_cells},
          {"remaining_mass", step.remaining_mass},
          {"capture_ms", step.capture_ms},
          {"recognition_ms", step.recognition_ms},
          {"planning_ms", step.planning_ms},
          {"ground_truth", truth ? ToJson(*truth) : nlohmann::json(nullptr)}};
}

std::string ProgressLine(const ErrandStep& step) {
  char line[320];
  std::snprintf(line, sizeof(line),
                "pose %d at (%.2f, %.2f) m, yaw %.0f deg, pan %.0f, tilt %.0f: utility %.3f, "
                "target posterior %.3f, %d objects, %d occluded cells (%s; recognition %.0f ms, "
                "planning %.0f ms)",
                step.pose, step.base.x_m, step.base.y_m, step.base.yaw_rad * kDeg,
                step.pan_rad * kDeg, step.tilt_rad * kDeg, step.utility, step.target_posterior,
                step.objects, step.occluded_cells, step.motion.c_str(), step.recognition_ms,
                step.planning_ms);
  return line;
}

// The poses table's ground-truth cell: how much of the target is in view, and in which segment.
std::string InViewCell(const std::optional<TargetInView>& truth) {
  if (!truth) return "-";
  if (truth->visible_px == 0) return "no";
  char cell[96];
  std::snprintf(cell, sizeof(cell), "%.0f %% (%d px)", 100.0 * truth->fraction_in_view(),
                truth->visible_px);
  std::string text = cell;
  if (truth->holding) {
    std::snprintf(cell, sizeof(cell), ", segment %d (%s)", truth->holding->id,
                  truth->holding->best_match.c_str());
    text += cell;
  }
  return text;
}

// report.md: every picture in order with one line each.
std::string ReportMarkdown(const Scenario& scenario, const RunOutcome& outcome,
                           const std::vector<std::optional<TargetInView>>& truths) {
  const ErrandResult& r = outcome.result;
  std::string md = "# cogrec run: " + scenario.name + "\n\n";
  char line[512];
  std::snprintf(line, sizeof(line),
                "Target `%s`, planner `%s`, seed %u, scenario `%s`. **%s** after %zu poses "
                "(%s); path %.2f m; wall time %.2f s.\n\n",
                scenario.target.c_str(), outcome.planner.c_str(), outcome.seed,
                scenario.file.c_str(), r.found ? "Found" : "Not found", r.steps.size(),
                r.message.c_str(), r.path_length_m, outcome.wall_time_s);
  md += line;
  if (r.estimate_W) {
    std::snprintf(line, sizeof(line), "Estimate (%.3f, %.3f, %.3f) m", r.estimate_W->x(),
                  r.estimate_W->y(), r.estimate_W->z());
    md += line;
    if (outcome.error_m) {
      std::snprintf(line, sizeof(line), ", %.3f m from the true position", *outcome.error_m);
      md += line;
    }
    md += ".\n\n";
  }
  md += "![summary](summary.png)\n\nAt a glance: each pose's frame over its belief map, then the "
        "trajectory.\n\n";
  md += "![trajectory](trajectory.png)\n\nThe trajectory: each pose's base (circle, numbered) and "
        "field of view; the green one confirmed the target; the red cross is the estimate, the "
        "black one the truth.\n\n";
  md += "| pose | robot (x, y, yaw) | pan, tilt | utility | target posterior | objects | "
        "occluded cells | target in view (truth) |\n|---|---|---|---|---|---|---|---|\n";
  for (const ErrandStep& s : r.steps) {
    std::snprintf(line, sizeof(line),
                  "| %d | (%.2f, %.2f, %.0f°) | %.0f°, %.0f° | %.3f | %.3f | %d | %d | %s |\n",
                  s.pose, s.base.x_m, s.base.y_m, s.base.yaw_rad * kDeg, s.pan_rad * kDeg,
                  s.tilt_rad * kDeg, s.utility, s.target_posterior, s.objects, s.occluded_cells,
                  InViewCell(truths[s.pose - 1]).c_str());
    md += line;
  }
  for (const ErrandStep& s : r.steps) {
    const std::string name = PoseName(s.pose);
    std::snprintf(line, sizeof(line), "\n## Pose %d\n\n", s.pose);
    md += line;
    md += "![rgb](" + name + "_rgb.png)\n\n";
    const std::optional<TargetInView>& truth = truths[s.pose - 1];
    if (truth) md += "Ground truth: " + Describe(*truth, scenario.target) + ".\n\n";
    std::snprintf(line, sizeof(line),
                  "What recognition segmented (ids, red rings: occlusion boundary cells); the "
                  "most likely target boxed, posterior %.3f.\n\n",
                  s.target_posterior);
    md += line;
    md += "![depth](" + name + "_depth.png)\n\nDepth, registered to RGB (0.5 m red to 4.5 m "
          "blue, black: no reading).\n\n";
    md += "![map](" + name + "_map.png)\n\n";
    std::snprintf(line, sizeof(line),
                  "The belief after this look, top-down: %d occluded cells in view (magenta), "
                  "registered objects, the field of view.\n",
                  s.occluded_cells);
    md += line;
  }
  return md;
}

// Instance label k's name, and the target's label (the first object of its model).
LabelNames LabelNamesOf(const sim::TestBench& bench, const std::string& target) {
  LabelNames names;
  names.names.assign(1, "");
  for (const sim::SettledObject& object : bench.physics().objects()) {
    if (static_cast<int>(names.names.size()) <= object.label_id) {
      names.names.resize(object.label_id + 1);
    }
    names.names[object.label_id] = object.name;
    if (names.target_label == 0 && object.model == target) names.target_label = object.label_id;
  }
  return names;
}

// The ground truth of one look: the capture's labels from the sim backend, the target drawn
// alone from the same camera; none when the world has no target.
std::optional<TargetInView> EvaluateLook(const LookRecord& look, const LabelNames& names,
                                         sim::TestBench* bench, const sim::SimBackend& robot) {
  if (names.target_label == 0) return std::nullopt;
  const int unoccluded = bench->UnoccludedPixelCount(names.target_label, look.frame.X_WC);
  return EvaluateTargetInView(robot.last_labels(), unoccluded, names, look.recognition,
                              look.step.target_object);
}

// A bench handed to the run must be the one it would start: built from the scenario's world (its
// file, with the scenario's light scale applied) and the run's seed.
void CheckSharedBench(const sim::TestBench& bench, const Scenario& scenario, unsigned seed) {
  const sim::WorldConfig& have = bench.world();
  const sim::WorldConfig& want = scenario.world;
  bool same = bench.seed() == seed && have.file == want.file && have.ambient == want.ambient &&
              have.lights.size() == want.lights.size();
  for (std::size_t k = 0; same && k < want.lights.size(); ++k) {
    same = have.lights[k].intensity == want.lights[k].intensity;
  }
  if (!same) {
    throw InputError(scenario.file + ": the bench given to the run (RunOptions::bench) is not of "
                     "this scenario's world file, light scale and seed " + std::to_string(seed));
  }
}

// The robot a run drives: the test bench and its simulated robot, or the real one through the
// scenario's hw block (no bench, so no ground truth).
struct RunRobot {
  RunRobot(const Scenario& scenario, const RunOptions& options, unsigned seed) {
    if (scenario.backend == Scenario::Backend::kSim) {
      if (options.bench != nullptr) {
        CheckSharedBench(*options.bench, scenario, seed);
        bench = options.bench;
        bench->RestartFrames();
      } else {
        sim::TestBenchOptions bench_options;
        bench_options.context = options.context;
        bench_options.seed = seed;
        own_bench = std::make_unique<sim::TestBench>(scenario.world, bench_options);
        bench = own_bench.get();
      }
      sim = std::make_unique<sim::SimBackend>(bench);
      backend = sim.get();
      return;
    }
    urdf.emplace(sim::RobotModel::Load(scenario.world.robot.urdf_path));
    hw_backend = hw::MakeHwBackend(*scenario.hw, urdf->head_limits());
    backend = hw_backend.get();
  }
  // The head's kinematics, from the URDF.
  const sim::RobotModel& kinematics() const { return bench ? bench->robot() : *urdf; }

  sim::TestBench* bench = nullptr;  // own_bench's or the options'
  std::unique_ptr<sim::TestBench> own_bench;
  std::unique_ptr<sim::SimBackend> sim;
  std::optional<sim::RobotModel> urdf;
  std::unique_ptr<RobotBackend> hw_backend;
  RobotBackend* backend = nullptr;
};

// The options' files and output directory, checked before anything is read or rendered.
void CheckRunOptions(const RunOptions& options) {
  if (options.models == nullptr && !fs::is_regular_file(options.models_path)) {
    throw InputError("object models " + options.models_path +
                     ": no such file; build them (`ninja -C build object_models`) or train them "
                     "with `cogrec train --out FILE` and pass --models FILE");
  }
  const fs::path out(options.out_dir);
  if (!options.out_dir.empty() && fs::exists(out) &&
      !(fs::is_directory(out) && (fs::is_empty(out) || fs::exists(out / "result.json")))) {
    throw InputError(options.out_dir +
                     ": exists and is not a run report directory; choose another --out");
  }
}

// result.json without its wall time (docs/scenarios.md).
nlohmann::json ResultJson(const Scenario& scenario, const RunOptions& options, bool simulated,
                          const RunOutcome& outcome,
                          const std::vector<std::optional<TargetInView>>& truths) {
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["scenario_file"] = scenario.file;
  j["target"] = scenario.target;
  j["planner"] = outcome.planner;
  j["seed"] = outcome.seed;
  j["backend"] = simulated ? "sim" : "hw";
  j["context"] = simulated ? nlohmann::json(sim::ToString(options.context)) : nullptr;
  j["found"] = outcome.result.found;
  j["status"] = search::ToString(outcome.result.status);
  j["message"] = outcome.result.message;
  j["poses"] = outcome.result.steps.size();
  j["estimate_m"] = outcome.result.estimate_W ? Vec(*outcome.result.estimate_W) : nullptr;
  j["truth_m"] = outcome.truth_W ? Vec(*outcome.truth_W) : nullptr;
  j["error_m"] = outcome.error_m ? nlohmann::json(*outcome.error_m) : nullptr;
  j["path_length_m"] = outcome.result.path_length_m;
  j["steps"] = nlohmann::json::array();
  for (const ErrandStep& step : outcome.result.steps) {
    j["steps"].push_back(StepJson(step, truths[step.pose - 1]));
  }
  return j;
}

// result.json and report.md into the staging directory.
void WriteReportFiles(const fs::path& staging, const Scenario& scenario, const RunOptions& options,
                      const RunOutcome& outcome,
                      const std::vector<std::optional<TargetInView>>& truths) {
  std::ofstream json_file(staging / "result.json");
  json_file << outcome.json.dump(2) << "\n";
  std::ofstream md_file(staging / "report.md");
  md_file << ReportMarkdown(scenario, outcome, truths);
  json_file.close();
  md_file.close();
  if (!json_file || !md_file) throw InputError(options.out_dir + ": cannot write the report");
}

}  // namespace

search::SearchWorld SearchWorldOf(const sim::WorldConfig& world) {
  search::SearchWorld out;
  out.room_size_m = {world.room.width_m, world.room.length_m};
  for (std::size_t k = 0; k < world.tables.size(); ++k) {
    const sim::TableConfig& t = world.tables[k];
    search::TableLayout table;
    table.id = static_cast<int>(k);
    table.center_xy_W = {t.center_m[0], t.center_m[1]};
    table.size_xy_m = {t.size_m[0], t.size_m[1]};
    table.yaw_rad = t.yaw_rad;
    table.top_height_m = t.size_m[2];
    out.tables.push_back(table);
  }
  return out;
}

search::TargetPrior TargetPriorOf(const sim::WorldConfig& world, const sim::Catalogue& catalogue,
                                  const std::string& target) {
  search::TargetPrior prior;
  prior.name = target;
  const sim::CatalogueEntry& entry = catalogue.Get(target, world.file);
  // "table" is the only context kind the worlds have: every table, equally likely.
  for (const std::string& context : entry.found_on) {
    if (context != "table") continue;
    for (std::size_t k = 0; k < world.tables.size(); ++k) {
      prior.contexts.push_back({static_cast<int>(k), 1.0});
    }
  }
  return prior;
}

search::CameraModel CameraModelOf(const sim::RobotModel& robot, const CameraIntrinsics& rgb,
                                  double min_range_m, double max_range_m) {
  search::CameraModel camera;
  const Eigen::Vector3d pan = robot.pan_origin_B(), tilt = robot.tilt_origin_B();
  camera.pan_axis_xy_B = pan.head<2>();
  camera.tilt_axis_height_m = tilt.z();
  camera.camera_from_tilt_axis_m = robot.rgb_origin_B() - tilt;
  camera.pan_min_rad = robot.pan_min_rad();
  camera.pan_max_rad = robot.pan_max_rad();
  camera.tilt_min_rad = robot.tilt_min_rad();
  camera.tilt_max_rad = robot.tilt_max_rad();
  camera.fov_h_rad = 2.0 * std::atan(0.5 * rgb.width / rgb.fx);
  camera.fov_v_rad = 2.0 * std::atan(0.5 * rgb.height / rgb.fy);
  camera.min_range_m = min_range_m;
  camera.max_range_m = max_range_m;
  camera.base_radius_m = robot.base_radius_m();
  return camera;
}

search::CameraModel CameraModelOf(const sim::TestBench& bench) {
  return CameraModelOf(bench.robot(), bench.kinect().rgb_intrinsics(),
                       bench.kinect().params().MinRangeM(), bench.kinect().params().MaxRangeM());
}

search::CameraModel CameraModelOf(const sim::RobotModel& robot, const RobotBackend& backend) {
  const CameraCalibration calibration = backend.camera_calibration();
  search::CameraModel camera =
      CameraModelOf(robot, calibration.rgb, calibration.min_range_m, calibration.max_range_m);
  const HeadLimits limits = backend.head_limits();
  camera.pan_min_rad = limits.pan_min_rad;
  camera.pan_max_rad = limits.pan_max_rad;
  camera.tilt_min_rad = limits.tilt_min_rad;
  camera.tilt_max_rad = limits.tilt_max_rad;
  return camera;
}

RunOutcome RunScenario(const Scenario& scenario, const RunOptions& options) {
  const auto start = Clock::now();
  CheckRunOptions(options);
  const fs::path out(options.out_dir);
  ErrandInputs inputs;
  inputs.search = scenario.search;
  if (options.planner) {
    inputs.search.planner = *options.planner;
    std::string error;
    if (!inputs.search.IsValid(&error)) throw InputError("--planner: " + error);
  }
  RunOutcome outcome;
  outcome.planner = inputs.search.planner;
  outcome.seed = options.seed.value_or(scenario.seed);
  inputs.search.random.seed = outcome.seed;
  // Everything that reads files comes before the bench starts rendering.
  recognition::ObjectModelSet read_models;
  if (options.models == nullptr) read_models = recognition::ReadObjectModels(options.models_path);
  const recognition::Recognizer recognizer(
      scenario.recognition, options.models != nullptr ? *options.models : read_models,
      scenario.target);
  inputs.detection = search::LoadDetectionModel(scenario.detection_model_path);
  const sim::Catalogue catalogue = sim::LoadCatalogue(scenario.world.catalogue_path);
  inputs.world = SearchWorldOf(scenario.world);
  inputs.target = TargetPriorOf(scenario.world, catalogue, scenario.target);

  RunRobot run_robot(scenario, options, outcome.seed);
  RobotBackend& robot = *run_robot.backend;
  inputs.camera = CameraModelOf(run_robot.kinematics(), robot);
  const ErrandParams errand_params = ErrandParamsOf(scenario);
  const BasePose2d start_pose = robot.base_pose();
  sim::TestBench* bench = run_robot.bench;

  // Half-size copies of each pose's pictures for summary.png.
  std::vector<cv::Mat> summary_columns;
  // The evaluator's view of each look, from the bench's labels of that capture.
  std::vector<std::optional<TargetInView>> truths;
  const LabelNames names = bench ? LabelNamesOf(*bench, scenario.target) : LabelNames{};
  auto run = [&](const fs::path* staging) {
    const LookObserver observer = [&](const LookRecord& look) {
      if (options.progress) std::fprintf(stderr, "%s\n", ProgressLine(look.step).c_str());
      truths.push_back(bench ? EvaluateLook(look, names, bench, *run_robot.sim)
                             : std::optional<TargetInView>());
      if (options.on_look) options.on_look(look);
      if (staging == nullptr) return;
      const std::string name = PoseName(look.step.pose);
      char label[64];
      std::snprintf(label, sizeof(label), "%s? %.3f", scenario.target.c_str(),
                    look.step.target_posterior);
      const cv::Mat rgb = DrawSegments(look.frame.rgb, look.frame.rgb_intrinsics.width,
                                       look.frame.rgb_intrinsics.height, look.recognition,
                                       look.step.target_object, label);
      const cv::Mat map = DrawBeliefMap(look, inputs.world, inputs.camera);
      WriteImage(*staging / (name + "_rgb.png"), rgb);
      WriteImage(*staging / (name + "_depth.png"), DepthFalseColour(look.frame));
      WriteImage(*staging / (name + "_map.png"), map);
      summary_columns.push_back(SummaryColumn(rgb, map));
    };
    outcome.result = RunErrand(robot, recognizer, inputs, errand_params, observer);

    // The evaluator: ground truth from the bench, after the run (none on the real robot).
    if (bench) {
      for (const sim::SettledObject& object : bench->physics().objects()) {
        if (object.model == scenario.target) outcome.truth_W = bench->ObjectCentreW(object);
      }
    }
    if (outcome.result.estimate_W && outcome.truth_W) {
      outcome.error_m = (*outcome.result.estimate_W - *outcome.truth_W).norm();
    }
    outcome.json = ResultJson(scenario, options, bench != nullptr, outcome, truths);
    if (staging == nullptr) {
      outcome.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
      outcome.json["wall_time_s"] = outcome.wall_time_s;
      return;
    }
    const cv::Mat trajectory = DrawTrajectory(inputs.world, inputs.camera, outcome.result,
                                              start_pose, outcome.truth_W);
    WriteImage(*staging / "trajectory.png", trajectory);
    summary_columns.push_back(SummaryColumn(cv::Mat(), trajectory));
    cv::Mat summary;
    cv::hconcat(summary_columns, summary);
    WriteImage(*staging / "summary.png", summary);
    outcome.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
    outcome.json["wall_time_s"] = outcome.wall_time_s;
    WriteReportFiles(*staging, scenario, options, outcome, truths);
  };
  if (options.out_dir.empty()) {
    run(nullptr);
  } else {
    WriteAtomically(out, OutputKind::kDirectory, [&](const fs::path& staging) { run(&staging); });
  }
  return outcome;
}

}  // namespace cogrec::errand
