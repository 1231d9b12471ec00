// Primitive distances, the wall-kernel table, and collider expansion (see collider.h).
#include "colliders/collider.h"

#include <algorithm>
#include <cmath>

#include "simd/wide.h"

namespace sph {

float Primitive::distance(float inX, float inY, float inZ, Vec3& outN) const {
  switch (kind) {
    case Kind::HalfSpace:
      outN = b;
      return (inX - a.x) * b.x + (inY - a.y) * b.y + (inZ - a.z) * b.z;
    case Kind::Ball: {
      const Vec3 d{inX - a.x, inY - a.y, inZ - a.z};
      const float l = length(d);
      outN = l > 0.0f ? d * (1.0f / l) : Vec3{0, 0, 1};
      return l - r;
    }
    case Kind::Box: {
      // Standard box SDF; the normal is the gradient (nearest face inside, nearest point outside).
      const float px = inX - a.x, py = inY - a.y, pz = inZ - a.z;
      const float qx = std::abs(px) - b.x, qy = std::abs(py) - b.y, qz = std::abs(pz) - b.z;
      const Vec3 o{std::max(qx, 0.0f), std::max(qy, 0.0f), std::max(qz, 0.0f)};
      const float outside = length(o);
      if (outside > 0.0f) {
        outN = Vec3{std::copysign(o.x, px), std::copysign(o.y, py), std::copysign(o.z, pz)} * (1.0f / outside);
        return outside;
      }
      if (qx >= qy && qx >= qz) {
        outN = {std::copysign(1.0f, px), 0, 0};
        return qx;
      }
      if (qy >= qz) {
        outN = {0, std::copysign(1.0f, py), 0};
        return qy;
      }
      outN = {0, 0, std::copysign(1.0f, pz)};
      return qz;
    }
  }
  outN = {0, 0, 1};
  return 1e30f;
}

WallKernelTable::WallKernelTable(KernelType inKernel, float inH, float inSpacing) : m_h(inH) {
  // The wall is layers of boundary particles at the fluid's spacing s (Akinci et al. 2012), integrated
  // exactly within each layer: Phi(d) = s sum_k A(d + (k + 1/2) s), with
  // A(z) = 2 pi int_0^sqrt(h^2 - z^2) W(sqrt(rho^2 + z^2)) rho drho the kernel's integral over a plane.
  // Against a plain half-space integral this matches the lattice: for a particle s/2 from the wall it
  // gives 0.1500 where the missing lattice layers sum to 0.1497 (the half-space integral gives 0.188, which
  // made fluid at walls 4 % too dense). Phi(0) = 1/2 still holds. Phi' by central differences.
  auto w = [&](float inR) {
    if (inKernel == KernelType::CubicSpline) return CubicSpline(inH).w(simd::Float1(inR)).v;
    return WendlandC2(inH).w(simd::Float1(inR)).v;
  };
  auto area = [&](double inZ) {
    const double rMax2 = double(inH) * inH - inZ * inZ;
    if (rMax2 <= 0.0) return 0.0;
    const int n = 200;
    const double rMax = std::sqrt(rMax2), dr = rMax / n;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double rho = (i + 0.5) * dr;
      sum += w(static_cast<float>(std::sqrt(rho * rho + inZ * inZ))) * rho * dr;
    }
    return 2.0 * 3.14159265358979323846 * sum;
  };
  const double s = inSpacing;
  auto layers = [&](double inD) {
    double sum = 0.0;
    for (double z = inD + 0.5 * s; z < inH; z += s) sum += area(z);
    return s * sum;
  };
  m_phi.resize(kSamples + 1);
  m_dphi.resize(kSamples + 1);
  const double dd = double(inH) / kSamples;
  for (int i = 0; i <= kSamples; ++i) m_phi[i] = static_cast<float>(layers(i * dd));
  for (int i = 0; i <= kSamples; ++i) {
    const int a = std::max(i - 1, 0), b = std::min(i + 1, kSamples);
    m_dphi[i] = static_cast<float>((m_phi[b] - m_phi[a]) / ((b - a) * dd));
  }
}

float WallKernelTable::lookup(const std::vector<float>& inT, float inD) const {
  if (inT.empty()) return 0.0f;
  const float u = std::clamp(inD / m_h, 0.0f, 1.0f) * kSamples;
  const int i = std::min(static_cast<int>(u), kSamples - 1);
  const float f = u - float(i);
  return inT[i] + (inT[i + 1] - inT[i]) * f;
}

std::vector<Primitive> buildPrimitives(const std::vector<ColliderDesc>& inColliders) {
  std::vector<Primitive> out;
  for (const ColliderDesc& c : inColliders) {
    Primitive p{};
    p.restitution = c.restitution;
    p.friction = c.friction;
    switch (c.type) {
      case ColliderType::Plane:
        // The solid lies behind the plane: its outward normal is the plane normal.
        p.kind = Primitive::Kind::HalfSpace;
        p.a = c.point;
        p.b = normalize(c.normal);
        out.push_back(p);
        break;
      case ColliderType::Sphere:
        p.kind = Primitive::Kind::Ball;
        p.a = c.center;
        p.r = c.radius;
        out.push_back(p);
        break;
      case ColliderType::OpenBox: {
        p.kind = Primitive::Kind::Box;
        const float t = c.thickness;
        const Vec3 lo = c.min, hi = c.max;
        auto slab = [&](Vec3 inLo, Vec3 inHi) {
          Primitive s = p;
          s.a = (inLo + inHi) * 0.5f;
          s.b = (inHi - inLo) * 0.5f;
          out.push_back(s);
        };
        slab({lo.x - t, lo.y - t, lo.z - t}, {hi.x + t, hi.y + t, lo.z});  // floor
        slab({lo.x - t, lo.y - t, lo.z}, {lo.x, hi.y + t, hi.z});          // -x wall
        slab({hi.x, lo.y - t, lo.z}, {hi.x + t, hi.y + t, hi.z});          // +x wall
        slab({lo.x, lo.y - t, lo.z}, {hi.x, lo.y, hi.z});                  // -y wall
        slab({lo.x, hi.y, lo.z}, {hi.x, hi.y + t, hi.z});                  // +y wall
        break;
      }
    }
  }
  return out;
}

}  // namespace sph
