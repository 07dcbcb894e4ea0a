#pragma once

#include <stdexcept>
#include <string>

namespace cogrec {

// Bad user input (a YAML file, a URDF, a mesh, a frame, a CLI flag). The message is one line that
// names the file, the key or field, and the rule broken; the CLI prints it and exits non-zero.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// Aborts with a message when an internal invariant is broken (a bug, never bad input).
[[noreturn]] void AbortInvariant(const char* file, int line, const std::string& message);

}  // namespace cogrec

#define COGREC_CHECK(condition, message)                                   \
  do {                                                                     \
    if (!(condition)) ::cogrec::AbortInvariant(__FILE__, __LINE__, message); \
  } while (false)
