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
  std::vector<double> distances_m = training::TrainingParams{}.distances_m;
  int azimuths = training::TrainingParams{}.azimuths;
  std::vector<double> light_scales = training::TrainingParams{}.light_scales;
  unsigned seed = training::TrainingParams{}.seed;
  std::string context = "osmesa";
  std::string out;
};

int RunTrain(const TrainFlags& flags) {
  training::TrainingParams params;
  params.distances_m = flags.distances_m;
  params.azimuths = flags.azimuths;
  params.light_scales = flags.light_scales;
  params.seed = flags.seed;
  params.context = sim::ParseGlContextKind(flags.context, "--context");
  std::string error;
  if (!params.IsValid(&error)) {
    throw InputError(InFlagTerms(error, {{"TrainingParams.distances_m", "--distances"},
                                         {"TrainingParams.azimuths", "--azimuths"},
                                         {"TrainingParams.light_scales", "--lights"}}));
  }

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
  train->add_option("--world", flags->world,
                    "World file whose room, first table, robot and lights frame the training views")
      ->capture_default_str();
  train->add_option("--objects", flags->objects,
                    "Catalogue objects to train, comma-separated; default: every catalogue object")
      ->delimiter(',');
  train->add_option("--distances", flags->distances_m,
                    "Horizontal distances from the table centre to the robot base [m], "
                    "comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  train->add_option("--azimuths", flags->azimuths,
                    "Base positions evenly spaced around the table at each distance")
      ->capture_default_str();
  train->add_option("--lights", flags->light_scales,
                    "Factors on the world's light intensities and ambient level, comma-separated "
                    "(1 = as in the world file)")
      ->delimiter(',')
      ->capture_default_str();
  train->add_option("--seed", flags->seed,
                    "Seed for physics placement and sensor noise; the same seed gives the same file")
      ->capture_default_str();
  train->add_option("--context", flags->context, "Offscreen GL context: osmesa or egl")
      ->capture_default_str();
  train->add_option("--out", flags->out,
                    "Object models file to write (JSON, written whole or not at all)")
      ->required();
  train->footer(
      "Renders each object alone on the table from every distance x azimuth x light, runs the "
      "recognizer on each frame and fits each object's likelihood models (geometric Gaussians, "
      "colour exemplar views, SIFT bank). Poses where the base would collide are skipped. The file "
      "is what `cogrec recognize --models` loads.");
  return [flags] { return RunTrain(*flags); };
}

}  // namespace cogrec::app
