#include "core/input_error.h"

#include <cstdio>
#include <cstdlib>

namespace cogrec {

void AbortInvariant(const char* file, int line, const std::string& message) {
  std::fprintf(stderr, "cogrec: internal error at %s:%d: %s\n", file, line, message.c_str());
  std::abort();
}

}  // namespace cogrec
