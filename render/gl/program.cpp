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
  const char* suffix = inStage == GL_VERTEX_SHADER ? ".vert" : inStage == GL_COMPUTE_SHADER ? ".comp" : ".frag";
  return Errors{std::string(inName) + suffix + ": " + log.data()};
}

/// Links the compiled stages (and deletes them), or returns the driver's log.
Result<GLuint> link(const char* inName, std::initializer_list<GLuint> inStages) {
  const GLuint id = glCreateProgram();
  for (GLuint s : inStages) glAttachShader(id, s);
  glLinkProgram(id);
  for (GLuint s : inStages) glDeleteShader(s);
  GLint ok = 0;
  glGetProgramiv(id, GL_LINK_STATUS, &ok);
  if (ok) return id;
  GLint len = 0;
  glGetProgramiv(id, GL_INFO_LOG_LENGTH, &len);
  std::vector<char> log(std::max(len, 1));
  glGetProgramInfoLog(id, len, nullptr, log.data());
  glDeleteProgram(id);
  return Errors{std::string(inName) + ": link failed: " + log.data()};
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
  auto id = link(inName, {vs.value(), fs.value()});
  if (!id) return id.errors();
  Program p;
  p.m_id = id.value();
  return p;
}

Result<Program> Program::createCompute(const char* inName, const char* inCompute) {
  auto cs = compile(inName, GL_COMPUTE_SHADER, {inCompute});
  if (!cs) return cs.errors();
  auto id = link(inName, {cs.value()});
  if (!id) return id.errors();
  Program p;
  p.m_id = id.value();
  return p;
}

}  // namespace sph::gl
