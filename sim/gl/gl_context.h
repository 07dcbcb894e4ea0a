#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glad/gl.h>

namespace cogrec::sim {

// Which offscreen OpenGL context the renderer runs on.
enum class GlContextKind { kOsmesa, kEgl };

// "osmesa" or "egl".
std::string ToString(GlContextKind kind);
// Parses a context name; throws InputError "unknown GL context 'x' (valid: osmesa, egl)" where
// `where` says which flag or key held it.
GlContextKind ParseGlContextKind(const std::string& name, const std::string& where);
std::vector<std::string> GlContextNames();

// An offscreen OpenGL 3.3 core context. Every GL entry point is loaded through the context's own
// GetProcAddress into gl(), so OSMesa and EGL contexts can live in one process.
class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Binds the context to the calling thread (a no-op when it already is); throws
  // GlContextError when the platform refuses.
  void MakeCurrent() {
    if (current_ == this) return;
    DoMakeCurrent();
    current_ = this;
  }
  // The GL function table of this context; valid while it is current.
  const GladGLContext& gl() const { return gl_; }
  GlContextKind kind() const { return kind_; }
  // "osmesa: llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6".
  const std::string& description() const { return description_; }

 protected:
  explicit GlContext(GlContextKind kind) : kind_(kind) {}
  // Backends call this from their destructor, and after binding the context themselves.
  void ForgetCurrent() {
    if (current_ == this) current_ = nullptr;
  }
  void MarkCurrent() { current_ = this; }
  virtual void DoMakeCurrent() = 0;
  // Loads the GL table through `load` and checks the version; throws GlContextError.
  using ProcLoader = GLADapiproc (*)(const char* name);
  void LoadFunctions(ProcLoader load, const std::string& platform_detail);

 private:
  static thread_local GlContext* current_;
  GladGLContext gl_{};
  GlContextKind kind_;
  std::string description_;
};

// A context backend that cannot start on this machine (no driver, no device, old GL).
class GlContextError : public std::runtime_error {
 public:
  explicit GlContextError(const std::string& message) : std::runtime_error(message) {}
};

// Creates and makes current a context of `kind`. EGL prefers an NVIDIA device (EGL device
// platform) and otherwise uses Mesa's surfaceless platform; COGREC_EGL_DEVICE=<index> forces a
// device. Throws GlContextError saying which backend failed and why. Unless LP_NUM_THREADS is
// set, sets it for Mesa's llvmpipe to the cores beyond two (see gl_context.cc).
std::unique_ptr<GlContext> MakeGlContext(GlContextKind kind);

}  // namespace cogrec::sim
