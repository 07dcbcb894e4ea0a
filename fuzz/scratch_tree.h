#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/input_error.h"

namespace cogrec::fuzz {

// A scratch directory for one fuzzing process, laid out like the top of the source tree: models/,
// worlds/ and scenarios/ are links to the repository's, and inputs are written into input/, so
// that the relative paths the repository's own files hold (../models/catalogue.yaml,
// ../worlds/homemate_room.yaml) resolve from a mutated copy of them. Removed at exit.
class ScratchTree {
 public:
  static ScratchTree& Get();

  // Writes `size` bytes to input/<name> (replacing it) and returns its path.
  std::filesystem::path Write(const std::string& name, const std::uint8_t* data, std::size_t size);
  // input/, emptied.
  const std::filesystem::path& FreshInputDir();
  const std::filesystem::path& input_dir() const { return input_; }

 private:
  ScratchTree();
  std::filesystem::path root_, input_;
};

// The body of a loader's fuzzer: writes the input to input/<name> and loads it with
// load(path). Bad input must end in InputError; anything else escapes to libFuzzer as a finding.
template <typename Load>
int FuzzFileLoader(const char* name, const std::uint8_t* data, std::size_t size, Load load) {
  const std::filesystem::path path = ScratchTree::Get().Write(name, data, size);
  try {
    load(path.string());
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace cogrec::fuzz
