#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "app/commands.h"
#include "core/input_error.h"
#include "frame_io/frame_dir.h"
#include "sim/sim_backend.h"
#include "sim/test_bench.h"
#include "sim/world_config.h"

namespace cogrec::app {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

struct RenderFlags {
  std::string world;
  std::optional<BasePose2d> robot;
  std::optional<double> pan_deg;
  std::optional<double> tilt_deg;
  sim::GlContextKind context = sim::GlContextKind::kOsmesa;
  std::optional<unsigned> seed;
  bool ideal = false;
  std::string out;
};

std::optional<BasePose2d> ParseRobotPose(const std::string& text, const std::string& flag) {
  std::istringstream in(text);
  double values[3];
  char comma1 = 0, comma2 = 0;
  if (!(in >> values[0] >> comma1 >> values[1] >> comma2 >> values[2]) || comma1 != ',' ||
      comma2 != ',' || !(in >> std::ws).eof()) {
    throw InputError(flag + ": expected X,Y,YAW_DEG (metres, metres, degrees), got '" + text +
                     "'");
  }
  return BasePose2d{values[0], values[1], values[2] * kDegToRad};
}

// A joint angle from a flag (or the world's start pose) within the joint's limits [rad].
void CheckJointFlag(const char* flag, double angle_rad, double min_rad, double max_rad,
                    const char* joint, const std::string& urdf_path) {
  if (angle_rad >= min_rad - 1e-9 && angle_rad <= max_rad + 1e-9) return;
  char text[160];
  std::snprintf(text, sizeof(text),
                "%s: %s %.1f deg is outside the %s joint's limits [%.1f, %.1f] deg of ", flag,
                joint, angle_rad / kDegToRad, joint, min_rad / kDegToRad, max_rad / kDegToRad);
  throw InputError(text + urdf_path);
}

int RunRender(const RenderFlags& flags) {
  const sim::GlContextKind context = flags.context;
  const std::optional<BasePose2d>& start = flags.robot;
  const sim::WorldConfig world = sim::LoadWorldConfig(flags.world);

  sim::TestBenchOptions options;
  options.context = context;
  options.seed = flags.seed;
  if (flags.ideal) options.ideal = true;
  sim::TestBench bench(world, options);
  sim::SimBackend robot(&bench, start);
  const double pan_rad = flags.pan_deg ? *flags.pan_deg * kDegToRad : world.robot.start_pan_rad;
  const double tilt_rad =
      flags.tilt_deg ? *flags.tilt_deg * kDegToRad : world.robot.start_tilt_rad;
  // The backend takes only angles within the head's limits: flags outside are input errors.
  const HeadLimits limits = robot.head_limits();
  CheckJointFlag("--pan", pan_rad, limits.pan_min_rad, limits.pan_max_rad, "pan",
                 bench.robot().urdf_path());
  CheckJointFlag("--tilt", tilt_rad, limits.tilt_min_rad, limits.tilt_max_rad, "tilt",
                 bench.robot().urdf_path());
  robot.SetPanTilt(pan_rad, tilt_rad);
  const RgbdFrame frame = robot.Capture().frame;

  nlohmann::json metadata;
  metadata["world"] = world.file;
  metadata["seed"] = bench.seed();
  metadata["context"] = sim::ToString(context);
  metadata["gl_renderer"] = bench.renderer().context_description();
  metadata["ideal"] = bench.kinect().params().ideal;
  const BasePose2d base = robot.base_pose();
  metadata["robot"] = {{"x_m", base.x_m},
                       {"y_m", base.y_m},
                       {"yaw_deg", base.yaw_rad / kDegToRad},
                       {"pan_deg", robot.pan_rad() / kDegToRad},
                       {"tilt_deg", robot.tilt_rad() / kDegToRad}};
  nlohmann::json objects = nlohmann::json::object();
  std::map<int, std::size_t> pixel_counts;
  for (std::uint16_t label : robot.last_labels()) ++pixel_counts[label];
  std::string in_view;
  for (const sim::SettledObject& object : bench.physics().objects()) {
    objects[std::to_string(object.label_id)] = {{"name", object.name}, {"model", object.model}};
    if (pixel_counts.count(object.label_id) != 0) {
      in_view += (in_view.empty() ? "" : ", ") + object.name;
    }
  }
  metadata["objects"] = objects;
  WriteFrameDir(flags.out, frame, robot.last_labels(), metadata);
  std::printf("wrote %s (%s; objects in view: %s)\n", flags.out.c_str(),
              bench.renderer().context_description().c_str(),
              in_view.empty() ? "none" : in_view.c_str());
  return 0;
}

}  // namespace

Action AddRenderCommand(CLI::App* render) {
  auto flags = std::make_shared<RenderFlags>();
  auto options = std::make_shared<CommandOptions>(render);
  options->Value("world", &flags->world, "World file, e.g. worlds/homemate_room.yaml").Required();
  options->Parsed<std::optional<BasePose2d>>(
      "--robot", &flags->robot, "", ParseRobotPose,
      "Base pose X,Y,YAW_DEG in the world frame [m, m, deg]; default: the world's robot start");
  options->Value("--pan", &flags->pan_deg, "Camera pan [deg]; default: the world's");
  options->Value("--tilt", &flags->tilt_deg,
                 "Camera tilt [deg], negative looks down; default: the world's");
  options->GlContext(&flags->context);
  options->Value("--seed", &flags->seed,
                 "Seed for physics placement and sensor noise; default: the world's");
  options->Switch("--ideal", &flags->ideal, "Turn every Kinect effect off (exact depth, no noise)");
  options->Value("--out", &flags->out, "Output directory (written whole or not at all)")
      .Required();
  render->footer(
      "Writes DIR/rgb.png, depth.png (16-bit mm, registered to rgb), depth_raw.png (16-bit mm on "
      "the depth camera's grid), disparity_raw.png (11-bit raw disparity), labels.png (16-bit instance ids), cloud.pcd (organized XYZRGB, camera "
      "optical frame) frame.json (intrinsics, X_WC, id-to-object map, seed, context) and preview.png (RGB, false-colour depth and labels side by side).");
  return CheckedAction(options, [flags] { return RunRender(*flags); });
}

}  // namespace cogrec::app
