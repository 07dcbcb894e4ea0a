#include "core/atomic_output.h"

#include <unistd.h>

#include <string>

#include "core/input_error.h"

namespace cogrec {

namespace fs = std::filesystem;

namespace {

// The first existing path on the way to `folder` that is not a directory, if any.
std::string Blocker(const fs::path& folder) {
  fs::path at;
  for (const fs::path& part : folder) {
    at /= part;
    std::error_code error;
    if (fs::exists(at, error) && !fs::is_directory(at, error)) return at.string();
  }
  return "";
}

[[noreturn]] void CannotWrite(const fs::path& target, const std::string& why) {
  throw InputError(target.string() + ": cannot write the output there (" + why +
                   "); choose another output path");
}

}  // namespace

void WriteAtomically(const fs::path& target, OutputKind kind,
                     const std::function<void(const fs::path& staging)>& write) {
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code error;
  fs::create_directories(parent, error);
  if (error) {
    const std::string blocker = Blocker(parent);
    CannotWrite(target, blocker.empty() ? error.message() : blocker + " is a file, not a folder");
  }
  // ".NAME.partial-PID", built by appending (GCC 12 warns falsely on "." + string).
  std::string name(".");
  name += target.filename().string();
  name += ".partial-";
  name += std::to_string(::getpid());
  const fs::path staging = parent / name;
  fs::remove_all(staging, error);
  if (kind == OutputKind::kDirectory && !fs::create_directories(staging, error)) {
    CannotWrite(target, error ? error.message() : "cannot create " + staging.string());
  }
  if (::access(parent.c_str(), W_OK) != 0) CannotWrite(target, parent.string() + " is not writable");
  try {
    write(staging);
    // A file is replaced by the rename itself; a directory must be gone first.
    if (kind == OutputKind::kDirectory && fs::exists(target)) fs::remove_all(target);
    fs::rename(staging, target, error);
    if (error) CannotWrite(target, error.message());
  } catch (...) {
    fs::remove_all(staging, error);
    throw;
  }
}

}  // namespace cogrec
