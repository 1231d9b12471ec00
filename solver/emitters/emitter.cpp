// Emitter layers (see emitter.h).
#include "emitters/emitter.h"

#include <algorithm>
#include <cmath>

namespace sph {

Emitter::Emitter(const EmitterDesc& inDesc, float inSpacing, float inMass)
    : m_desc(inDesc), m_spacing(inSpacing), m_mass(inMass) {
  // The layer: lattice points (i + 1/2) s (odd counts centred) inside the disc; at least the centre.
  const int n = static_cast<int>(std::ceil(inDesc.radius / inSpacing)) + 1;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const float u = float(i) * inSpacing, v = float(j) * inSpacing;
      if (u * u + v * v <= inDesc.radius * inDesc.radius) m_u.push_back(u), m_v.push_back(v);
    }
  if (m_u.empty()) m_u.push_back(0.0f), m_v.push_back(0.0f);
  // The area the layer represents, so that particles x spacing = volume: flow / area is the exit speed.
  m_area = float(m_u.size()) * inSpacing * inSpacing;
}

Emitter::Disc Emitter::discAt(const Primitive* inBody) const {
  // The disc in the world: through the body's pose when it has one.
  Disc disc;
  disc.centre = m_desc.position;
  disc.direction = normalize(m_desc.direction);
  if (inBody != nullptr) {
    const Vec3 p = m_desc.position, d = disc.direction;
    disc.centre = inBody->origin + inBody->rx * p.x + inBody->ry * p.y + inBody->rz * p.z;
    disc.direction = normalize(inBody->rx * d.x + inBody->ry * d.y + inBody->rz * d.z);
    disc.bodyVelocity = inBody->velocityAt(disc.centre);
  }
  const Vec3 d = disc.direction;
  disc.e1 = normalize(std::abs(d.z) < 0.9f ? Vec3{-d.y, d.x, 0} : Vec3{0, -d.z, d.y});
  const Vec3 e1 = disc.e1;
  disc.e2 = {d.y * e1.z - d.z * e1.y, d.z * e1.x - d.x * e1.z, d.x * e1.y - d.y * e1.x};
  return disc;
}

void Emitter::clearLayer(const Disc& inDisc, float inAlong, const std::vector<Primitive>& inPrims, float inRadius,
                         std::vector<Vec3>& outLayer) const {
  // Without the points that would start inside a wall (they would be pushed out with a jolt).
  const Vec3 base = inDisc.centre + inDisc.direction * inAlong;
  outLayer.clear();
  for (std::size_t k = 0; k < m_u.size(); ++k) {
    const Vec3 p = base + inDisc.e1 * m_u[k] + inDisc.e2 * m_v[k];
    bool clear = true;
    for (const Primitive& prim : inPrims) {
      Vec3 n;
      clear = clear && prim.distance(p.x, p.y, p.z, n) >= inRadius;
    }
    if (clear) outLayer.push_back(p);
  }
}

uint32_t Emitter::clearPointsAtStart(const Primitive* inBody, const std::vector<Primitive>& inPrims, float inRadius) const {
  std::vector<Vec3> layer;
  clearLayer(discAt(inBody), 0.0f, inPrims, inRadius, layer);
  return static_cast<uint32_t>(layer.size());
}

float Emitter::flowAt(float inAngleDeg) const {
  if (m_desc.fullAngle <= m_desc.startAngle) return m_desc.rate;
  const float f = (inAngleDeg - m_desc.startAngle) / (m_desc.fullAngle - m_desc.startAngle);
  return m_desc.rate * std::clamp(f, 0.0f, 1.0f);
}

uint32_t Emitter::emit(double inT, float inDt, const Primitive* inBody, const ColliderDesc* inBodyDesc,
                       const std::vector<Primitive>& inPrims, float inRadius, ParticleStore& ioStore, uint32_t& ioNextId) {
  float angle = 0.0f, rate = 0.0f;
  if (inBodyDesc != nullptr) inBodyDesc->motion.at(inT, angle, rate);
  const float flow = m_emitted < m_desc.volume ? flowAt(angle) : 0.0f;
  if (flow <= 0.0f) {
    m_travelled = 0.0f;
    return 0;
  }
  const float speed = exitSpeed(flow);
  const Disc disc = discAt(inBody);
  const Vec3 d = disc.direction, bodyVel = disc.bodyVelocity;
  m_travelled += speed * inDt;
  uint32_t added = 0;
  std::vector<Vec3> layer;
  while (m_travelled >= m_spacing && m_emitted < m_desc.volume) {
    m_travelled -= m_spacing;
    // This layer left the disc m_travelled ago: place it that far along the exit direction.
    clearLayer(disc, m_travelled, inPrims, inRadius, layer);
    const uint32_t perLayer = static_cast<uint32_t>(layer.size());
    if (perLayer == 0) break;
    const uint32_t first = ioStore.append(perLayer);
    for (uint32_t k = 0; k < perLayer; ++k) {
      const Vec3 p = layer[k];
      const uint32_t i = first + k;
      ioStore.floats(ParticleStore::kPosX)[i] = p.x;
      ioStore.floats(ParticleStore::kPosY)[i] = p.y;
      ioStore.floats(ParticleStore::kPosZ)[i] = p.z;
      ioStore.floats(ParticleStore::kVelX)[i] = bodyVel.x + d.x * speed;
      ioStore.floats(ParticleStore::kVelY)[i] = bodyVel.y + d.y * speed;
      ioStore.floats(ParticleStore::kVelZ)[i] = bodyVel.z + d.z * speed;
      ioStore.floats(ParticleStore::kMass)[i] = m_mass;
      ioStore.uints(ParticleStore::kId)[i] = ioNextId++;
    }
    added += perLayer;
    m_emitted += double(perLayer) * m_spacing * m_spacing * m_spacing;
    m_count += perLayer;
  }
  return added;
}

}  // namespace sph
