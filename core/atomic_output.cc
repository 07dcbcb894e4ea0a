#include "core/atomic_output.h"

#include <unistd.h>

#include <string>

namespace cogrec {

namespace fs = std::filesystem;

void WriteAtomically(const fs::path& target, OutputKind kind,
                     const std::function<void(const fs::path& staging)>& write) {
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  fs::create_directories(parent);
  // ".NAME.partial-PID", built by appending (GCC 12 warns falsely on "." + string).
  std::string name(".");
  name += target.filename().string();
  name += ".partial-";
  name += std::to_string(::getpid());
  const fs::path staging = parent / name;
  fs::remove_all(staging);
  if (kind == OutputKind::kDirectory) fs::create_directories(staging);
  try {
    write(staging);
    // A file is replaced by the rename itself; a directory must be gone first.
    if (kind == OutputKind::kDirectory && fs::exists(target)) fs::remove_all(target);
    fs::rename(staging, target);
  } catch (...) {
    fs::remove_all(staging);
    throw;
  }
}

}  // namespace cogrec
