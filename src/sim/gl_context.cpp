#include "librarian/sim/gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>
#include <dlfcn.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <vector>

#include "librarian/common/error.h"

namespace librarian::sim {
namespace {

// a dlopen'ed library, closed with its owner
class SharedLibrary {
 public:
  SharedLibrary(const char* name, const char* purpose) {
    // RTLD_GLOBAL: MuJoCo's GL loader finds the get-proc-address function among global
    // symbols. RTLD_NODELETE: MuJoCo keeps the GL function pointers it loaded, so the library
    // must stay mapped after this context is gone, or the next context renders through
    // dangling pointers
    handle_ = dlopen(name, RTLD_NOW | RTLD_GLOBAL | RTLD_NODELETE);
    if (handle_ == nullptr) {
      const char* reason = dlerror();
      throw RuntimeError(std::string(purpose) + ": cannot load " + name + " (" + (reason ? reason : "unknown reason") +
                         ")");
    }
    name_ = name;
  }
  ~SharedLibrary() {
    if (handle_ != nullptr) dlclose(handle_);
  }
  SharedLibrary(const SharedLibrary&) = delete;
  SharedLibrary& operator=(const SharedLibrary&) = delete;

  template <typename Function>
  Function symbol(const char* symbol_name) const {
    void* address = dlsym(handle_, symbol_name);
    if (address == nullptr) throw RuntimeError(name_ + " has no symbol " + symbol_name);
    return reinterpret_cast<Function>(address);
  }

 private:
  void* handle_ = nullptr;
  std::string name_;
};

using GetString = const unsigned char* (*)(unsigned int);
constexpr unsigned int kGlRenderer = 0x1F01;
constexpr unsigned int kGlVersion = 0x1F02;

std::string gl_string(GetString get, unsigned int name) {
  const unsigned char* value = get ? get(name) : nullptr;
  return value ? reinterpret_cast<const char*>(value) : "(unknown)";
}

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() : GlContext(GlBackend::osmesa), library_("libOSMesa.so.8", "OSMesa off-screen rendering") {
    auto create =
        library_.symbol<OSMesaContext (*)(GLenum, GLint, GLint, GLint, OSMesaContext)>("OSMesaCreateContextExt");
    make_current_ = library_.symbol<GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei)>("OSMesaMakeCurrent");
    destroy_ = library_.symbol<void (*)(OSMesaContext)>("OSMesaDestroyContext");
    auto get_proc = library_.symbol<OSMESAproc (*)(const char*)>("OSMesaGetProcAddress");
    context_ = create(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (context_ == nullptr) throw RuntimeError("OSMesa: OSMesaCreateContextExt failed");
    // MuJoCo renders into its own framebuffer object; the window buffer only has to exist
    buffer_.resize(static_cast<size_t>(kSize) * kSize * 4);
    try {
      make_current();
    } catch (...) {
      destroy_(context_);
      throw;
    }
    const auto get_string = reinterpret_cast<GetString>(get_proc("glGetString"));
    set_strings(gl_string(get_string, kGlRenderer), gl_string(get_string, kGlVersion));
  }
  ~OsmesaContext() override {
    if (context_ != nullptr) destroy_(context_);
  }
  void make_current() override {
    if (!make_current_(context_, buffer_.data(), GL_UNSIGNED_BYTE, kSize, kSize)) {
      throw RuntimeError("OSMesa: OSMesaMakeCurrent failed");
    }
  }

