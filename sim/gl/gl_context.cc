#include "sim/gl/gl_context.h"

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "core/input_error.h"
#include "sim/gl/egl_context.h"
#include "sim/gl/osmesa_context.h"

namespace cogrec::sim {

thread_local GlContext* GlContext::current_ = nullptr;

std::string ToString(GlContextKind kind) {
  return kind == GlContextKind::kOsmesa ? "osmesa" : "egl";
}

std::vector<std::string> GlContextNames() { return {"osmesa", "egl"}; }

GlContextKind ParseGlContextKind(const std::string& name, const std::string& where) {
  if (name == "osmesa") return GlContextKind::kOsmesa;
  if (name == "egl") return GlContextKind::kEgl;
  throw InputError(where + ": unknown GL context '" + name + "' (valid: osmesa, egl)");
}

void GlContext::LoadFunctions(ProcLoader load, const std::string& platform_detail) {
  const int version = gladLoadGLContext(&gl_, load);
  if (version == 0) {
    throw GlContextError(ToString(kind_) + ": could not load OpenGL functions (" +
                         platform_detail + ")");
  }
  const int major = GLAD_VERSION_MAJOR(version);
  const int minor = GLAD_VERSION_MINOR(version);
  const auto* renderer = reinterpret_cast<const char*>(gl_.GetString(GL_RENDERER));
  const auto* gl_version = reinterpret_cast<const char*>(gl_.GetString(GL_VERSION));
  description_ = ToString(kind_) + ": " + (renderer ? renderer : "?") + ", OpenGL " +
                 (gl_version ? gl_version : "?") +
                 (platform_detail.empty() ? "" : " [" + platform_detail + "]");
  if (major < 3 || (major == 3 && minor < 3)) {
    throw GlContextError(ToString(kind_) + ": needs OpenGL 3.3 core, the driver gives " +
                         std::to_string(major) + "." + std::to_string(minor));
  }
}

namespace {

// llvmpipe, Mesa's CPU rasteriser, starts one rasteriser thread per core unless LP_NUM_THREADS
// says otherwise, and reads it when it creates its first screen. A capture keeps two threads busy
// itself (the GL thread, which rasterises when llvmpipe has no threads of its own, and the Kinect
// depth worker), so unless the user chose, llvmpipe gets the cores beyond those two. On the
// project's 2-core machine that is none: its two threads made a full frame 27 % slower
// (15.8 ms against 12.4 ms, docs/benchmarks.md). No effect on a GPU driver.
void ChooseLlvmpipeThreads() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (std::getenv("LP_NUM_THREADS") != nullptr) return;
    const int cores = static_cast<int>(std::thread::hardware_concurrency());
    setenv("LP_NUM_THREADS", std::to_string(std::max(cores - 2, 0)).c_str(), /*overwrite=*/0);
  });
}

}  // namespace

std::unique_ptr<GlContext> MakeGlContext(GlContextKind kind) {
  ChooseLlvmpipeThreads();
  switch (kind) {
    case GlContextKind::kOsmesa:
      return MakeOsmesaContext();
    case GlContextKind::kEgl:
      return MakeEglContext();
  }
  COGREC_CHECK(false, "unhandled GlContextKind");
}

}  // namespace cogrec::sim
