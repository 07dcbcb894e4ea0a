#pragma once

#include <filesystem>
#include <functional>

namespace cogrec {

// What WriteAtomically stages: one file, or a directory of files.
enum class OutputKind { kFile, kDirectory };

// Writes `target` whole or not at all: `write` fills a staging path beside it (an empty directory
// for kDirectory), which then replaces the target by a rename. When `write` throws, the staging
// path is removed and the exception passes on; the target is left as it was.
void WriteAtomically(const std::filesystem::path& target, OutputKind kind,
                     const std::function<void(const std::filesystem::path& staging)>& write);

}  // namespace cogrec
