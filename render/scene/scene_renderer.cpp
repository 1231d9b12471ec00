// One frame: clear, opaque colliders, particles, translucent walls, text.
#include "scene/scene_renderer.h"

#include <algorithm>

#include <cstdio>

#include "io/stl_loader.h"
#include "scene/collider_meshes.h"

namespace sph::gl {

Result<std::unique_ptr<SceneRenderer>> SceneRenderer::create(const World& inWorld, int inIcoLevel) {
  std::unique_ptr<SceneRenderer> r(new SceneRenderer());
  auto spheres = SphereRenderer::create(inIcoLevel);
  if (!spheres) return spheres.errors();
  auto meshes = MeshRenderer::create();
  if (!meshes) return meshes.errors();
  auto text = TextOverlay::create();
  if (!text) return text.errors();
  r->m_spheres = std::move(spheres.value());
  r->m_meshes = std::move(meshes.value());
  r->m_text = std::move(text.value());
  r->m_tea = inWorld.scene().tea;
  r->m_air = inWorld.airField();

  // Bounds of the fluid and the finite colliders frame the camera and size the planes.
  Vec3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  auto grow = [&](Vec3 a, Vec3 b) {
    lo = {std::min(lo.x, a.x), std::min(lo.y, a.y), std::min(lo.z, a.z)};
    hi = {std::max(hi.x, b.x), std::max(hi.y, b.y), std::max(hi.z, b.z)};
  };
  for (const BlockDesc& b : inWorld.scene().blocks) grow(b.min, b.max);
  for (const Primitive& p : inWorld.primitives()) {
    if (p.kind == Primitive::Kind::OpenBox) grow(p.boxMin, p.boxMax);
    if (p.kind == Primitive::Kind::Ball) grow(p.ballCentre - Vec3{p.ballRadius, p.ballRadius, p.ballRadius}, p.ballCentre + Vec3{p.ballRadius, p.ballRadius, p.ballRadius});
    if (p.kind == Primitive::Kind::Mesh) {
      // The mesh's local bounds, through its current pose (the eight corners).
      const Vec3 ml = p.mesh->lo(), mh = p.mesh->hi();
      for (int c = 0; c < 8; ++c) {
        const Vec3 q{(c & 1) ? mh.x : ml.x, (c & 2) ? mh.y : ml.y, (c & 4) ? mh.z : ml.z};
        const Vec3 w = p.origin + p.rx * q.x + p.ry * q.y + p.rz * q.z;
        grow(w, w);
      }
    }
  }
  if (lo.x > hi.x) lo = {-1, -1, -1}, hi = {1, 1, 1};
  r->m_camera.frame({lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z});
  if (const CameraDesc& c = inWorld.scene().camera; c.set) {
    r->m_camera.target = {c.target.x, c.target.y, c.target.z};
    r->m_camera.yaw = glm::radians(c.yawDegrees);
    r->m_camera.pitch = glm::radians(c.pitchDegrees);
    r->m_camera.distance = c.distance;
  }
  r->m_lo = {lo.x, lo.y, lo.z};
  r->m_hi = {hi.x, hi.y, hi.z};
  const float extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  // Planes (the table) reach well past the frame so their edge stays out of view.
  const auto meshesOfColliders = colliderMeshes(inWorld.primitives(), 4.0f * extent);
  for (std::size_t k = 0; k < meshesOfColliders.size(); ++k) {
    const Primitive& p = inWorld.primitives()[k];
    // Walls translucent (the fluid inside stays visible), solids opaque.
    const glm::vec4 colour = p.kind == Primitive::Kind::OpenBox ? glm::vec4(0.75f, 0.85f, 0.95f, 0.14f)
                             : p.kind == Primitive::Kind::Ball  ? glm::vec4(0.85f, 0.55f, 0.35f, 1.0f)
                                                                : glm::vec4(0.45f, 0.45f, 0.48f, 1.0f);
    if (p.kind == Primitive::Kind::Mesh) {
      // Uploaded in its own frame and placed by its model matrix, so a moving body only changes a matrix.
      r->m_posed.emplace_back(k, r->m_meshes->count());
      r->m_meshes->add(*p.surface, glm::vec4(0.93f, 0.93f, 0.9f, 1.0f), glm::mat4(1.0f), Material::Porcelain);
      continue;
    }
    const Material material = p.kind == Primitive::Kind::OpenBox ? Material::Glass
                              : p.kind == Primitive::Kind::HalfSpace ? Material::Table
                                                                 : Material::Porcelain;
    // The realistic look's table is wood; the sphere view keeps its grey.
    r->m_meshes->add(meshesOfColliders[k], colour, glm::mat4(1.0f), material);
  }
  r->updatePoses(inWorld.primitives());
  return r;
}

void SceneRenderer::updatePoses(const std::vector<Primitive>& inPrims) {
  for (const auto& [prim, mesh] : m_posed) {
    const Primitive& p = inPrims[prim];
    glm::mat4 m(1.0f);
    m[0] = glm::vec4(p.rx.x, p.rx.y, p.rx.z, 0.0f);
    m[1] = glm::vec4(p.ry.x, p.ry.y, p.ry.z, 0.0f);
    m[2] = glm::vec4(p.rz.x, p.rz.y, p.rz.z, 0.0f);
    m[3] = glm::vec4(p.origin.x, p.origin.y, p.origin.z, 1.0f);
    m_meshes->meshes()[mesh].model = m;
  }
}

Result<bool> SceneRenderer::addStl(const std::string& inPath) {
  auto stl = loadStl(inPath);
  if (!stl) return stl.errors();
  for (const std::string& w : stl.value().warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  m_meshes->add(weld(stl.value().soup), glm::vec4(0.92f, 0.92f, 0.9f, 1.0f));
  return true;
}

SceneRenderer::~SceneRenderer() { glDeleteBuffers(1, &m_axesBuffer); }

void SceneRenderer::prepareEllipsoids(const float* inX, const float* inY, const float* inZ, uint32_t inCount,
                                      float inParticleRadius, const ViewOptions& inOptions) {
  // The tea look draws the particles as ellipsoids that follow the fluid (fluid/anisotropy.h).
  if (inOptions.look != Look::Tea || !inOptions.quality.anisotropic || inCount == 0) return;
  m_anisotropy.compute(m_pool, inX, inY, inZ, inCount, 2.0f * inParticleRadius);
  const std::vector<glm::vec4>& axes = m_anisotropy.axes();
  if (m_axesBuffer == 0) glCreateBuffers(1, &m_axesBuffer);
  glNamedBufferData(m_axesBuffer, GLsizeiptr(axes.size() * sizeof(glm::vec4)), axes.data(), GL_STREAM_DRAW);
  m_axesFor = inCount;
}

void SceneRenderer::render(const Context& inCtx, const OrbitCamera& inCamera, const ParticleStore& inParticles,
                           float inParticleRadius, const ViewOptions& inOptions, const std::string& inText) {
  const MappedRing::Region region = m_spheres->acquire(inParticles.size());
  const glm::vec2 range = SphereRenderer::writeInstances(m_pool, inParticles, inOptions.colour, region.bytes);
  prepareEllipsoids(inParticles.floats(ParticleStore::kPosX), inParticles.floats(ParticleStore::kPosY),
                    inParticles.floats(ParticleStore::kPosZ), inParticles.size(), inParticleRadius, inOptions);
  renderRegion(inCtx, inCamera, region, inParticles.size(), range, inParticleRadius, inOptions, inText);
}

void SceneRenderer::renderRegion(const Context& inCtx, const OrbitCamera& inCamera, const MappedRing::Region& inRegion,
                                 uint32_t inCount, glm::vec2 inRange, float inParticleRadius,
                                 const ViewOptions& inOptions, const std::string& inText) {
  const int w = inCtx.width(), h = inCtx.height();
  if (inOptions.look == Look::Tea) {
    if (!m_realistic) {
      auto created = RealisticRenderer::create();
      if (!created) {
        std::fprintf(stderr, "realistic look unavailable, drawing spheres: %s\n", created.message().c_str());
        ViewOptions spheres = inOptions;
        spheres.look = Look::Spheres;
        renderRegion(inCtx, inCamera, inRegion, inCount, inRange, inParticleRadius, spheres, inText);
        return;
      }
      m_realistic = std::move(created.value());
      FluidLook& look = m_realistic->look();
      look.absorption = {m_tea.absorption.x, m_tea.absorption.y, m_tea.absorption.z};
      look.scattering = m_tea.scattering;
      look.scatterColour = {m_tea.scatterColour.x, m_tea.scatterColour.y, m_tea.scatterColour.z};
    }
    const glm::mat4 view = inCamera.view(), proj = inCamera.projection(float(w) / float(std::max(h, 1)));
    RealisticFrame frame{view, proj, inCamera.eye(), m_spheres->ring().buffer(), GLintptr(inRegion.offset), inCount,
                         2.0f * inParticleRadius, m_lo, m_hi, m_axesFor == inCount ? m_axesBuffer : 0u, m_air};
    if (auto ok = m_realistic->render(frame, *m_meshes, inOptions.quality, inCtx.framebuffer(), w, h); !ok)
      std::fprintf(stderr, "realistic look: %s\n", ok.message().c_str());
    m_spheres->ring().release(inRegion);
    glBindFramebuffer(GL_FRAMEBUFFER, inCtx.framebuffer());
    glViewport(0, 0, w, h);
    if (!inText.empty()) m_text->draw(inText, 10.0f, 10.0f, 2.0f, w, h);
    return;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, inCtx.framebuffer());
  glViewport(0, 0, w, h);
  const float clear[4] = {inOptions.background.r, inOptions.background.g, inOptions.background.b, 1.0f};
  glClearNamedFramebufferfv(inCtx.framebuffer(), GL_COLOR, 0, clear);
  const float depth = 1.0f;
  glClearNamedFramebufferfv(inCtx.framebuffer(), GL_DEPTH, 0, &depth);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_MULTISAMPLE);
  const glm::mat4 view = inCamera.view(), proj = inCamera.projection(float(w) / float(std::max(h, 1)));
  SphereFrame frame{view, proj, inParticleRadius, inOptions.fixedRange ? inOptions.range : inRange, inOptions.mode};
  if (frame.range.y <= frame.range.x) frame.range.y = frame.range.x + 1e-3f;
  m_spheres->draw(frame, inRegion, inCount);
  m_meshes->draw(view, proj);
  if (!inText.empty()) m_text->draw(inText, 10.0f, 10.0f, 2.0f, w, h);
}

}  // namespace sph::gl
