// libFuzzer target: a world file (LoadWorldConfig, as `cogrec render` and `cogrec run` read it),
// seeded with the repository's worlds/. Bad input must end in InputError; anything else that
// escapes (another exception, a sanitizer report, a crash) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/scratch_tree.h"
#include "sim/world_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cogrec::fuzz::FuzzFileLoader("world.yaml", data, size, [](const std::string& path) {
    cogrec::sim::LoadWorldConfig(path);
  });
}
