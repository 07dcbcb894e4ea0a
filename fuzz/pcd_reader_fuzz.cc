// libFuzzer target: an organized PCD as `cogrec recognize --cloud` and the mOSD readers take it
// (LoadOrganizedPcd, LoadPcdUintField for the ground-truth labels), seeded with fuzz/corpus/pcd
// (ascii, binary and binary_compressed headers, lying and truthful; fuzz/make_seed_corpus.py).
// Bad input must end in InputError.
#include <cstddef>
#include <cstdint>

#include "core/input_error.h"
#include "fuzz/scratch_tree.h"
#include "recognition/cloud_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = cogrec::fuzz::ScratchTree::Get().Write("cloud.pcd", data, size);
  try {
    cogrec::recognition::LoadOrganizedPcd(path.string());
  } catch (const cogrec::InputError&) {
  }
  try {
    cogrec::recognition::LoadPcdUintField(path.string(), "label");
  } catch (const cogrec::InputError&) {
  }
  return 0;
}
