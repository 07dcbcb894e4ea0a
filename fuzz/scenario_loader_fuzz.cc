// libFuzzer target: a scenario file (LoadScenario, as `cogrec run` reads it, with the world and
// backend blocks it names), seeded with the repository's scenarios/. Bad input must end in
// InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "errand/scenario.h"
#include "fuzz/scratch_tree.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cogrec::fuzz::FuzzFileLoader("scenario.yaml", data, size, [](const std::string& path) {
    cogrec::errand::LoadScenario(path);
  });
}
