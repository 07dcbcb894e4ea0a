#pragma once

#include <string>

#include "sim/world_config.h"

namespace cogrec::sim {

// Writes `world` as a world file that LoadWorldConfig reads back to the same values (docs/
// world_schema.md): each number the shortest text that reads back exactly, the catalogue and URDF as absolute paths
// so that the file can live anywhere. Objects with a region keep it; fixed objects keep their spot.
// `comment` opens the file as '#' lines. Throws InputError when the file cannot be written.
void WriteWorldFile(const WorldConfig& world, const std::string& path,
                    const std::string& comment = "");

}  // namespace cogrec::sim