 private:
  static constexpr int kSize = 64;
  SharedLibrary library_;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_;
  GLboolean (*make_current_)(OSMesaContext, void*, GLenum, GLsizei, GLsizei) = nullptr;
  void (*destroy_)(OSMesaContext) = nullptr;
};

class EglContext final : public GlContext {
 public:
  EglContext() : GlContext(GlBackend::egl), library_("libEGL.so.1", "EGL off-screen rendering") {
    get_proc_ = library_.symbol<PFNEGLGETPROCADDRESSPROC>("eglGetProcAddress");
    initialize_ = library_.symbol<PFNEGLINITIALIZEPROC>("eglInitialize");
    make_current_ = library_.symbol<PFNEGLMAKECURRENTPROC>("eglMakeCurrent");
    destroy_ = library_.symbol<PFNEGLDESTROYCONTEXTPROC>("eglDestroyContext");
    get_error_ = library_.symbol<PFNEGLGETERRORPROC>("eglGetError");
    display_ = open_display();
    try {
      create_context();
      make_current();
    } catch (...) {
      release();
      throw;
    }
    const auto get_string = reinterpret_cast<GetString>(get_proc_("glGetString"));
    set_strings(gl_string(get_string, kGlRenderer), gl_string(get_string, kGlVersion));
  }
  ~EglContext() override { release(); }
  void make_current() override {
    if (!make_current_(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      throw RuntimeError("EGL: eglMakeCurrent failed (error 0x" + hex(get_error_()) + ")");
    }
  }

 private:
  // the display is shared by every context on the device (EGL hands out one per device), so
  // it is never terminated here: that would pull it from under the other contexts
  void release() {
    make_current_(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) destroy_(display_, context_);
    context_ = EGL_NO_CONTEXT;
  }

  static std::string hex(EGLint value) {
    char text[16];
    std::snprintf(text, sizeof text, "%x", static_cast<unsigned>(value));
    return text;
  }

  bool try_initialize(EGLDisplay display) const {
    EGLint major = 0, minor = 0;
    return display != EGL_NO_DISPLAY && initialize_(display, &major, &minor) == EGL_TRUE;
  }

  // a GPU device first (headless servers have no window system), then Mesa's surfaceless
  EGLDisplay open_display() const {
    const auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(get_proc_("eglGetPlatformDisplayEXT"));
    const auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(get_proc_("eglQueryDevicesEXT"));
    if (get_platform_display != nullptr && query_devices != nullptr) {
      EGLDeviceEXT devices[16];
      EGLint count = 0;
      if (query_devices(16, devices, &count) == EGL_TRUE) {
        for (EGLint i = 0; i < count; ++i) {
          EGLDisplay display = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
          if (try_initialize(display)) return display;
        }
      }
    }
    if (get_platform_display != nullptr) {
      EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (try_initialize(display)) return display;
    }
    throw RuntimeError(
        "EGL: no display could be initialised (no GPU device and no surfaceless "
        "platform; last error 0x" +
        hex(get_error_()) + "); use --gl osmesa");
  }

  void create_context() {
    const auto choose_config = library_.symbol<PFNEGLCHOOSECONFIGPROC>("eglChooseConfig");
    const auto bind_api = library_.symbol<PFNEGLBINDAPIPROC>("eglBindAPI");
    const auto create = library_.symbol<PFNEGLCREATECONTEXTPROC>("eglCreateContext");
    const EGLint attributes[] = {EGL_RED_SIZE,
                                 8,
                                 EGL_GREEN_SIZE,
                                 8,
                                 EGL_BLUE_SIZE,
                                 8,
                                 EGL_ALPHA_SIZE,
                                 8,
                                 EGL_DEPTH_SIZE,
                                 24,
                                 EGL_STENCIL_SIZE,
                                 8,
                                 EGL_COLOR_BUFFER_TYPE,
                                 EGL_RGB_BUFFER,
                                 EGL_SURFACE_TYPE,
                                 EGL_PBUFFER_BIT,
                                 EGL_RENDERABLE_TYPE,
                                 EGL_OPENGL_BIT,
                                 EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (choose_config(display_, attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
      throw RuntimeError("EGL: no RGBA8 config with depth and stencil for desktop OpenGL");
    }
    if (bind_api(EGL_OPENGL_API) != EGL_TRUE) throw RuntimeError("EGL: desktop OpenGL is not available");
    context_ = create(display_, config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT) {
      throw RuntimeError("EGL: eglCreateContext failed (error 0x" + hex(get_error_()) + ")");
    }
  }

  SharedLibrary library_;
  PFNEGLGETPROCADDRESSPROC get_proc_ = nullptr;
  PFNEGLINITIALIZEPROC initialize_ = nullptr;
  PFNEGLMAKECURRENTPROC make_current_ = nullptr;
  PFNEGLDESTROYCONTEXTPROC destroy_ = nullptr;
  PFNEGLGETERRORPROC get_error_ = nullptr;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

GlBackend parse_gl_backend(std::string_view name) {
  if (name == "osmesa") return GlBackend::osmesa;
  if (name == "egl") return GlBackend::egl;
  throw InputError("unknown GL backend '" + std::string(name) + "' (choose osmesa or egl)");
}

const char* to_string(GlBackend backend) { return backend == GlBackend::egl ? "egl" : "osmesa"; }

GlBackend default_gl_backend() {
  const char* value = std::getenv("LIBRARIAN_GL");
  if (value == nullptr || *value == '\0') return GlBackend::osmesa;
  try {
    return parse_gl_backend(value);
  } catch (const InputError& e) {
    throw InputError(std::string("environment variable LIBRARIAN_GL: ") + e.what());
  }
}

std::unique_ptr<GlContext> make_gl_context(GlBackend backend) {
  std::unique_ptr<GlContext> context;
  if (backend == GlBackend::egl) {
    context = std::make_unique<EglContext>();
  } else {
    context = std::make_unique<OsmesaContext>();
  }
  spdlog::info("GL context: {} | GL_RENDERER {} | GL_VERSION {}", to_string(backend), context->renderer(),
               context->version());
  if (backend == GlBackend::egl && context->renderer().find("llvmpipe") != std::string::npos) {
    spdlog::warn("EGL landed on llvmpipe (software rendering), not a GPU");
  }
  return context;
}

}  // namespace librarian::sim
