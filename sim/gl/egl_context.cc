#include "sim/gl/egl_context.h"

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#if COGREC_SANITIZE
#include <dlfcn.h>
#include <link.h>
#endif

namespace cogrec::sim {
namespace {

std::string EglErrorName(EGLint error) {
  switch (error) {
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: return "EGL error " + std::to_string(error);
  }
}

#if COGREC_SANITIZE
// Built with the sanitizers (cmake/CogrecSanitize.cmake): keeps the GL drivers that EGL loaded
// (Mesa's dri/*_dri.so) loaded until exit. eglTerminate unloads them, and LeakSanitizer can then
// name neither the library nor the function of what they leave behind, so that its suppressions
// (scripts/sanitizer/lsan.supp) cannot tell the driver's allocations from ours.
void KeepGlDriversLoaded() {
  std::vector<std::string> drivers;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* out) {
        if (std::strstr(info->dlpi_name, "/dri/") != nullptr) {
          static_cast<std::vector<std::string>*>(out)->push_back(info->dlpi_name);
        }
        return 0;
      },
      &drivers);
  for (const std::string& driver : drivers) {
    dlopen(driver.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
  }
}
#endif

[[noreturn]] void Fail(const std::string& what) {
  throw GlContextError("egl: " + what + " (" + EglErrorName(eglGetError()) + ")");
}

bool HasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t length = std::strlen(name);
  for (const char* p = std::strstr(list, name); p != nullptr; p = std::strstr(p + 1, name)) {
    if ((p == list || p[-1] == ' ') && (p[length] == ' ' || p[length] == '\0')) return true;
  }
  return false;
}

GLADapiproc LoadEglProc(const char* name) {
  return reinterpret_cast<GLADapiproc>(eglGetProcAddress(name));
}

// Picks an EGL display: the device named by COGREC_EGL_DEVICE, else the first NVIDIA device
// (EGL_NV_device_cuda), else Mesa's surfaceless platform. `detail` says which was taken.
EGLDisplay ChooseDisplay(std::string* detail) {
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) Fail("eglGetPlatformDisplayEXT is not available");

  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (HasExtension(client_extensions, "EGL_EXT_platform_device") && query_devices != nullptr &&
      query_device_string != nullptr) {
    EGLint count = 0;
    std::vector<EGLDeviceEXT> devices(16);
    if (query_devices(static_cast<EGLint>(devices.size()), devices.data(), &count)) {
      devices.resize(count);
      int chosen = -1;
      if (const char* forced = std::getenv("COGREC_EGL_DEVICE")) {
        chosen = std::atoi(forced);
        if (chosen < 0 || chosen >= count) {
          throw GlContextError("egl: COGREC_EGL_DEVICE=" + std::string(forced) + " but only " +
                               std::to_string(count) + " EGL devices exist");
        }
      } else {
        for (int i = 0; i < count; ++i) {
          if (HasExtension(query_device_string(devices[i], EGL_EXTENSIONS),
                           "EGL_NV_device_cuda")) {
            chosen = i;
            break;
          }
        }
      }
      if (chosen >= 0) {
        EGLDisplay display =
            get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[chosen], nullptr);
        if (display != EGL_NO_DISPLAY) {
          *detail = "EGL device " + std::to_string(chosen) + " of " + std::to_string(count);
          return display;
        }
      }
    }
  }
  if (!HasExtension(client_extensions, "EGL_MESA_platform_surfaceless")) {
    throw GlContextError(
        "egl: no NVIDIA EGL device and no EGL_MESA_platform_surfaceless (install libegl-mesa0 "
        "and libgl1-mesa-dri, or use --context osmesa)");
  }
  *detail = "Mesa surfaceless platform";
  return get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
}

class EglContext final : public GlContext {
 public:
  EglContext() : GlContext(GlContextKind::kEgl) {
    std::string detail;
    display_ = ChooseDisplay(&detail);
    if (display_ == EGL_NO_DISPLAY) Fail("no display");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) Fail("eglInitialize failed on " + detail);
    if (!eglBindAPI(EGL_OPENGL_API)) Fail("eglBindAPI(EGL_OPENGL_API) failed");

    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT,   EGL_NONE};
    EGLConfig config = nullptr;
    EGLint config_count = 0;
    if (!eglChooseConfig(display_, config_attribs, &config, 1, &config_count) ||
        config_count == 0) {
      Fail("no EGL config with OpenGL and pbuffer support on " + detail);
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                      3,
                                      EGL_CONTEXT_MINOR_VERSION,
                                      3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
    if (context_ == EGL_NO_CONTEXT) Fail("eglCreateContext(3.3 core) failed on " + detail);
    // The renderer draws into its own framebuffer object; a tiny pbuffer serves where the
    // display cannot bind a context without a surface.
    if (!HasExtension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
      const EGLint pbuffer_attribs[] = {EGL_WIDTH, 4, EGL_HEIGHT, 4, EGL_NONE};
      surface_ = eglCreatePbufferSurface(display_, config, pbuffer_attribs);
      if (surface_ == EGL_NO_SURFACE) Fail("eglCreatePbufferSurface failed on " + detail);
    }
    DoMakeCurrent();
    MarkCurrent();
    LoadFunctions(&LoadEglProc, detail);
#if COGREC_SANITIZE
    KeepGlDriversLoaded();
#endif
  }

  ~EglContext() override {
    ForgetCurrent();
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }

 protected:
  void DoMakeCurrent() override {
    if (!eglMakeCurrent(display_, surface_, surface_, context_) ||
        eglGetCurrentContext() != context_) {
      Fail("eglMakeCurrent failed");
    }
  }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;
};

}  // namespace

std::unique_ptr<GlContext> MakeEglContext() { return std::make_unique<EglContext>(); }

}  // namespace cogrec::sim
