// The realistic look's pass sequence; see realistic_renderer.h.
#include "scene/realistic_renderer.h"

#include <algorithm>
#include <chrono>

#include <glm/gtc/matrix_transform.hpp>

#include "background_frag.h"
#include "fullscreen_vert.h"
#include "lighting_glsl.h"
#include "tonemap_frag.h"

namespace sph::gl {

Result<Quality> qualityPreset(const std::string& inName) {
  Quality q;
  q.name = inName;
  if (inName == "realtime") return q;
  if (inName == "offline") {
    q.supersample = 2;
    q.msaa = 4;
    q.smoothIterations = 6;
    q.shadowSize = 2048;
    q.causticSize = 1024;
    q.photonGrid = 512;
    return q;
  }
  return Errors{"unknown quality '" + inName + "': use realtime or offline"};
}

Result<std::unique_ptr<RealisticRenderer>> RealisticRenderer::create() {
  std::unique_ptr<RealisticRenderer> r(new RealisticRenderer());
  auto fluid = FluidRenderer::create();
  if (!fluid) return fluid.errors();
  r->m_fluid = std::move(fluid.value());
  auto caustics = CausticRenderer::create();
  if (!caustics) return caustics.errors();
  r->m_caustics = std::move(caustics.value());
  auto steam = SteamRenderer::create();
  if (!steam) return steam.errors();
  r->m_steam = std::move(steam.value());
  auto tone = Program::create("tonemap", k_fullscreen_vert, k_tonemap_frag);
  if (!tone) return tone.errors();
  r->m_tonemap = std::move(tone.value());
  auto bg = Program::create("background", k_fullscreen_vert, {k_lighting_glsl, k_background_frag});
  if (!bg) return bg.errors();
  r->m_background = std::move(bg.value());
  glCreateVertexArrays(1, &r->m_emptyVao);
  return r;
}

RealisticRenderer::~RealisticRenderer() { glDeleteVertexArrays(1, &m_emptyVao); }

Result<bool> RealisticRenderer::resize(int inWidth, int inHeight, const Quality& inQuality) {
  const int w = inWidth * inQuality.supersample, h = inHeight * inQuality.supersample;
  const int samples = inQuality.msaa > 1 ? inQuality.msaa : 0;
  if (!m_shadow.matches(inQuality.shadowSize, inQuality.shadowSize)) {
    auto s = RenderTarget::create("shadow map", {inQuality.shadowSize, inQuality.shadowSize, {}, GL_DEPTH_COMPONENT32F, 0, true});
    if (!s) return s.errors();
    m_shadow = std::move(s.value());
  }
  if (auto ok = m_caustics->resize(inQuality.causticSize); !ok) return ok.errors();
  if (!m_scene.matches(w, h) || samples != m_msaa) {
    auto ms = RenderTarget::create("scene (multisampled)", {w, h, {GL_RGBA16F}, GL_DEPTH_COMPONENT32F, samples});
    if (!ms) return ms.errors();
    auto sc = RenderTarget::create("scene", {w, h, {GL_RGBA16F}, GL_DEPTH_COMPONENT32F});
    if (!sc) return sc.errors();
    auto hdr = RenderTarget::create("composite", {w, h, {GL_RGBA16F}, 0});
    if (!hdr) return hdr.errors();
    m_sceneMsaa = std::move(ms.value());
    m_scene = std::move(sc.value());
    m_hdr = std::move(hdr.value());
    m_msaa = samples;
  }
  if (auto ok = m_steam->resize(w, h); !ok) return ok.errors();
  return m_fluid->resize(w, h);
}

SunView RealisticRenderer::shadowPass(const RealisticFrame& inFrame, const MeshRenderer& inMeshes) {
  // An orthographic sun view around the scene's bounding sphere. Only the porcelain casts here: the tea
  // is translucent, and its shadow and caustics come from its own smoothed view (CausticRenderer); an
  // opaque depth map of its spheres drew a hard, jagged shadow of the stream on the cup's wall.
  const glm::vec3 centre = 0.5f * (inFrame.lo + inFrame.hi);
  const float radius = std::max(0.5f * glm::length(inFrame.hi - inFrame.lo), 1e-3f);
  const glm::mat4 lightView = glm::lookAt(centre + m_sunDir * (2.0f * radius), centre,
                                          std::abs(m_sunDir.z) > 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1));
  const glm::mat4 lightProj = glm::ortho(-radius, radius, -radius, radius, 0.0f, 4.0f * radius);
  const glm::mat4 lightVP = lightProj * lightView;
  m_shadow.bind();
  const float one = 1.0f;
  glClearNamedFramebufferfv(m_shadow.fbo(), GL_DEPTH, 0, &one);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
  inMeshes.drawShadow(lightVP);
  return SunView{lightView, lightProj, radius, 4.0f * radius};
}

