#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/json_file.h"
#include "core/input_error.h"
#include "recognition/feature_models.h"
#include "sim/catalogue.h"
#include "sim/world_config.h"
#include "training/object_training.h"

namespace cogrec::app {
namespace {

namespace fs = std::filesystem;

struct EvaluateFlags {
  std::string world = "worlds/homemate_room.yaml";
  std::vector<std::string> objects;
  std::string models;
  training::EvaluationParams params;
  double min_posterior = 0.9;
  std::string json;
};

void WriteViews(const training::EvaluationReport& report, const EvaluateFlags& flags,
                const std::string& path) {
  nlohmann::json views = nlohmann::json::array();
  for (const training::EvaluatedView& v : report.views) {
    if (v.view.base_collides) continue;
    views.push_back({{"object", v.view.object},
                     {"distance_m", v.view.distance_m},
                     {"azimuth_rad", v.view.azimuth_rad},
                     {"light_scale", v.view.light_scale},
                     {"best_match", v.best_match},
                     {"best_posterior", v.best_posterior},
                     {"true_posterior", v.true_posterior},
                     {"correct", v.RecognisedAsItself(flags.min_posterior)},
                     {"feature_likelihoods", v.best_match.empty()
                                                 ? nlohmann::json(nullptr)
                                                 : LikelihoodsJson(v.likelihoods)}});
  }
  const nlohmann::json root = {{"models", flags.models},
                               {"seed", flags.params.seed},
                               {"min_posterior", flags.min_posterior},
                               {"geometric_only", flags.params.geometric_only},
                               {"views", views}};
  WriteJsonFile(path, root);
}

int RunEvaluate(const EvaluateFlags& flags) {
  const training::EvaluationParams& params = flags.params;
  if (!fs::exists(flags.models)) {
    throw InputError(flags.models + ": --models: no such file (write one with `cogrec train`)");
  }
  if (!flags.json.empty()) CheckJsonFolder(flags.json);
  const recognition::ObjectModelSet models = recognition::ReadObjectModels(flags.models);
  const sim::WorldConfig world = sim::LoadWorldConfig(flags.world);
  std::vector<std::string> objects = flags.objects;
  if (objects.empty()) {
    for (const auto& [name, entry] : sim::LoadCatalogue(world.catalogue_path).entries) {
      objects.push_back(name);
    }
  }
  const training::EvaluationReport report =
      training::EvaluateRecognition(world, objects, models, params);
  if (!flags.json.empty()) WriteViews(report, flags, flags.json);

  std::printf("%s", report.ConfusionMatrixText().c_str());
  int correct = 0, rendered = 0;
  for (const std::string& object : objects) {
    const int object_correct = report.Correct(object, flags.min_posterior);
    const int object_rendered = report.Rendered(object);
    correct += object_correct;
    rendered += object_rendered;
    std::printf("%-14s %3d of %3d recognised as itself at posterior >= %g\n", object.c_str(),
                object_correct, object_rendered, flags.min_posterior);
  }
  for (const training::EvaluatedView& v : report.views) {
    if (v.view.base_collides || v.RecognisedAsItself(flags.min_posterior)) continue;
    std::printf("  below: %s at %.2f m, azimuth %.1f deg, light %g -> %s, posterior of %s %.3f\n",
                v.view.object.c_str(), v.view.distance_m, v.view.azimuth_rad * 180.0 / M_PI,
                v.view.light_scale, v.best_match.empty() ? "(not segmented)" : v.best_match.c_str(),
                v.view.object.c_str(), v.true_posterior);
  }
  std::printf("%d of %d views at posterior >= %g (%.1f s)\n", correct, rendered,
              flags.min_posterior, report.seconds);
  return 0;
}

}  // namespace

Action AddEvaluateCommand(CLI::App* evaluate) {
  auto flags = std::make_shared<EvaluateFlags>();
  auto options = std::make_shared<CommandOptions>(evaluate);
  training::EvaluationParams& params = flags->params;
  options->Value("--world", &flags->world,
                 "World file whose room, first table, robot and lights frame the views")
      .ShowDefault();
  options->List("--objects", &flags->objects,
                "Catalogue objects to render, comma-separated; default: every one");
  options->Value("--models", &flags->models, "Object models file from `cogrec train`").Required();
  options->List("--distances", &params.distances_m,
                "Horizontal distances from the table centre to the robot base [m], "
                "comma-separated")
      .ShowDefault()
      .Sets("EvaluationParams.distances_m");
  options->Value("--azimuths", &params.azimuths,
                 "Base positions evenly spaced around the table at each distance")
      .ShowDefault()
      .Sets("EvaluationParams.azimuths");
  options->Value("--offset", &params.azimuth_offset_steps,
                 "Azimuths shifted by this fraction of a step, in [0, 1), so that they fall "
                 "between training views")
      .ShowDefault()
      .Sets("EvaluationParams.azimuth_offset_steps");
  options->List("--lights", &params.light_scales,
                "Factors on the world's light intensities and ambient level, comma-separated")
      .ShowDefault()
      .Sets("EvaluationParams.light_scales");
  options->Value("--seed", &params.seed,
                 "Seed for physics placement and sensor noise (training uses 1)")
      .ShowDefault();
  options->Value("--min-posterior", &flags->min_posterior,
                 "A view counts when its best match is the object with at least this posterior")
      .ShowDefault()
      .InRange(0.0, 1.0);
  options->Switch("--geometric-only", &params.geometric_only,
                  "Fuse only the nine geometric rows (colour and SIFT set to 0.5)");
  options->GlContext(&params.context);
  options->Value("--json", &flags->json,
                 "Also write every scored view, with its feature likelihoods per object, to this JSON "
                 "file (written whole or not at all)");
  evaluate->footer(
      "Renders each object alone on the table as `cogrec train` does, at the views given, and "
      "recognises each look with the models: prints the confusion matrix (true object x best "
      "match), per object the views recognised as itself at --min-posterior, and every view "
      "below it. The tuning views of docs/recognition.md are --seed 3 --azimuths 7 --offset 0.3 "
      "and --seed 4 --azimuths 9 --offset 0.6, both with --distances 1.0,1.2,1.5 --lights 1,0.25.");
  return CheckedAction(options, [flags, options] {
    options->CheckParams(flags->params);
    return RunEvaluate(*flags);
  });
}

}  // namespace cogrec::app
