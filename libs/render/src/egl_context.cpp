#include "egl_context.hpp"

#include <EGL/eglext.h>

#include <sstream>

#include "visform/core/error.hpp"

namespace visform::render::detail {

namespace {

[[noreturn]] void fail(const std::string& step) {
  std::ostringstream os;
  os << "renderer: cannot initialise EGL/OpenGL: " << step << " failed (EGL error 0x" << std::hex
     << eglGetError() << "); the renderer needs Mesa's EGL surfaceless platform (libegl-mesa0) "
     << "or a GPU driver with EGL";
  throw core::Error(os.str());
}

}  // namespace

EglContext::EglContext() {
  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (getPlatformDisplay == nullptr) fail("eglGetProcAddress(eglGetPlatformDisplayEXT)");
  display_ = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display_ == EGL_NO_DISPLAY) fail("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)");
  EGLint major = 0;
  EGLint minor = 0;
  // eglInitialize on an initialised display is a no-op, so several
  // EglContexts share the display; it is never terminated here, because
  // eglTerminate would end every other Renderer's context too.
  if (eglInitialize(display_, &major, &minor) != EGL_TRUE) fail("eglInitialize");
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) fail("eglBindAPI(EGL_OPENGL_API)");
  const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                  EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(display_, configAttribs, &config, 1, &count) != EGL_TRUE || count < 1) {
    fail("eglChooseConfig(EGL_PBUFFER_BIT, EGL_OPENGL_BIT)");
  }
  const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                   3,
                                   EGL_CONTEXT_MINOR_VERSION,
                                   3,
                                   EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                   EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                   EGL_NONE};
  context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, contextAttribs);
  if (context_ == EGL_NO_CONTEXT) fail("eglCreateContext(OpenGL 3.3 core)");
}

EglContext::~EglContext() {
  if (context_ != EGL_NO_CONTEXT) {
    if (eglGetCurrentContext() == context_) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    eglDestroyContext(display_, context_);
  }
}

void EglContext::makeCurrent() {
  if (eglGetCurrentContext() == context_) return;
  if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
    fail("eglMakeCurrent(EGL_NO_SURFACE) (is this Renderer in use on another thread?)");
  }
}

void EglContext::release() {
  if (eglGetCurrentContext() == context_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
}

}  // namespace visform::render::detail
