#pragma once
// RenderContext: an off-screen OpenGL context (RAII) for MuJoCo's renderer, no window, no GPU
// needed. Two back ends, chosen at run time (RenderBackend, sim/scenario/render_config.h):
//   osmesa  Mesa's off-screen library (libOSMesa.so.8), software rasteriser
//   egl     EGL on Mesa's surfaceless platform (EGL_MESA_platform_surfaceless), no display
//   auto    egl if it works here, else osmesa
// Both libraries are opened with dlopen when a context is first created, not linked: MuJoCo 2.2.2
// finds its GL entry points through whichever eglGetProcAddress / OSMesaGetProcAddress /
// glXGetProcAddressARB is loaded in the process, so loading only the chosen back end keeps that
// choice unambiguous (and a machine without one of them still runs with the other).
//
// MuJoCo resolves GL entry points once per process (first mjr_makeContext): use ONE back end per
// process. Creating a context of the other back end afterwards throws UserError.
// A context is current on the thread that created it; render from that thread only.
#include <memory>
#include <string>

#include "sim/scenario/render_config.h"

namespace quadloop::sim {

class RenderContext {
 public:
  virtual ~RenderContext() = default;
  RenderContext(const RenderContext&) = delete;
  RenderContext& operator=(const RenderContext&) = delete;

  /// kOsmesa or kEgl (never kAuto).
  RenderBackend backend() const { return backend_; }
  /// GL_RENDERER and GL_VERSION of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& gl_renderer() const { return gl_renderer_; }
  const std::string& gl_version() const { return gl_version_; }

  /// Makes this context current on the calling thread (cheap if it already is).
  virtual void MakeCurrent() = 0;
  /// An OpenGL function of this back end by name (eglGetProcAddress / OSMesaGetProcAddress),
  /// nullptr if unknown. For the few GL calls MuJoCo's API does not offer.
  virtual void* GetProcAddress(const char* name) const = 0;

 protected:
  RenderContext() = default;
  RenderBackend backend_ = RenderBackend::kAuto;
  std::string gl_renderer_;
  std::string gl_version_;
};

/// Creates a context of `backend` and makes it current. Throws UserError naming the back end and
/// the reason when the library is missing, context creation fails (kAuto: when neither works,
/// with both reasons) or this process already renders with the other back end. A value outside
/// RenderBackend's names is a programmer error (QUADLOOP_CHECK).
std::unique_ptr<RenderContext> CreateRenderContext(RenderBackend backend);

/// Empty if `backend` (kOsmesa or kEgl) can create a context in this process, else the reason.
/// Creates and destroys a probe context.
std::string ProbeRenderBackend(RenderBackend backend);

}  // namespace quadloop::sim
