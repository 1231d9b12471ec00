// The steam's passes; see steam_renderer.h.
#include "fluid/steam_renderer.h"

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

#include "fullscreen_vert.h"
#include "steam_composite_frag.h"
#include "steam_light_comp.h"
#include "steam_march_frag.h"

namespace sph::gl {

Result<std::unique_ptr<SteamRenderer>> SteamRenderer::create() {
  std::unique_ptr<SteamRenderer> r(new SteamRenderer());
  auto light = Program::createCompute("steam_light", k_steam_light_comp);
  if (!light) return light.errors();
  r->m_light = std::move(light.value());
  auto march = Program::create("steam_march", k_fullscreen_vert, k_steam_march_frag);
  if (!march) return march.errors();
  r->m_marchProg = std::move(march.value());
  auto composite = Program::create("steam_composite", k_fullscreen_vert, k_steam_composite_frag);
  if (!composite) return composite.errors();
  r->m_composite = std::move(composite.value());
  glCreateVertexArrays(1, &r->m_emptyVao);
  return r;
}

SteamRenderer::~SteamRenderer() {
  glDeleteTextures(1, &m_mist);
  glDeleteTextures(1, &m_sunLight);
  glDeleteVertexArrays(1, &m_emptyVao);
}

Result<bool> SteamRenderer::resize(int inWidth, int inHeight) {
  const int w = std::max(1, inWidth / 2), h = std::max(1, inHeight / 2);
  if (m_march.matches(w, h)) return true;
  auto t = RenderTarget::create("steam march", {w, h, {GL_RGBA16F}, 0});
  if (!t) return t.errors();
  m_march = std::move(t.value());
  glTextureParameteri(m_march.colour(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(m_march.colour(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(m_march.colour(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(m_march.colour(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return true;
}

void SteamRenderer::upload(const AirField& inAir) {
  if (inAir.nx != m_nx || inAir.ny != m_ny || inAir.nz != m_nz) {
    glDeleteTextures(1, &m_mist);
    glDeleteTextures(1, &m_sunLight);
    m_nx = inAir.nx, m_ny = inAir.ny, m_nz = inAir.nz;
    for (GLuint* tex : {&m_mist, &m_sunLight}) {
      glCreateTextures(GL_TEXTURE_3D, 1, tex);
      glTextureStorage3D(*tex, 1, tex == &m_mist ? GL_R32F : GL_R16F, m_nx, m_ny, m_nz);
      glTextureParameteri(*tex, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTextureParameteri(*tex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      // Beyond the grid there is no mist: clamp to a zero border.
      glTextureParameteri(*tex, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
      glTextureParameteri(*tex, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
      glTextureParameteri(*tex, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_BORDER);
      const float border[4] = {tex == &m_mist ? 0.0f : 1.0f, 0.0f, 0.0f, 0.0f};
      glTextureParameterfv(*tex, GL_TEXTURE_BORDER_COLOR, border);
    }
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage3D(m_mist, 0, 0, 0, 0, m_nx, m_ny, m_nz, GL_RED, GL_FLOAT, inAir.mist.data());
}

void SteamRenderer::render(const SteamInput& inInput, const SteamLook& inLook, const RenderTarget& ioOut) {
  const AirField* air = inInput.air;
  if (air == nullptr || air->cells() == 0 || air->mist.size() != air->cells()) return;
  upload(*air);
  const float extinction = inLook.extinction();
  // 1. The sun's light through the mist.
  const GLuint light = m_light.id();
  glUseProgram(light);
  glProgramUniform3i(light, 0, m_nx, m_ny, m_nz);
  glProgramUniform3fv(light, 1, 1, &inInput.sunDir[0]);
  glProgramUniform1f(light, 2, extinction);
  glProgramUniform1f(light, 3, air->cell);
  glBindTextureUnit(0, m_mist);
  glBindImageTexture(0, m_sunLight, 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_R16F);
  glDispatchCompute(GLuint((m_nx + 3) / 4), GLuint((m_ny + 3) / 4), GLuint((m_nz + 3) / 4));
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
  // 2. The march, at half size.
  m_march.bind();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  const GLuint march = m_marchProg.id();
  glUseProgram(march);
  const glm::mat4 invViewProj = glm::inverse(inInput.proj * inInput.view);
  const glm::vec3 forward = -glm::vec3(glm::inverse(inInput.view)[2]);
  const glm::vec3 lo(air->origin.x, air->origin.y, air->origin.z);
  const glm::vec3 hi = lo + glm::vec3(float(air->nx), float(air->ny), float(air->nz)) * air->cell;
  glProgramUniformMatrix4fv(march, 0, 1, GL_FALSE, &invViewProj[0][0]);
  glProgramUniform3fv(march, 1, 1, &inInput.eye[0]);
  glProgramUniform3fv(march, 2, 1, &forward[0]);
  glProgramUniform3fv(march, 3, 1, &lo[0]);
  glProgramUniform3fv(march, 4, 1, &hi[0]);
  glProgramUniform1f(march, 5, extinction);
  glProgramUniform1f(march, 6, air->cell);
  glProgramUniform3fv(march, 7, 1, &inInput.sunDir[0]);
  glProgramUniform3fv(march, 8, 1, &inInput.sunColour[0]);
  glProgramUniform3fv(march, 9, 1, &inLook.ambient[0]);
  glProgramUniform1f(march, 10, inLook.anisotropy);
  glProgramUniformMatrix4fv(march, 11, 1, GL_FALSE, &inInput.lightViewProj[0][0]);
  const glm::vec3 window = glm::normalize(inLook.windowDir);
  glProgramUniform3fv(march, 15, 1, &window[0]);
  glProgramUniform3fv(march, 16, 1, &inLook.windowIrradiance[0]);
  glBindTextureUnit(0, m_mist);
  glBindTextureUnit(1, m_sunLight);
  glBindTextureUnit(2, inInput.sceneDepth);
  glBindTextureUnit(3, inInput.teaDepth);
  glBindTextureUnit(4, inInput.shadow);
  glBindVertexArray(m_emptyVao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  // 3. Over the frame.
  ioOut.bind();
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_ONE, GL_SRC_ALPHA, GL_ZERO, GL_ONE);
  glUseProgram(m_composite.id());
  glBindTextureUnit(0, m_march.colour());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
}

}  // namespace sph::gl
