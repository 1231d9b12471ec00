// Window (GLFW) and headless (EGL surfaceless) contexts; see gl_context.h.
#include "gl/gl_context.h"

#define GLFW_INCLUDE_NONE
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLFW/glfw3.h>

#include <cstdio>
#include <cstring>

namespace sph::gl {
namespace {

void APIENTRY debugCallback(GLenum, GLenum inType, GLuint, GLenum inSeverity, GLsizei, const GLchar* inMessage,
                            const void* inUser) {
  if (inSeverity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
  std::fprintf(stderr, "GL debug: %s\n", inMessage);
  if (inType == GL_DEBUG_TYPE_ERROR) ++*static_cast<int*>(const_cast<void*>(inUser));
}

#ifndef EGL_PLATFORM_SURFACELESS_MESA
#define EGL_PLATFORM_SURFACELESS_MESA 0x31DD
#endif

}  // namespace

Result<bool> Context::initGl(bool inDebug) {
#if !defined(NDEBUG)
  inDebug = true;  // debug builds always report through KHR_debug
#endif
  const int version = m_window != nullptr ? gladLoadGL(glfwGetProcAddress)
                                          : gladLoadGL(reinterpret_cast<GLADloadfunc>(eglGetProcAddress));
  if (version == 0) return Errors{"OpenGL: could not load GL 4.5 entry points (is Mesa installed?)"};
  if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 45)
    return Errors{"OpenGL: 4.5 core is required, the driver offers " + std::to_string(GLAD_VERSION_MAJOR(version)) +
                  "." + std::to_string(GLAD_VERSION_MINOR(version))};
  if (inDebug) {
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(debugCallback, &m_debugErrors);
  }
  return true;
}

Result<std::unique_ptr<Context>> Context::createWindow(int inWidth, int inHeight, const char* inTitle, bool inDebug) {
  if (!glfwInit()) {
    return Errors{"window: GLFW could not initialise (no display? DISPLAY is " +
                  std::string(std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "unset") +
                  "); run headless with teapour_render, or under xvfb-run"};
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, inDebug ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SAMPLES, 4);
  std::unique_ptr<Context> c(new Context());
  c->m_window = glfwCreateWindow(inWidth, inHeight, inTitle, nullptr, nullptr);
  if (c->m_window == nullptr) {
    glfwTerminate();
    return Errors{"window: could not create a GL 4.5 core window (the driver may not support 4.5)"};
  }
  glfwMakeContextCurrent(c->m_window);
  glfwSwapInterval(1);
  auto ok = c->initGl(inDebug);
  if (!ok) return ok.errors();
  c->updateSize();
  return c;
}

Result<std::unique_ptr<Context>> Context::createHeadless(int inWidth, int inHeight, bool inDebug) {
  if (inWidth <= 0 || inHeight <= 0 || inWidth > 16384 || inHeight > 16384)
    return Errors{"headless: size " + std::to_string(inWidth) + "x" + std::to_string(inHeight) +
                  " is out of range (1..16384)"};
  auto getPlatformDisplay =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  EGLDisplay display = EGL_NO_DISPLAY;
  if (getPlatformDisplay != nullptr) display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) return Errors{"headless: no EGL surfaceless display (install libegl-mesa0)"};
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) return Errors{"headless: eglInitialize failed"};
  if (!eglBindAPI(EGL_OPENGL_API)) return Errors{"headless: EGL has no desktop OpenGL"};
  const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  eglChooseConfig(display, configAttribs, &config, 1, &count);
  const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                   EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                   EGL_CONTEXT_OPENGL_DEBUG, inDebug ? EGL_TRUE : EGL_FALSE, EGL_NONE};
  EGLContext context = eglCreateContext(display, count > 0 ? config : nullptr, EGL_NO_CONTEXT, contextAttribs);
  if (context == EGL_NO_CONTEXT) {
    eglTerminate(display);
    return Errors{"headless: could not create a GL 4.5 core context through EGL"};
  }
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    eglDestroyContext(display, context);
    eglTerminate(display);
    return Errors{"headless: eglMakeCurrent without a surface failed (EGL_KHR_surfaceless_context missing)"};
  }
  std::unique_ptr<Context> c(new Context());
  c->m_eglDisplay = display;
  c->m_eglContext = context;
  auto ok = c->initGl(inDebug);
  if (!ok) return ok.errors();
  c->m_width = inWidth;
  c->m_height = inHeight;
  glCreateRenderbuffers(1, &c->m_colour);
  glNamedRenderbufferStorage(c->m_colour, GL_RGBA8, inWidth, inHeight);
  glCreateRenderbuffers(1, &c->m_depth);
  glNamedRenderbufferStorage(c->m_depth, GL_DEPTH_COMPONENT24, inWidth, inHeight);
  glCreateFramebuffers(1, &c->m_fbo);
  glNamedFramebufferRenderbuffer(c->m_fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, c->m_colour);
  glNamedFramebufferRenderbuffer(c->m_fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, c->m_depth);
  if (glCheckNamedFramebufferStatus(c->m_fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    return Errors{"headless: the offscreen framebuffer is incomplete"};
  return c;
}

Context::~Context() {
  if (m_fbo != 0) {
    glDeleteFramebuffers(1, &m_fbo);
    glDeleteRenderbuffers(1, &m_colour);
    glDeleteRenderbuffers(1, &m_depth);
  }
  if (m_window != nullptr) {
    glfwDestroyWindow(m_window);
    glfwTerminate();
  }
  if (m_eglDisplay != nullptr) {
    eglMakeCurrent(m_eglDisplay, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(m_eglDisplay, m_eglContext);
    eglTerminate(m_eglDisplay);
  }
}

void Context::updateSize() {
  if (m_window != nullptr) glfwGetFramebufferSize(m_window, &m_width, &m_height);
}

void Context::present() {
  if (m_window != nullptr) {
    glfwSwapBuffers(m_window);
  } else {
    glFlush();
  }
}

std::string Context::description() const {
  return std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + ", OpenGL " +
         reinterpret_cast<const char*>(glGetString(GL_VERSION));
}

int Context::errorCount() {
  int n = m_debugErrors;
  while (glGetError() != GL_NO_ERROR) ++n;
  return n;
}

std::string checkError(const char* inWhat) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return "";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s: GL error 0x%04x", inWhat, e);
  return buf;
}

}  // namespace sph::gl
