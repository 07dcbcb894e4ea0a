#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/yaml_reader.h"
#include "sim/world_config.h"

namespace cogrec::study {

// A closed interval a value is drawn from uniformly; lo == hi is a fixed value.
struct Range {
  double lo = 0.0, hi = 0.0;
};

// Where the clutter of a table stands.
enum class ClutterPlacement {
  kApart,     // every object at least 3 cm from its neighbours
  kTouching,  // objects in pairs, side by side 2 mm apart, turned alike
  kStacked,   // objects in pairs, the second on the first's top where it holds one (else apart)
};

// Where occluders stand on the target's table.
enum class OccluderPlacement {
  kNone,
  kBetweenTargetAndStart,  // on the line from the target to the robot's start, just in front
  kAroundTarget,           // at random bearings around the target, just beyond it
};

enum class RobotStart {
  kCorner,     // the room corner nearest the world origin, facing the first table
  kAnyCorner,  // one of the four corners, drawn
  kRandom,     // anywhere free on the floor, facing the nearest table
};

// The distribution a study's worlds are drawn from (docs/studies.md, "World distribution"). The
// room, its lights, the robot's URDF, the catalogue and the Kinect come from `base_world`; the
// tables, the objects, the light level and the robot's start are drawn.
struct WorldDistribution {
  std::string base_world;  // resolved path
  // Tables: how many, their sizes; the first stands in the middle of the room when `centred`.
  Range table_count{1, 1};
  Range table_x_m{0.6, 0.6}, table_y_m{0.6, 0.6}, table_height_m{0.73, 0.73};
  bool centred = true;
  // Free floor between two tables, so that the base passes between them [m].
  double table_gap_m = 0.6;
  // Clutter per table (the target and occluders not counted) and which models it is drawn from
  // (empty: every catalogue model that is not the target and not an occluder).
  Range clutter_count{3, 6};
  std::vector<std::string> clutter_models;
  std::vector<ClutterPlacement> clutter_placements = {ClutterPlacement::kApart};
  // Occluders on the target's table.
  Range occluder_count{0, 0};
  std::vector<std::string> occluder_models;  // empty: every catalogue occluder
  OccluderPlacement occluders = OccluderPlacement::kNone;
  // Scales every light and the ambient level of the base world.
  Range light_scale{1.0, 1.0};
  RobotStart start = RobotStart::kCorner;
};

// Reads a `worlds:` mapping; absent keys keep `defaults` (a condition's mapping overrides the
// study's). Throws InputError "file: key.path: rule".
WorldDistribution ReadWorldDistribution(const YamlReader& reader,
                                        const WorldDistribution& defaults);

// One drawn world.
struct GeneratedWorld {
  sim::WorldConfig world;
  std::string target_table;  // the table the target stands on
  double light_scale = 1.0;
  int clutter = 0, occluders = 0;  // objects placed (fewer than drawn when a table is full)
};

// A catalogue model's footprint on a table: the half extents of its mesh's xy bounds [m].
struct ModelFootprint {
  std::string model;
  double half_x_m = 0.0, half_y_m = 0.0;
  double top_half_x_m = 0.0, top_half_y_m = 0.0;  // of its top (training::TopHolds)
};

// The footprints of every model of a catalogue, by the catalogue's path. Measuring them reads
// every mesh, so a study measures each catalogue once and hands the cache to its generators.
using FootprintCache = std::map<std::string, std::vector<ModelFootprint>>;

// Draws worlds of a distribution for a target. Everything of a world comes from (seed, attempt):
// attempt > 0 draws another world for the same trial when the physics rejected one.
class WorldGenerator {
 public:
  // Reads the base world, the catalogue and the meshes' footprints (from `footprints` when it
  // holds the catalogue's, and added to it when not); throws InputError for a model name the
  // catalogue does not know or a target that is not a catalogue target.
  WorldGenerator(WorldDistribution distribution, std::string target,
                 FootprintCache* footprints = nullptr);

  GeneratedWorld Make(std::uint32_t seed, int attempt = 0) const;

  const WorldDistribution& distribution() const { return distribution_; }

  using Footprint = ModelFootprint;

 private:
  WorldDistribution distribution_;
  std::string target_;
  sim::WorldConfig base_;
  std::vector<Footprint> clutter_, occluders_;
  Footprint target_footprint_;
};

}  // namespace cogrec::study
