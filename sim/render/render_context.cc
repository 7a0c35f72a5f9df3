#include "sim/render/render_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <cstdio>
#include <mutex>
#include <optional>
#include <string>

#include "config/check.h"
#include "config/param.h"
#include "sim/scenario/errors.h"

namespace quadloop::sim {
namespace {

using GetStringFn = const GLubyte* (*)(GLenum);

// GL_RENDERER and GL_VERSION of the current context, through the back end's glGetString (left
// empty if the back end has none).
void QueryGlStrings(void* get_string_proc, std::string* renderer, std::string* version) {
  auto get_string = reinterpret_cast<GetStringFn>(get_string_proc);
  if (get_string == nullptr) return;
  const GLubyte* r = get_string(GL_RENDERER);
  const GLubyte* v = get_string(GL_VERSION);
  *renderer = r != nullptr ? reinterpret_cast<const char*>(r) : "";
  *version = v != nullptr ? reinterpret_cast<const char*>(v) : "";
}

// A shared library opened once per process and never closed: Mesa does not support dlclose, and
// MuJoCo keeps the GL function pointers it resolved from it. RTLD_GLOBAL so that MuJoCo's loader
// finds eglGetProcAddress / OSMesaGetProcAddress in the process.
class Library {
 public:
  // Tries `names` in order; empty error() on success.
  explicit Library(const std::vector<const char*>& names) {
    for (const char* name : names) {
      handle_ = ::dlopen(name, RTLD_NOW | RTLD_GLOBAL);
      if (handle_ != nullptr) {
        name_ = name;
        return;
      }
      const char* e = ::dlerror();
      if (!error_.empty()) error_ += "; ";
      error_ += e != nullptr ? e : name;
    }
  }
  bool ok() const { return handle_ != nullptr; }
  const std::string& error() const { return error_; }

  template <typename Fn>
  bool Get(const char* symbol, Fn* fn) {
    *fn = reinterpret_cast<Fn>(::dlsym(handle_, symbol));
    if (*fn == nullptr) {
      error_ = name_ + ": no symbol " + symbol;
      return false;
    }
    return true;
  }

 private:
  void* handle_ = nullptr;
  std::string name_;
  std::string error_;
};

// ---------------------------------------------------------------------------------------------
// OSMesa

struct OsmesaApi {
  decltype(&OSMesaCreateContextAttribs) create_attribs = nullptr;
  decltype(&OSMesaDestroyContext) destroy = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaGetCurrentContext) get_current = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc = nullptr;
  std::string error;  // empty when loaded
};

const OsmesaApi& Osmesa() {
  // Loaded once per process (thread-safe static): the library stays loaded, see Library.
  static const OsmesaApi api = [] {
    OsmesaApi a;
    static Library lib({"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"});
    if (!lib.ok()) {
      a.error = "cannot load libOSMesa (install libosmesa6): " + lib.error();
      return a;
    }
    if (!lib.Get("OSMesaCreateContextAttribs", &a.create_attribs) ||
        !lib.Get("OSMesaDestroyContext", &a.destroy) ||
        !lib.Get("OSMesaMakeCurrent", &a.make_current) ||
        !lib.Get("OSMesaGetCurrentContext", &a.get_current) ||
        !lib.Get("OSMesaGetProcAddress", &a.get_proc)) {
      a.error = lib.error();
    }
    return a;
  }();
  return api;
}

// Destroys an OSMesa context (the holder of OsmesaContext: a throw from its constructor after
// creation frees it too).
struct OsmesaDestroy {
  void operator()(osmesa_context* context) const { Osmesa().destroy(context); }
};

class OsmesaContext final : public RenderContext {
 public:
  OsmesaContext() {
    const OsmesaApi& api = Osmesa();
    if (!api.error.empty()) throw UserError("render backend osmesa: " + api.error);
    // MuJoCo 2.2.2 draws with the compatibility profile; it renders into its own framebuffer
    // object (mjFB_OFFSCREEN), so the context's own buffer only needs to exist.
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           8,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           1,
                           0};
    context_.reset(api.create_attribs(attribs, nullptr));
    if (context_ == nullptr)
      throw UserError("render backend osmesa: OSMesaCreateContextAttribs failed");
    buffer_.assign(kBufferSide * kBufferSide * 4, 0);
    MakeCurrent();
    backend_ = RenderBackend::kOsmesa;
    QueryGlStrings(reinterpret_cast<void*>(api.get_proc("glGetString")), &gl_renderer_,
                   &gl_version_);
  }
  void* GetProcAddress(const char* name) const override {
    return reinterpret_cast<void*>(Osmesa().get_proc(name));
  }

