// Shader compilation and linking with readable errors.
#include "gl/program.h"

#include <string>
#include <vector>

namespace sph::gl {
namespace {

Result<GLuint> compile(const char* inName, GLenum inStage, std::initializer_list<const char*> inSources) {
  const GLuint s = glCreateShader(inStage);
  glShaderSource(s, GLsizei(inSources.size()), inSources.begin(), nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok) return s;
  GLint len = 0;
  glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
  std::vector<char> log(std::max(len, 1));
  glGetShaderInfoLog(s, len, nullptr, log.data());
  glDeleteShader(s);
  return Errors{std::string(inName) + (inStage == GL_VERTEX_SHADER ? ".vert" : ".frag") + ": " + log.data()};
}

}  // namespace

Result<Program> Program::create(const char* inName, const char* inVertex, const char* inFragment) {
  return create(inName, inVertex, {inFragment});
}

Result<Program> Program::create(const char* inName, const char* inVertex, std::initializer_list<const char*> inFragment) {
  auto vs = compile(inName, GL_VERTEX_SHADER, {inVertex});
  if (!vs) return vs.errors();
  auto fs = compile(inName, GL_FRAGMENT_SHADER, inFragment);
  if (!fs) {
    glDeleteShader(vs.value());
    return fs.errors();
  }
  Program p;
  p.m_id = glCreateProgram();
  glAttachShader(p.m_id, vs.value());
  glAttachShader(p.m_id, fs.value());
  glLinkProgram(p.m_id);
  glDeleteShader(vs.value());
  glDeleteShader(fs.value());
  GLint ok = 0;
  glGetProgramiv(p.m_id, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(p.m_id, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(std::max(len, 1));
    glGetProgramInfoLog(p.m_id, len, nullptr, log.data());
    return Errors{std::string(inName) + ": link failed: " + log.data()};
  }
  return p;
}

}  // namespace sph::gl
