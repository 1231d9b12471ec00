// stb_easy_font quads -> triangles -> one small dynamic buffer (a few KB a frame; the ring is for particles).
#include "scene/text_overlay.h"

#include <vector>

#include "text_frag.h"
#include "text_vert.h"

#define STB_EASY_FONT_IMPLEMENTATION
#include <stb/stb_easy_font.h>

namespace sph::gl {

Result<std::unique_ptr<TextOverlay>> TextOverlay::create() {
  std::unique_ptr<TextOverlay> t(new TextOverlay());
  auto p = Program::create("text", k_text_vert, k_text_frag);
  if (!p) return p.errors();
  t->m_program = std::move(p.value());
  glCreateVertexArrays(1, &t->m_vao);
  glEnableVertexArrayAttrib(t->m_vao, 0);
  glVertexArrayAttribFormat(t->m_vao, 0, 2, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(t->m_vao, 0, 0);
  return t;
}

TextOverlay::~TextOverlay() {
  glDeleteVertexArrays(1, &m_vao);
  if (m_vbo != 0) glDeleteBuffers(1, &m_vbo);
}

void TextOverlay::draw(const std::string& inText, float inX, float inY, float inScale, int inViewportW, int inViewportH) {
  // stb_easy_font writes 4 vertices (x, y, z, rgba8 = 16 bytes) per quad.
  static_assert(sizeof(float) == 4);
  std::vector<char> quads(inText.size() * 4 * 16 * 40 + 1024);
  const int nQuads = stb_easy_font_print(0, 0, const_cast<char*>(inText.c_str()), nullptr, quads.data(),
                                         static_cast<int>(quads.size()));
  std::vector<float> tris;
  tris.reserve(std::size_t(nQuads) * 12);
  for (int q = 0; q < nQuads; ++q) {
    const float* v = reinterpret_cast<const float*>(quads.data() + q * 64);
    auto corner = [&](int k) {
      tris.push_back(inX + v[k * 4] * inScale);
      tris.push_back(inY + v[k * 4 + 1] * inScale);
    };
    for (int k : {0, 1, 2, 0, 2, 3}) corner(k);
  }
  if (tris.empty()) return;
  const std::size_t bytes = tris.size() * 4;
  if (bytes > m_capacity) {
    if (m_vbo != 0) glDeleteBuffers(1, &m_vbo);
    m_capacity = bytes * 2;
    glCreateBuffers(1, &m_vbo);
    glNamedBufferStorage(m_vbo, GLsizeiptr(m_capacity), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glVertexArrayVertexBuffer(m_vao, 0, m_vbo, 0, 8);
  }
  glNamedBufferSubData(m_vbo, 0, GLsizeiptr(bytes), tris.data());
  const GLuint prog = m_program.id();
  glUseProgram(prog);
  glProgramUniform2f(prog, 6, float(inViewportW), float(inViewportH));
  glProgramUniform4f(prog, 5, 1.0f, 1.0f, 1.0f, 1.0f);
  glDisable(GL_DEPTH_TEST);
  glBindVertexArray(m_vao);
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(tris.size() / 2));
  glEnable(GL_DEPTH_TEST);
}

}  // namespace sph::gl
