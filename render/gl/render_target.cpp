// Framebuffers with texture attachments; see render_target.h.
#include "gl/render_target.h"

#include <cstdio>
#include <string>

namespace sph::gl {
namespace {

GLuint makeTexture(GLenum inFormat, int inW, int inH, int inSamples) {
  GLuint t = 0;
  if (inSamples > 1) {
    glCreateTextures(GL_TEXTURE_2D_MULTISAMPLE, 1, &t);
    glTextureStorage2DMultisample(t, inSamples, inFormat, inW, inH, GL_TRUE);
    return t;
  }
  glCreateTextures(GL_TEXTURE_2D, 1, &t);
  glTextureStorage2D(t, 1, inFormat, inW, inH);
  // Screen-space passes read neighbouring texels exactly; bilinear only where a pass asks for it in GLSL.
  glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

}  // namespace

Result<RenderTarget> RenderTarget::create(const char* inName, const TargetDesc& inDesc) {
  if (inDesc.width <= 0 || inDesc.height <= 0)
    return Errors{std::string(inName) + ": render target of size " + std::to_string(inDesc.width) + "x" +
                  std::to_string(inDesc.height) + " (must be positive)"};
  RenderTarget t;
  t.m_desc = inDesc;
  glCreateFramebuffers(1, &t.m_fbo);
  std::vector<GLenum> buffers;
  for (std::size_t k = 0; k < inDesc.colour.size(); ++k) {
    t.m_colour.push_back(makeTexture(inDesc.colour[k], inDesc.width, inDesc.height, inDesc.samples));
    glNamedFramebufferTexture(t.m_fbo, GLenum(GL_COLOR_ATTACHMENT0 + k), t.m_colour.back(), 0);
    buffers.push_back(GLenum(GL_COLOR_ATTACHMENT0 + k));
  }
  if (buffers.empty()) {
    glNamedFramebufferDrawBuffer(t.m_fbo, GL_NONE);
    glNamedFramebufferReadBuffer(t.m_fbo, GL_NONE);
  } else {
    glNamedFramebufferDrawBuffers(t.m_fbo, GLsizei(buffers.size()), buffers.data());
  }
  if (inDesc.depth != 0) {
    t.m_depth = makeTexture(inDesc.depth, inDesc.width, inDesc.height, inDesc.samples);
    if (inDesc.depthCompare && inDesc.samples <= 1) {
      glTextureParameteri(t.m_depth, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
      glTextureParameteri(t.m_depth, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    } else if (inDesc.samples <= 1) {
      glTextureParameteri(t.m_depth, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTextureParameteri(t.m_depth, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    }
    glNamedFramebufferTexture(t.m_fbo, GL_DEPTH_ATTACHMENT, t.m_depth, 0);
  }
  const GLenum status = glCheckNamedFramebufferStatus(t.m_fbo, GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "0x%04x", status);
    return Errors{std::string(inName) + ": framebuffer incomplete (status " + buf + ")"};
  }
  return t;
}

RenderTarget::~RenderTarget() {
  if (m_fbo == 0) return;
  glDeleteFramebuffers(1, &m_fbo);
  if (!m_colour.empty()) glDeleteTextures(GLsizei(m_colour.size()), m_colour.data());
  if (m_depth != 0) glDeleteTextures(1, &m_depth);
}

void RenderTarget::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, m_fbo);
  glViewport(0, 0, width(), height());
}

void RenderTarget::blitTo(const RenderTarget& inOther, bool inColour, bool inDepth) const {
  const GLbitfield mask = (inColour ? GL_COLOR_BUFFER_BIT : 0u) | (inDepth ? GL_DEPTH_BUFFER_BIT : 0u);
  glBlitNamedFramebuffer(m_fbo, inOther.m_fbo, 0, 0, width(), height(), 0, 0, inOther.width(), inOther.height(), mask,
                         GL_NEAREST);
}

}  // namespace sph::gl
