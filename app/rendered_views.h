#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "core/input_error.h"
#include "training/clutter_views.h"

namespace cogrec::app {

// The randomized cluttered tables a subcommand renders besides its real scenes (--rendered N,
// drawn by training::ClutterGenerator from --world and --seed).
struct RenderedViewFlags {
  int rendered = 0;
  std::string world = "worlds/homemate_room.yaml";
  unsigned seed = 1;
  std::string context = "osmesa";

  // The generator's params for these flags. Throws InputError naming the flag.
  training::ClutterViewParams Params() const {
    if (rendered < 0) throw InputError("--rendered: must be 0 or more views");
    training::ClutterViewParams params;
    params.views = rendered;
    params.seed = seed;
    params.context = sim::ParseGlContextKind(context, "--context");
    return params;
  }
};

// --rendered (described by what the subcommand does with the views), --world, --seed, --context.
inline void AddRenderedViewOptions(CLI::App* command, RenderedViewFlags* flags,
                                   const std::string& rendered_help) {
  command->add_option("--rendered", flags->rendered, rendered_help);
  command->add_option("--world", flags->world,
                      "World file whose room, first table, robot and lights the rendered views "
                      "start from")
      ->capture_default_str();
  command->add_option("--seed", flags->seed, "Seed of the rendered views")->capture_default_str();
  command->add_option("--context", flags->context, "Offscreen GL context: osmesa or egl")
      ->capture_default_str();
}

}  // namespace cogrec::app
