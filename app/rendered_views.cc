#include "app/rendered_views.h"

#include <sstream>

#include "core/input_error.h"

namespace cogrec::app {

training::ClutterViewParams RenderedViewFlags::Params() const {
  training::ClutterViewParams params;
  params.views = rendered;
  params.seed = seed;
  params.context = context;
  params.arrangements = arrangements;
  return params;
}

void DeclareRenderedViewOptions(CommandOptions* options, RenderedViewFlags* flags,
                                const std::string& rendered_help) {
  options->Value("--rendered", &flags->rendered, rendered_help).AtLeast(0);
  options->Value("--world", &flags->world,
                 "World file whose room, first table, robot and lights the rendered views start "
                 "from")
      .ShowDefault();
  options->Value("--seed", &flags->seed, "Seed of the rendered views").ShowDefault();
  options->Parsed<std::vector<training::ClutterArrangement>>(
      "--arrangements", &flags->arrangements, "apart,touching,occlusion,image_edge,stacked",
      [](const std::string& text, const std::string& flag) {
        std::vector<training::ClutterArrangement> arrangements;
        std::stringstream list(text);
        for (std::string name; std::getline(list, name, ',');) {
          const auto arrangement = training::ParseClutterArrangement(name);
          if (!arrangement) {
            throw InputError(flag + ": unknown arrangement '" + name +
                             "' (valid: apart, touching, occlusion, image_edge, stacked)");
          }
          arrangements.push_back(*arrangement);
        }
        if (arrangements.empty()) throw InputError(flag + ": must name at least one arrangement");
        return arrangements;
      },
      "Arrangements of the rendered tables, comma-separated; view k is the (k mod count)-th: "
      "apart (3 cm between objects), touching (pairs 2 mm apart), occlusion (pairs one behind "
      "the other), image_edge (the table runs off the image), stacked (pairs, one on the "
      "other's top)");
  options->GlContext(&flags->context);
}

}  // namespace cogrec::app
