#pragma once

#include <memory>

#include "sim/gl/gl_context.h"

namespace cogrec::sim {

// An OSMesa (Mesa's software rasteriser, llvmpipe) core-profile context.
std::unique_ptr<GlContext> MakeOsmesaContext();

}  // namespace cogrec::sim
