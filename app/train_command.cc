#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/atomic_output.h"
#include "core/input_error.h"
#include "recognition/feature_models.h"
#include "sim/catalogue.h"
#include "sim/world_config.h"
#include "training/object_training.h"

namespace cogrec::app {
namespace {

namespace fs = std::filesystem;

struct TrainFlags {
  std::string world = "worlds/homemate_room.yaml";
  std::vector<std::string> objects;
  training::TrainingParams params;
  std::string out;
};

int RunTrain(const TrainFlags& flags) {
  const training::TrainingParams& params = flags.params;
  const sim::WorldConfig world = sim::LoadWorldConfig(flags.world);
  std::vector<std::string> objects = flags.objects;
  if (objects.empty()) {
    for (const auto& [name, entry] : sim::LoadCatalogue(world.catalogue_path).entries) {
      objects.push_back(name);
    }
  }
  training::TrainingReport report;
  const recognition::ObjectModelSet models =
      training::TrainObjectModels(world, objects, params, &report);

  WriteAtomically(flags.out, OutputKind::kFile, [&](const fs::path& staging) {
    recognition::WriteObjectModels(models, staging.string());
  });
  for (const std::string& object : objects) {
    std::printf("%-14s %3d views used, %3d without a segment, %3d poses skipped (base collides)\n",
                object.c_str(), report.UsedViews(object), report.UnsegmentedViews(object),
                report.CollidingViews(object));
  }
  std::printf("wrote %s (%zu objects, seed %u; %.1f s)\n", flags.out.c_str(),
              models.objects.size(), params.seed, report.seconds);
  return 0;
}

}  // namespace

Action AddTrainCommand(CLI::App* train) {
  auto flags = std::make_shared<TrainFlags>();
  auto options = std::make_shared<CommandOptions>(train);
  training::TrainingParams& params = flags->params;
  options->Value("--world", &flags->world,
                 "World file whose room, first table, robot and lights frame the training views")
      .ShowDefault();
  options->List("--objects", &flags->objects,
                "Catalogue objects to train, comma-separated; default: every catalogue object");
  options->List("--distances", &params.distances_m,
                "Horizontal distances from the table centre to the robot base [m], "
                "comma-separated")
      .ShowDefault()
      .Sets("TrainingParams.distances_m");
  options->Value("--azimuths", &params.azimuths,
                 "Base positions evenly spaced around the table at each distance")
      .ShowDefault()
      .Sets("TrainingParams.azimuths");
  options->List("--lights", &params.light_scales,
                "Factors on the world's light intensities and ambient level, comma-separated "
                "(1 = as in the world file)")
      .ShowDefault()
      .Sets("TrainingParams.light_scales");
  options->Value("--seed", &params.seed,
                 "Seed for physics placement and sensor noise; the same seed gives the same file")
      .ShowDefault();
  options->Value("--sift-bank", &params.fitting.max_sift_descriptors,
                 "SIFT descriptors kept per object, taken evenly over its views")
      .ShowDefault()
      .Sets("TrainingParams.fitting.max_sift_descriptors");
  options->GlContext(&params.context);
  options->Value("--out", &flags->out,
                 "Object models file to write (JSON, written whole or not at all)")
      .Required();
  train->footer(
      "Renders each object alone on the table from every distance x azimuth x light, runs the "
      "recognizer on each frame and fits each object's likelihood models (geometric Gaussians, "
      "colour exemplar views, SIFT bank). Poses where the base would collide are skipped. The file "
      "is what `cogrec recognize --models` loads.");
  return CheckedAction(options, [flags, options] {
    options->CheckParams(flags->params);
    return RunTrain(*flags);
  });
}

}  // namespace cogrec::app