void RealisticRenderer::scenePass(const RealisticFrame& inFrame, const MeshRenderer& inMeshes, const SunView& inSun,
                                  const FluidLook& inLook, const Quality& inQuality) {
  m_sceneMsaa.bind();
  const float clear[4] = {0.0f, 0.0f, 0.0f, 1.0f}, one = 1.0f;
  glClearNamedFramebufferfv(m_sceneMsaa.fbo(), GL_COLOR, 0, clear);
  glClearNamedFramebufferfv(m_sceneMsaa.fbo(), GL_DEPTH, 0, &one);
  if (m_msaa > 1) glEnable(GL_MULTISAMPLE);
  // The environment behind everything, then the lit meshes.
  const GLuint bg = m_background.id();
  glUseProgram(bg);
  const glm::mat4 invViewProj = glm::inverse(inFrame.proj * inFrame.view);
  glProgramUniformMatrix4fv(bg, 0, 1, GL_FALSE, &invViewProj[0][0]);
  glProgramUniform3fv(bg, 1, 1, &inFrame.eye[0]);
  glProgramUniform3fv(bg, 20, 1, &m_sunDir[0]);
  glDepthMask(GL_FALSE);
  glDisable(GL_DEPTH_TEST);
  glBindVertexArray(m_emptyVao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  LitFrame lit{inFrame.view, inFrame.proj, inFrame.eye, m_sunDir, m_sunColour, inSun.proj * inSun.view, m_shadow.depth()};
  if (inFrame.count > 0) {
    lit.teaLight = inQuality.caustics ? 2 : 1;
    lit.teaDepth = m_caustics->teaDepth();
    lit.teaThickness = m_caustics->teaThickness();
    lit.caustic = m_caustics->causticMap();
    lit.teaExtinction = inLook.absorption + glm::vec3(inLook.scattering);
    lit.lightFar = inSun.far;
    lit.teaMargin = inFrame.spacing;
  }
  inMeshes.drawLit(lit);
  m_sceneMsaa.blitTo(m_scene, true, true);
}

void RealisticRenderer::tonemapPass(const Quality& inQuality, GLuint inTargetFbo, int inWidth, int inHeight) {
  glBindFramebuffer(GL_FRAMEBUFFER, inTargetFbo);
  glViewport(0, 0, inWidth, inHeight);
  glDisable(GL_DEPTH_TEST);
  const GLuint prog = m_tonemap.id();
  glUseProgram(prog);
  glProgramUniform1i(prog, 0, inQuality.supersample);
  glProgramUniform1f(prog, 1, 1.0f);
  glBindTextureUnit(0, m_hdr.colour());
  glBindVertexArray(m_emptyVao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glEnable(GL_DEPTH_TEST);
}

Result<bool> RealisticRenderer::render(const RealisticFrame& inFrame, const MeshRenderer& inMeshes,
                                       const Quality& inQuality, GLuint inTargetFbo, int inWidth, int inHeight) {
  if (auto ok = resize(inWidth, inHeight, inQuality); !ok) return ok.errors();
  using Clock = std::chrono::steady_clock;
  auto mark = Clock::now();
  auto lap = [&](double& outMs) {
    if (!m_profile) return;
    glFinish();
    const auto now = Clock::now();
    outMs = std::chrono::duration<double, std::milli>(now - mark).count();
    mark = now;
  };
  if (m_profile) glFinish(), mark = Clock::now();

  // The tea's sizes follow the particle spacing: spheres a little larger than the particles so the
  // surface closes, splats wider still, the filter about two spacings wide.
  const float s = inFrame.spacing;
  FluidLook look = m_look;
  look.depthRadius = 1.0f * s;
  look.splatRadius = 1.1f * s;
  look.particleVolume = s * s * s;
  look.filterRadius = 2.0f * s;
  look.depthFalloff = 1.6f * s;
  look.smoothIterations = inQuality.smoothIterations;
  look.maxFilterPixels = 16 * inQuality.supersample;
  look.thicknessBlurPixels = 1.5f * float(inQuality.supersample);
  FluidInput fluid{inFrame.buffer, inFrame.offset, inFrame.count, inFrame.view, inFrame.proj, false,
                   inQuality.anisotropic ? inFrame.axes : 0u};

  // The passes in order (README, "The tea look"), each timed when profiling.
  const SunView sun = shadowPass(inFrame, inMeshes);
  lap(m_times.shadow);
  if (inFrame.count > 0) m_caustics->render(fluid, look, sun, m_shadow, inQuality.photonGrid, inQuality.caustics);
  lap(m_times.caustics);
  scenePass(inFrame, inMeshes, sun, look, inQuality);
  lap(m_times.scene);
  m_fluid->depthPass(fluid, look, m_scene);
  lap(m_times.fluidDepth);
  m_fluid->thicknessPass(fluid, look, m_scene);
  lap(m_times.thickness);
  m_fluid->smoothPass(fluid, look);
  lap(m_times.smooth);
  m_fluid->compositePass(fluid, look, m_scene.colour(), m_sunDir, m_sunColour, m_hdr);
  lap(m_times.composite);
  if (inFrame.air != nullptr) {
    const SteamInput steam{inFrame.air, inFrame.view, inFrame.proj, inFrame.eye, m_scene.depth(),
                           inFrame.count > 0 ? m_fluid->smoothedDepth() : 0u, m_shadow.depth(),
                           sun.proj * sun.view, m_sunDir, m_sunColour};
    m_steam->render(steam, m_steamLook, m_hdr);
  }
  lap(m_times.steam);
  tonemapPass(inQuality, inTargetFbo, inWidth, inHeight);
  lap(m_times.tonemap);
  return true;
}

}  // namespace sph::gl
