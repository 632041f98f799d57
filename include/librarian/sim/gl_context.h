#pragma once
/// @file
/// An off-screen OpenGL context that MuJoCo can render into.

#include <memory>
#include <string>
#include <string_view>

namespace librarian::sim {

/// How the off-screen context is made. OSMesa renders on the CPU (llvmpipe) anywhere; EGL
/// uses a GPU driver where one exists (a headless EGL device first, then Mesa's surfaceless
/// platform).
enum class GlBackend { osmesa, egl };

/// Parses "osmesa" or "egl". @throws InputError naming the value and the choices.
GlBackend parse_gl_backend(std::string_view name);
const char* to_string(GlBackend backend);

/// The backend from the environment variable LIBRARIAN_GL when set, else OSMesa.
/// @throws InputError for a value that is neither.
GlBackend default_gl_backend();

/// A current OpenGL context, owned: destroyed (and released) with the object. The library
/// of the chosen backend is loaded at run time, so only one GL loader is ever visible to
/// MuJoCo and a machine without EGL can still render with OSMesa.
class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes this context current on the calling thread.
  virtual void make_current() = 0;
  GlBackend backend() const { return backend_; }
  /// GL_RENDERER, GL_VERSION as the driver reports them.
  const std::string& renderer() const { return renderer_; }
  const std::string& version() const { return version_; }

 protected:
  explicit GlContext(GlBackend backend) : backend_(backend) {}
  void set_strings(std::string renderer, std::string version) {
    renderer_ = std::move(renderer);
    version_ = std::move(version);
  }

 private:
  GlBackend backend_;
  std::string renderer_;
  std::string version_;
};

/// Creates and makes current a context of `backend`, logs GL_RENDERER.
/// @throws RuntimeError with the reason when the backend is missing or fails; never falls
///         back to another backend.
std::unique_ptr<GlContext> make_gl_context(GlBackend backend);

}  // namespace librarian::sim
