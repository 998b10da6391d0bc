#pragma once
// An EGL display + OpenGL 3.3 core context with no surface (Mesa surfaceless
// platform): rendering goes to framebuffer objects only. PLATFORM-NOTES.md.

#include <EGL/egl.h>

#include <string>

namespace visform::render::detail {

class EglContext {
 public:
  EglContext();  // throws core::Error naming the failing EGL step
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void makeCurrent();  // on the calling thread; throws core::Error
  void release();      // releases it from the calling thread

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace visform::render::detail
