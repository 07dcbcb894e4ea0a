#pragma once

#include <memory>

#include "sim/gl/gl_context.h"

namespace cogrec::sim {

// A headless EGL context: an NVIDIA EGL device where one exists, else Mesa's surfaceless platform.
std::unique_ptr<GlContext> MakeEglContext();

}  // namespace cogrec::sim
