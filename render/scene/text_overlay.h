// TextOverlay: a few lines of screen text (the viewer's readout) with stb_easy_font's quad font.
#pragma once

#include <memory>
#include <string>

#include "sph/result.h"
#include "gl/program.h"

namespace sph::gl {

/// Draws text at pixel positions, y down from the top-left corner.
class TextOverlay {
 public:
  static Result<std::unique_ptr<TextOverlay>> create();
  ~TextOverlay();
  void draw(const std::string& inText, float inX, float inY, float inScale, int inViewportW, int inViewportH);

 private:
  TextOverlay() = default;
  Program m_program;
  GLuint m_vao = 0, m_vbo = 0;
  std::size_t m_capacity = 0;
};

}  // namespace sph::gl
