// libFuzzer target: a study file (LoadStudy, as `cogrec study` reads it: the world distribution,
// conditions, planners, budget), seeded with the repository's scenarios/. Bad input must end in
// InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/scratch_tree.h"
#include "study/study_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cogrec::fuzz::FuzzFileLoader(
      "study.yaml", data, size, [](const std::string& path) { cogrec::study::LoadStudy(path); });
}
