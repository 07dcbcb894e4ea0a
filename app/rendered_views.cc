#include "app/rendered_views.h"

namespace cogrec::app {

training::ClutterViewParams RenderedViewFlags::Params() const {
  training::ClutterViewParams params;
  params.views = rendered;
  params.seed = seed;
  params.context = context;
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
  options->GlContext(&flags->context);
}

}  // namespace cogrec::app
