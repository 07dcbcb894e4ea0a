#pragma once

#include <string>
#include <vector>

#include "app/command_options.h"
#include "sim/gl/gl_context.h"
#include "training/clutter_views.h"

namespace cogrec::app {

// The randomized cluttered tables a subcommand renders besides its real scenes (--rendered N,
// drawn by training::ClutterGenerator from --world and --seed, on --context).
struct RenderedViewFlags {
  int rendered = 0;
  std::string world = "worlds/homemate_room.yaml";
  unsigned seed = 1;
  sim::GlContextKind context = sim::GlContextKind::kOsmesa;
  // View k is arranged as arrangements[k % size].
  std::vector<training::ClutterArrangement> arrangements =
      training::ClutterViewParams{}.arrangements;

  // The generator's params for these flags.
  training::ClutterViewParams Params() const;
};

// Declares --rendered (at least 0; `rendered_help` says what the subcommand does with the views),
// --world, --seed, --arrangements and --context: evaluate-segmentation and sensor-stats share
// this declaration.
void DeclareRenderedViewOptions(CommandOptions* options, RenderedViewFlags* flags,
                                const std::string& rendered_help);

}  // namespace cogrec::app
