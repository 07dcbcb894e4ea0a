#include "sim/gl/osmesa_context.h"

#include <vector>

// osmesa.h includes GL/gl.h; glad's header (included first, above) defines its include guard, so
// no direct gl* symbol is ever declared here and every GL call goes through the glad table.
#include <GL/osmesa.h>

#include "core/input_error.h"

namespace cogrec::sim {
namespace {

GLADapiproc LoadOsmesaProc(const char* name) {
  return reinterpret_cast<GLADapiproc>(OSMesaGetProcAddress(name));
}

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() : GlContext(GlContextKind::kOsmesa) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (context_ == nullptr) {
      throw GlContextError(
          "osmesa: OSMesaCreateContextAttribs refused a 3.3 core context (is libosmesa6 "
          "installed and built with gallium llvmpipe?)");
    }
    DoMakeCurrent();
    MarkCurrent();
    LoadFunctions(&LoadOsmesaProc, "");
  }

  ~OsmesaContext() override {
    ForgetCurrent();
    OSMesaDestroyContext(context_);
  }

 protected:
  void DoMakeCurrent() override {
    // The renderer draws into its own framebuffer object; this buffer only satisfies OSMesa.
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kSize, kSize) ||
        OSMesaGetCurrentContext() != context_) {
      throw GlContextError("osmesa: OSMesaMakeCurrent failed");
    }
  }

 private:
  static constexpr int kSize = 4;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_ = std::vector<unsigned char>(kSize * kSize * 4);
};

}  // namespace

std::unique_ptr<GlContext> MakeOsmesaContext() { return std::make_unique<OsmesaContext>(); }

}  // namespace cogrec::sim