  void MakeCurrent() override {
    const OsmesaApi& api = Osmesa();
    if (api.get_current() == context_.get()) return;
    if (!api.make_current(context_.get(), buffer_.data(), GL_UNSIGNED_BYTE, kBufferSide,
                          kBufferSide)) {
      throw UserError("render backend osmesa: OSMesaMakeCurrent failed");
    }
  }

 private:
  static constexpr int kBufferSide = 16;
  std::unique_ptr<osmesa_context, OsmesaDestroy> context_;
  std::vector<unsigned char> buffer_;
};

// ---------------------------------------------------------------------------------------------
// EGL

struct EglApi {
  decltype(&eglGetProcAddress) get_proc = nullptr;
  decltype(&eglQueryString) query_string = nullptr;
  decltype(&eglInitialize) initialize = nullptr;
  decltype(&eglTerminate) terminate = nullptr;
  decltype(&eglChooseConfig) choose_config = nullptr;
  decltype(&eglBindAPI) bind_api = nullptr;
  decltype(&eglCreateContext) create_context = nullptr;
  decltype(&eglDestroyContext) destroy_context = nullptr;
  decltype(&eglMakeCurrent) make_current = nullptr;
  decltype(&eglGetCurrentContext) get_current = nullptr;
  decltype(&eglGetError) get_error = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display = nullptr;
  std::string error;  // empty when loaded
};

