#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/scenario_options.h"
#include "core/atomic_output.h"
#include "core/input_error.h"
#include "errand/scenario.h"
#include "errand/scenario_run.h"
#include "hw/fakenect_dump.h"
#include "hw/kinect_registration.h"

namespace cogrec::app {
namespace {

namespace fs = std::filesystem;

struct RecordFlags {
  ScenarioRunFlags scenario;
  std::string fakenect;
};

nlohmann::json RowMajor(const RigidTransform& X) {
  nlohmann::json m = nlohmann::json::array();
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) m.push_back(X.matrix()(row, col));
  }
  return m;
}

// The bench's Kinect as the driver needs it on replay: its disparity model and both cameras.
hw::KinectRegistration RegistrationOf(const sim::KinectParams& kinect, const RgbdFrame& frame) {
  hw::KinectRegistration r;
  r.depth = frame.depth_intrinsics;
  r.rgb = frame.rgb_intrinsics;
  r.X_CD = frame.X_WC.inverse() * frame.X_WD;
  r.disparity_offset = kinect.disparity_offset;
  r.disparity_subpixels = kinect.disparity_subpixels;
  r.baseline_m = kinect.baseline_m;
  // An ideal bench cuts no range: every representable level is a reading.
  r.min_range_m = kinect.ideal ? 1e-3 : kinect.MinRangeM();
  r.max_range_m = kinect.ideal ? 1e3 : kinect.MaxRangeM();
  r.fill_gaps = kinect.registration_gap_fill;
  return r;
}

int RunRecord(const RecordFlags& flags) {
  const fs::path dir(flags.fakenect);
  if (fs::exists(dir) && !(fs::is_directory(dir) && fs::is_empty(dir))) {
    throw InputError("--fakenect " + flags.fakenect + ": exists and is not an empty directory; "
                     "choose another");
  }
  errand::RunOptions options = flags.scenario.Options();
  const errand::Scenario scenario = errand::LoadScenario(flags.scenario.scenario);
  if (scenario.backend != errand::Scenario::Backend::kSim) {
    throw InputError(flags.scenario.scenario + ": backend: hw: cogrec record records the bench's "
                     "frames; run a scenario for the real robot with cogrec run");
  }
  std::size_t looks = 0;
  WriteAtomically(dir, OutputKind::kDirectory, [&](const fs::path& staging) {
    hw::FakenectDumpWriter writer(staging);
    nlohmann::json frames = nlohmann::json::array();
    options.on_look = [&](const errand::LookRecord& look) {
      const RgbdFrame& frame = look.frame;
      if (frames.empty()) {
        hw::WriteKinectRegistration(RegistrationOf(scenario.world.kinect, frame),
                                    staging / "kinect_registration.json");
      }
      // Gravity in the depth optical frame, as the accelerometer of a Kinect at rest reads it.
      const Eigen::Vector3d gravity_D =
          frame.X_WD.linear().transpose() * Eigen::Vector3d(0.0, 0.0, -hw::kStandardGravity);
      // Host time [s] paces the replay: the looks one Kinect frame apart, as the sensor
      // streams (the robot's motions between them are not replayed); the device timestamp is
      // that time in [us].
      const double frame_time_s =
          static_cast<double>(frames.size()) / scenario.world.kinect.frame_rate_hz;
      const double time_s = 1.0 + frame_time_s;
      const auto timestamp = static_cast<std::uint32_t>(std::lround(frame_time_s * 1e6));
      const hw::FakenectDumpWriter::FrameFiles files =
          writer.Append(time_s, timestamp, frame.raw_disparity, frame.rgb, gravity_D);
      frames.push_back({{"pose", look.step.pose},
                        {"time_s", time_s},
                        {"timestamp", timestamp},
                        {"accel", files.accel},
                        {"rgb", files.rgb},
                        {"depth", files.depth},
                        {"X_WC", RowMajor(frame.X_WC)},
                        {"X_WD", RowMajor(frame.X_WD)},
                        {"gravity_D", {gravity_D.x(), gravity_D.y(), gravity_D.z()}},
                        {"target_posterior", look.step.target_posterior},
                        {"objects", look.step.objects}});
    };
    const errand::RunOutcome outcome = errand::RunScenario(scenario, options);
    looks = frames.size();
    writer.Finish();
    const nlohmann::json j = {{"scenario", scenario.file},
                              {"target", scenario.target},
                              {"planner", outcome.planner},
                              {"seed", outcome.seed},
                              {"found", outcome.result.found},
                              {"frames", frames}};
    std::ofstream out(staging / "frames.json");
    out << j.dump(2) << "\n";
    out.close();
    if (!out) throw InputError("--fakenect " + flags.fakenect + ": cannot write frames.json");
  });
  std::printf("fakenect dump: %s (%zu frames; replay with `fakenect %s PROGRAM`)\n",
              flags.fakenect.c_str(), looks, flags.fakenect.c_str());
  return 0;
}

}  // namespace

Action AddRecordCommand(CLI::App* record) {
  auto flags = std::make_shared<RecordFlags>();
  auto options = std::make_shared<CommandOptions>(record);
  DeclareScenarioRunOptions(options.get(), &flags->scenario);
  options->Value("--fakenect", &flags->fakenect,
                 "Dump directory to write (written whole or not at all)")
      .Required();
  record->footer(
      "Runs the scenario as `cogrec run` does and writes every look as libfreenect's fakenect "
      "dump: INDEX.txt, a-*.dump (accelerometer), r-*.ppm (RGB), d-*.pgm (raw 11-bit "
      "disparity, host byte order, 2047 = none), plus kinect_registration.json (what the "
      "Kinect driver needs on replay) and frames.json (camera poses per frame). "
      "See docs/hardware.md.");
  return CheckedAction(options, [flags] { return RunRecord(*flags); });
}

}  // namespace cogrec::app
