#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/atomic_output.h"
#include "core/input_error.h"

namespace cogrec::app {

// The --json report file of a subcommand: its folder is checked before any work is done, and the
// file is written whole or not at all.
inline void CheckJsonFolder(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(parent)) {
    throw InputError(path + ": --json: folder " + parent.string() + " does not exist");
  }
}

inline void WriteJsonFile(const std::string& path, const nlohmann::json& root) {
  WriteAtomically(path, OutputKind::kFile, [&](const std::filesystem::path& staging) {
    std::ofstream out(staging);
    out << root.dump(1) << '\n';
    if (!out) throw InputError(path + ": --json: cannot be written");
  });
}

}  // namespace cogrec::app