const EglApi& Egl() {
  static const EglApi api = [] {
    EglApi a;
    static Library lib({"libEGL.so.1", "libEGL.so"});
    if (!lib.ok()) {
      a.error = "cannot load libEGL (install libegl1 and libegl-mesa0): " + lib.error();
      return a;
    }
    if (!lib.Get("eglGetProcAddress", &a.get_proc) || !lib.Get("eglQueryString", &a.query_string) ||
        !lib.Get("eglInitialize", &a.initialize) || !lib.Get("eglTerminate", &a.terminate) ||
        !lib.Get("eglChooseConfig", &a.choose_config) || !lib.Get("eglBindAPI", &a.bind_api) ||
        !lib.Get("eglCreateContext", &a.create_context) ||
        !lib.Get("eglDestroyContext", &a.destroy_context) ||
        !lib.Get("eglMakeCurrent", &a.make_current) ||
        !lib.Get("eglGetCurrentContext", &a.get_current) || !lib.Get("eglGetError", &a.get_error)) {
      a.error = lib.error();
      return a;
    }
    const char* client = a.query_string(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    const std::string extensions = client != nullptr ? client : "";
    if (extensions.find("EGL_MESA_platform_surfaceless") == std::string::npos) {
      a.error = "EGL has no EGL_MESA_platform_surfaceless (client extensions: " + extensions + ")";
      return a;
    }
    a.get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(a.get_proc("eglGetPlatformDisplayEXT"));
    if (a.get_platform_display == nullptr) a.error = "EGL has no eglGetPlatformDisplayEXT";
    return a;
  }();
  return api;
}

std::string EglErrorText(const EglApi& api) {
  char hex[16];
  std::snprintf(hex, sizeof(hex), "0x%04x", static_cast<unsigned>(api.get_error()));
  return std::string("EGL error ") + hex;
}

// The EGL context of an EglContext, made not current and destroyed when it goes, a throw from
// the EglContext constructor included. The surfaceless display is shared by the process (one per
// platform): eglTerminate would invalidate other contexts on it, so it is left initialised.
struct EglHandle {
  EglHandle() = default;
  ~EglHandle() {
    if (context == EGL_NO_CONTEXT) return;
    const EglApi& api = Egl();
    if (api.get_current() == context) {
      api.make_current(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    api.destroy_context(display, context);
  }
  EglHandle(const EglHandle&) = delete;
  EglHandle& operator=(const EglHandle&) = delete;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

class EglContext final : public RenderContext {
 public:
  EglContext() {
    const EglApi& api = Egl();
    if (!api.error.empty()) throw UserError("render backend egl: " + api.error);
    egl_.display =
        api.get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (egl_.display == EGL_NO_DISPLAY) Fail("no surfaceless display");
    EGLint major = 0, minor = 0;
    if (!api.initialize(egl_.display, &major, &minor)) Fail("eglInitialize failed");
    // MuJoCo renders into its own framebuffer object: no surface, only a desktop-GL context.
    // Surfaceless displays offer pbuffer configs only (no window configs, EGL's default).
    const EGLint config_attribs[] = {EGL_RED_SIZE,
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
                                     EGL_SURFACE_TYPE,
                                     EGL_PBUFFER_BIT,
                                     EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!api.choose_config(egl_.display, config_attribs, &config, 1, &count) || count < 1) {
      Fail("no RGBA8 + depth24/stencil8 desktop-GL config");
    }
    if (!api.bind_api(EGL_OPENGL_API)) Fail("eglBindAPI(EGL_OPENGL_API) failed");
    egl_.context = api.create_context(egl_.display, config, EGL_NO_CONTEXT, nullptr);
    if (egl_.context == EGL_NO_CONTEXT) Fail("eglCreateContext failed");
    MakeCurrent();
    backend_ = RenderBackend::kEgl;
    QueryGlStrings(reinterpret_cast<void*>(api.get_proc("glGetString")), &gl_renderer_,
                   &gl_version_);
  }

  void* GetProcAddress(const char* name) const override {
    return reinterpret_cast<void*>(Egl().get_proc(name));
  }

  void MakeCurrent() override {
    const EglApi& api = Egl();
    if (api.get_current() == egl_.context) return;
    if (!api.make_current(egl_.display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl_.context)) {
      throw UserError("render backend egl: eglMakeCurrent failed: " + EglErrorText(api));
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& what) {
    throw UserError("render backend egl: " + what + ": " + EglErrorText(Egl()));
  }

  EglHandle egl_;
};

// The back end this process renders with: MuJoCo binds GL entry points on first use.
std::mutex g_backend_mutex;
std::optional<RenderBackend> g_process_backend;

std::string Name(RenderBackend backend) { return config::ToString(backend); }

// A context of one real back end (osmesa or egl).
std::unique_ptr<RenderContext> CreateNamed(RenderBackend backend) {
  switch (backend) {
    case RenderBackend::kOsmesa:
      return std::make_unique<OsmesaContext>();
    case RenderBackend::kEgl:
      return std::make_unique<EglContext>();
    case RenderBackend::kAuto:
      break;
  }
  QUADLOOP_CHECK(false, "CreateNamed needs osmesa or egl");
  return nullptr;
}

// auto: the back end this process already renders with, else egl, else osmesa.
std::unique_ptr<RenderContext> CreateAuto() {
  if (g_process_backend) return CreateNamed(*g_process_backend);
  try {
    return CreateNamed(RenderBackend::kEgl);
  } catch (const UserError& egl_error) {
    try {
      return CreateNamed(RenderBackend::kOsmesa);
    } catch (const UserError& osmesa_error) {
      throw UserError("render backend auto: no back end works: " + std::string(egl_error.what()) +
                      "; " + osmesa_error.what());
    }
  }
}

}  // namespace

std::unique_ptr<RenderContext> CreateRenderContext(RenderBackend backend) {
  QUADLOOP_CHECK(config::NameOf(backend) != nullptr,
                 "a RenderBackend outside its names (validate the RenderConfig first)");
  std::lock_guard<std::mutex> lock(g_backend_mutex);
  std::unique_ptr<RenderContext> context;
  if (backend == RenderBackend::kAuto) {
    context = CreateAuto();
  } else {
    if (g_process_backend && *g_process_backend != backend) {
      throw UserError("render backend " + Name(backend) + ": this process already renders with " +
                      Name(*g_process_backend) +
                      " (MuJoCo binds OpenGL once per process; use one back end per process)");
    }
    context = CreateNamed(backend);
  }
  g_process_backend = context->backend();
  return context;
}

std::string ProbeRenderBackend(RenderBackend backend) {
  QUADLOOP_CHECK(backend == RenderBackend::kOsmesa || backend == RenderBackend::kEgl,
                 "ProbeRenderBackend needs osmesa or egl");
  try {
    std::lock_guard<std::mutex> lock(g_backend_mutex);
    if (g_process_backend && *g_process_backend != backend) {
      return "this process already renders with " + Name(*g_process_backend);
    }
    CreateNamed(backend);
    return "";
  } catch (const UserError& e) {
    return e.what();
  }
}

}  // namespace quadloop::sim
