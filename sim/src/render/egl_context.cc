#include "dwa3d/sim/render/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstring>
#include <vector>

namespace dwa3d::sim::render {
namespace {

std::string Hex(EGLint code) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", static_cast<unsigned>(code));
  return buf;
}

[[noreturn]] void Fail(const std::string& step) {
  throw RenderUnavailable("EGL: " + step + " failed (error " + Hex(eglGetError()) + ")");
}

bool HasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

// The first hardware device, when EGL can enumerate devices and has one.
EGLDeviceEXT HardwareDevice(const char* client_extensions) {
  if (!HasExtension(client_extensions, "EGL_EXT_device_enumeration") ||
      !HasExtension(client_extensions, "EGL_EXT_platform_device")) {
    return EGL_NO_DEVICE_EXT;
  }
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto query_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (query_devices == nullptr || query_string == nullptr) return EGL_NO_DEVICE_EXT;
  EGLint count = 0;
  if (!query_devices(0, nullptr, &count) || count <= 0) return EGL_NO_DEVICE_EXT;
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
  if (!query_devices(count, devices.data(), &count)) return EGL_NO_DEVICE_EXT;
  for (EGLint i = 0; i < count; ++i) {
    const char* ext = query_string(devices[static_cast<std::size_t>(i)], EGL_EXTENSIONS);
    if (!HasExtension(ext, "EGL_MESA_device_software")) return devices[static_cast<std::size_t>(i)];
  }
  return EGL_NO_DEVICE_EXT;
}

std::string GlString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace

std::unique_ptr<EglContext> EglContext::Create() {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client == nullptr) Fail("eglQueryString(EGL_EXTENSIONS) (no EGL implementation)");
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) {
    throw RenderUnavailable("EGL: no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)");
  }
  std::unique_ptr<EglContext> c(new EglContext());
  EGLDisplay display = EGL_NO_DISPLAY;
  if (EGLDeviceEXT device = HardwareDevice(client); device != EGL_NO_DEVICE_EXT) {
    display = get_platform_display(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
    c->info_.platform = "device";
  }
  if (display == EGL_NO_DISPLAY) {
    if (!HasExtension(client, "EGL_MESA_platform_surfaceless")) {
      throw RenderUnavailable("EGL: neither a GPU device nor EGL_MESA_platform_surfaceless");
    }
    display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    c->info_.platform = "surfaceless";
  }
  if (display == EGL_NO_DISPLAY) Fail("eglGetPlatformDisplayEXT");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) Fail("eglInitialize");
  c->display_ = display;  // terminated by the destructor from here on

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
  EGLint configs = 0;
  if (!eglChooseConfig(display, attributes, &config, 1, &configs)) Fail("eglChooseConfig");
  if (configs < 1) throw RenderUnavailable("EGL: no RGBA8 / depth 24 / stencil 8 OpenGL config");
  if (!eglBindAPI(EGL_OPENGL_API)) Fail("eglBindAPI(EGL_OPENGL_API)");
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) Fail("eglCreateContext");
  c->context_ = context;
  c->MakeCurrent();
  c->info_.vendor = GlString(GL_VENDOR);
  c->info_.renderer = GlString(GL_RENDERER);
  c->info_.version = GlString(GL_VERSION);
  return c;
}

void EglContext::MakeCurrent() const {
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
    Fail("eglMakeCurrent (surfaceless)");
  }
}

EglContext::~EglContext() {
  if (display_ == nullptr) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_ != nullptr) eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

}  // namespace dwa3d::sim::render
