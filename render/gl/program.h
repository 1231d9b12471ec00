// Program: compiles and links a vertex + fragment shader pair, or one compute shader; errors carry the
// driver's log.
#pragma once

#include <glad/gl.h>

#include <initializer_list>

#include "sph/result.h"

namespace sph::gl {

/// Owns a linked GL program.
class Program {
 public:
  static Result<Program> create(const char* inName, const char* inVertex, const char* inFragment);
  /// Same, with the fragment stage compiled from several sources in order (shared code first, carrying
  /// the #version line).
  static Result<Program> create(const char* inName, const char* inVertex, std::initializer_list<const char*> inFragment);
  /// A compute program.
  static Result<Program> createCompute(const char* inName, const char* inCompute);
  Program() = default;
  Program(Program&& ioOther) noexcept : m_id(ioOther.m_id) { ioOther.m_id = 0; }
  Program& operator=(Program&& ioOther) noexcept {
    std::swap(m_id, ioOther.m_id);
    return *this;
  }
  ~Program() {
    if (m_id != 0) glDeleteProgram(m_id);
  }
  GLuint id() const { return m_id; }

 private:
  GLuint m_id = 0;
};

}  // namespace sph::gl
