#include "errand/scenario.h"

#include <filesystem>

#include "core/input_error.h"
#include "core/yaml_reader.h"
#include "sim/catalogue.h"

namespace cogrec::errand {

std::string DefaultDetectionModelPath() { return COGREC_DEFAULT_DETECTION_MODEL; }
std::string DefaultObjectModelsPath() { return COGREC_DEFAULT_OBJECT_MODELS; }

namespace {

// `backend` and the `hw:` block that goes with `backend: hw` alone.
void ReadBackend(const YamlReader& top, Scenario* scenario) {
  const bool hw = top.Choice("backend", {"sim", "hw"}, "sim") == "hw";
  if (!hw) {
    if (top.Has("hw")) top.Fail("hw", "only with backend: hw (this scenario runs on the sim)");
    return;
  }
  if (!hw::HwBackendBuilt()) {
    top.Fail("backend", "hw needs the ROS 1 backend, which this build does not have (ROS 1 was "
                        "not found when it was configured; install it with scripts/install-deps "
                        "and configure again)");
  }
  scenario->backend = Scenario::Backend::kHw;
  scenario->hw = hw::ReadHwBackendParams(top.OptionalMap("hw"));
}

}  // namespace

ErrandParams ErrandParamsOf(const Scenario& scenario) {
  ErrandParams params;
  if (scenario.hw) params.timeouts = scenario.hw->motion_timeouts;
  return params;
}

Scenario LoadScenario(const std::string& path) {
  const YamlReader top = YamlReader::LoadFile(path);
  Scenario scenario;
  scenario.file = path;
  scenario.name = top.String("name", std::filesystem::path(path).stem().string());
  scenario.world = sim::LoadWorldConfig(top.ExistingPath("world"));
  scenario.target = top.String("target");
  scenario.light_scale = top.NonNegativeNumber("light_scale", 1.0);
  const int seed = top.Integer("seed", static_cast<int>(scenario.world.seed));
  if (seed < 0) top.Fail("seed", "must be zero or positive");
  scenario.seed = static_cast<unsigned>(seed);
  scenario.search = search::ReadSearchParams(top.OptionalMap("search"));
  scenario.detection_model_path =
      top.Has("detection_model") ? top.ExistingPath("detection_model") : DefaultDetectionModelPath();
  const YamlReader recognition = top.OptionalMap("recognition");
  recognition::RecognizerParams& r = scenario.recognition;
  r.front_end.octree.cell_size_m =
      recognition.PositiveNumber("octree_cell_size_m", r.front_end.octree.cell_size_m);
  r.front_end.contexts.max_contexts =
      recognition.Integer("max_contexts", r.front_end.contexts.max_contexts);
  r.front_end.contexts.min_height_m =
      recognition.NonNegativeNumber("min_context_height_m", r.front_end.contexts.min_height_m);
  recognition.Finish();
  std::string error;
  if (!r.IsValid(&error)) top.Fail("recognition", error);
  ReadBackend(top, &scenario);
  top.Finish();

  // The target must be an object the bench and the recognizer know.
  const sim::Catalogue catalogue = sim::LoadCatalogue(scenario.world.catalogue_path);
  catalogue.Get(scenario.target, top.Where("target"));
  for (const sim::ObjectConfig& object : scenario.world.objects) {
    scenario.target_in_world = scenario.target_in_world || object.model == scenario.target;
  }

  scenario.world.seed = scenario.seed;
  scenario.world.ambient *= scenario.light_scale;
  for (sim::LightConfig& light : scenario.world.lights) light.intensity *= scenario.light_scale;
  return scenario;
}

}  // namespace cogrec::errand
