// Context: an OpenGL 4.5 core context, either in a GLFW window or headless through EGL with Mesa's
// surfaceless platform (no X server needed), rendering into a framebuffer object of our own. GLFW 3.3
// cannot open a context without a display, hence the EGL path for headless runs and CI.
#pragma once

#include <glad/gl.h>

#include <memory>
#include <string>

#include "sph/result.h"

struct GLFWwindow;

namespace sph::gl {

/// A current GL 4.5 core context with a target framebuffer of a fixed size.
class Context {
 public:
  /// A window (needs a display). inDebug turns on the KHR_debug callback (printing to stderr).
  static Result<std::unique_ptr<Context>> createWindow(int inWidth, int inHeight, const char* inTitle, bool inDebug);
  /// No window, no display: EGL surfaceless, rendering into an RGBA8 + depth FBO of this size.
  static Result<std::unique_ptr<Context>> createHeadless(int inWidth, int inHeight, bool inDebug);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  bool headless() const { return m_window == nullptr; }
  GLFWwindow* window() const { return m_window; }
  /// Framebuffer to draw into: 0 for a window, the offscreen FBO when headless.
  GLuint framebuffer() const { return m_fbo; }
  int width() const { return m_width; }
  int height() const { return m_height; }
  /// Tracks window resizes (a no-op headless).
  void updateSize();
  /// Presents the frame (window) or flushes (headless).
  void present();
  /// GL_RENDERER and GL_VERSION, for logs.
  std::string description() const;
  /// GL errors seen by the debug callback plus glGetError now; 0 means clean.
  int errorCount();

 private:
  Context() = default;
  Result<bool> initGl(bool inDebug);

  GLFWwindow* m_window = nullptr;
  void* m_eglDisplay = nullptr;
  void* m_eglContext = nullptr;
  GLuint m_fbo = 0, m_colour = 0, m_depth = 0;
  int m_width = 0, m_height = 0;
  int m_debugErrors = 0;
};

/// Checks glGetError and returns a message naming inWhat, or empty.
std::string checkError(const char* inWhat);

}  // namespace sph::gl
