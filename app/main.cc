// cogrec: the command line of the cognitive recognition test bench and robot software.
#include <cstdio>
#include <map>
#include <string>

#include "app/commands.h"
#include "core/input_error.h"
#include "core/robot_backend.h"
#include "sim/gl/gl_context.h"

int main(int argc, char** argv) {
  CLI::App app{
      "cogrec: visual object search under occlusion, on a simulated Kinect test bench or a real "
      "robot.\nRun `cogrec SUBCOMMAND --help` for each subcommand's flags."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show every subcommand's help");
  std::map<CLI::App*, cogrec::app::Action> actions;
  CLI::App* run = app.add_subcommand(
      "run", "Run an errand scenario on the simulated robot and write a report");
  actions[run] = cogrec::app::AddRunCommand(run);
  CLI::App* record = app.add_subcommand(
      "record", "Run a scenario and write its frames as a libfreenect (fakenect) Kinect dump");
  actions[record] = cogrec::app::AddRecordCommand(record);
  CLI::App* study = app.add_subcommand(
      "study", "Run a randomized study of many worlds and planners; merge shards; report");
  actions[study] = cogrec::app::AddStudyCommand(study);
  CLI::App* render = app.add_subcommand(
      "render", "Render one Kinect frame of a world from a robot pose and write it to a directory");
  actions[render] = cogrec::app::AddRenderCommand(render);
  CLI::App* recognize = app.add_subcommand(
      "recognize",
      "Recognize the objects of a frame or an organized PCD and write what the search gets");
  actions[recognize] = cogrec::app::AddRecognizeCommand(recognize);
  CLI::App* train = app.add_subcommand(
      "train", "Render each catalogue object on the test bench and learn its object models");
  actions[train] = cogrec::app::AddTrainCommand(train);
  CLI::App* evaluate = app.add_subcommand(
      "evaluate",
      "Render each catalogue object alone at given views and score how the models recognise it");
  actions[evaluate] = cogrec::app::AddEvaluateCommand(evaluate);
  CLI::App* evaluate_segmentation = app.add_subcommand(
      "evaluate-segmentation",
      "Score the segmentation against ground truth (real mOSD scenes), per kind of scene");
  actions[evaluate_segmentation] =
      cogrec::app::AddEvaluateSegmentationCommand(evaluate_segmentation);
  CLI::App* calibrate = app.add_subcommand(
      "calibrate",
      "Measure the search's detection table d(c, s) from recognition runs on rendered frames");
  actions[calibrate] = cogrec::app::AddCalibrateCommand(calibrate);
  CLI::App* sensor_stats = app.add_subcommand(
      "sensor-stats",
      "Measure depth images (real PCDs or rendered frames): noise, holes, shadows, side by side");
  actions[sensor_stats] = cogrec::app::AddSensorStatsCommand(sensor_stats);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string where = "cogrec";
    for (const auto* sub : app.get_subcommands()) where += " " + sub->get_name();
    std::fprintf(stderr, "%s: %s (see %s --help)\n", where.c_str(), e.what(), where.c_str());
    return 2;
  }
  try {
    for (auto* sub : app.get_subcommands()) return actions.at(sub)();
  } catch (const cogrec::InputError& e) {
    std::fprintf(stderr, "cogrec: %s\n", e.what());
    return 1;
  } catch (const cogrec::RobotError& e) {
    std::fprintf(stderr, "cogrec: the robot failed: %s\n", e.what());
    return 1;
  } catch (const cogrec::sim::GlContextError& e) {
    std::fprintf(stderr, "cogrec: the GL context could not start: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    // Not bad input that was foreseen: still one line and a non-zero exit, never an abort.
    std::fprintf(stderr, "cogrec: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
