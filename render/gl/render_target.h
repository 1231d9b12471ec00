// RenderTarget: a framebuffer with its own colour textures and an optional depth texture, created with
// direct state access and sized once (recreated when the frame size changes). The passes of the realistic
// look (shadow map, HDR scene, fluid depth, thickness, smoothing, composite) each draw into one.
#pragma once

#include <glad/gl.h>

#include <vector>

#include "sph/result.h"

namespace sph::gl {

/// What a target holds.
struct TargetDesc {
  int width = 0, height = 0;
  std::vector<GLenum> colour;   ///< internal formats of the colour attachments, in order (may be empty)
  GLenum depth = 0;             ///< depth texture format (GL_DEPTH_COMPONENT32F...), 0 for none
  int samples = 0;              ///< 0: plain textures; >1: multisampled (resolve with blitTo)
  bool depthCompare = false;    ///< depth texture sampled as sampler2DShadow (shadow maps)
};

/// Owns a framebuffer and its textures.
class RenderTarget {
 public:
  static Result<RenderTarget> create(const char* inName, const TargetDesc& inDesc);
  RenderTarget() = default;
  RenderTarget(RenderTarget&& ioOther) noexcept { swap(ioOther); }
  RenderTarget& operator=(RenderTarget&& ioOther) noexcept {
    swap(ioOther);
    return *this;
  }
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;
  ~RenderTarget();

  GLuint fbo() const { return m_fbo; }
  GLuint colour(std::size_t inIndex = 0) const { return m_colour[inIndex]; }
  GLuint depth() const { return m_depth; }
  int width() const { return m_desc.width; }
  int height() const { return m_desc.height; }
  bool matches(int inWidth, int inHeight) const { return m_fbo != 0 && inWidth == width() && inHeight == height(); }
  /// Binds the framebuffer and sets the viewport to its size.
  void bind() const;
  /// Copies (and resolves, if multisampled) the colour attachment 0 and/or the depth into another target.
  void blitTo(const RenderTarget& inOther, bool inColour, bool inDepth) const;

 private:
  void swap(RenderTarget& ioOther) noexcept {
    std::swap(m_fbo, ioOther.m_fbo);
    std::swap(m_colour, ioOther.m_colour);
    std::swap(m_depth, ioOther.m_depth);
    std::swap(m_desc, ioOther.m_desc);
  }
  GLuint m_fbo = 0;
  std::vector<GLuint> m_colour;
  GLuint m_depth = 0;
  TargetDesc m_desc;
};

}  // namespace sph::gl
