// EglContext: an OpenGL context with no display and no window, for offscreen rendering on CI
// machines and servers. On a machine with a GPU it uses the EGL device platform
// (EGL_EXT_platform_device, the first device that is not Mesa's software device); otherwise
// Mesa's surfaceless platform (EGL_MESA_platform_surfaceless, llvmpipe on CPU-only machines).
//
// Ownership: the context owns its EGLDisplay and EGLContext (released by the destructor) and is
// current on the thread that created it. Not thread-safe: one thread renders with it.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace dwa3d::sim::render {

// EGL or an OpenGL context could not be had; what() says which step failed and why.
class RenderUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where the frames come from (recorded with every image).
struct GlInfo {
  std::string platform;  // "device" or "surfaceless"
  std::string vendor;    // GL_VENDOR
  std::string renderer;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version;   // GL_VERSION
};

class EglContext {
 public:
  // Initializes EGL, creates a desktop OpenGL (compatibility profile) context and makes it
  // current. Throws RenderUnavailable.
  static std::unique_ptr<EglContext> Create();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  ~EglContext();

  const GlInfo& info() const { return info_; }
  void MakeCurrent() const;  // throws RenderUnavailable

 private:
  EglContext() = default;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  GlInfo info_;
};

}  // namespace dwa3d::sim::render
