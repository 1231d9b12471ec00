// The air's step (see air_grid.h for the stages and their sources).
#include "effects/air_grid.h"

#include <algorithm>
#include <cmath>

#include "effects/moist_air.h"
#include "io/byte_stream.h"

namespace sph {
namespace {

/// A hash of a lattice point and a time frame to [-1, 1] (integer mixing, no state).
float latticeValue(int inI, int inJ, int inK, int inFrame, int inComponent) {
  uint32_t h = uint32_t(inI) * 73856093u ^ uint32_t(inJ) * 19349663u ^ uint32_t(inK) * 83492791u ^
               uint32_t(inFrame) * 2654435761u ^ uint32_t(inComponent) * 40503u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return float(h & 0xffffu) / 32767.5f - 1.0f;
}

}  // namespace

AirGrid::AirGrid(Vec3 inOrigin, int inNx, int inNy, int inNz, float inCell, const Params& inParams) : m_p(inParams) {
  m_f.nx = inNx, m_f.ny = inNy, m_f.nz = inNz;
  m_f.origin = inOrigin;
  m_f.cell = inCell;
  const std::size_t n = m_f.cells();
  m_f.mist.assign(n, 0.0f);
  m_f.vapour.assign(n, 0.0f);
  m_f.temperature.assign(n, m_p.roomTemperature);
  m_f.solid.assign(n, 0);
  m_static.assign(n, 0);
  m_wasSolid.assign(n, 0);
  m_bv.assign(3 * n, 0.0f);
  m_drag.assign(4 * n, 0.0f);
  m_u.assign(std::size_t(inNx + 1) * inNy * inNz, 0.0f);
  m_v.assign(std::size_t(inNx) * (inNy + 1) * inNz, 0.0f);
  m_w.assign(std::size_t(inNx) * inNy * (inNz + 1), 0.0f);
  m_phi.assign(n, 0.0f);
  m_tmpU.assign(m_u.size(), 0.0f), m_tmpV.assign(m_v.size(), 0.0f), m_tmpW.assign(m_w.size(), 0.0f);
  m_ambient = m_p.humidity * moist_air::saturationDensity(m_p.roomTemperature);
}

void AirGrid::resetBoundary() {
  m_f.solid = m_static;
  std::fill(m_bv.begin(), m_bv.end(), 0.0f);
  for (std::size_t c : m_dragged) std::fill_n(m_drag.begin() + 4 * c, 4, 0.0f);
  m_dragged.clear();
}

void AirGrid::setBoundary(std::size_t inC, Vec3 inV) {
  m_f.solid[inC] = 1;
  m_bv[3 * inC] = inV.x, m_bv[3 * inC + 1] = inV.y, m_bv[3 * inC + 2] = inV.z;
}

void AirGrid::addDrag(std::size_t inC, Vec3 inV, float inWeight) {
  if (m_drag[4 * inC + 3] == 0.0f) m_dragged.push_back(inC);
  m_drag[4 * inC] += inV.x * inWeight;
  m_drag[4 * inC + 1] += inV.y * inWeight;
  m_drag[4 * inC + 2] += inV.z * inWeight;
  m_drag[4 * inC + 3] += inWeight;
}

std::size_t AirGrid::openCellNear(std::size_t inC) const {
  // Released at a surface whose cell the tea fills: the first open cell above (the vapour leaves
  // upwards), else an open neighbour; none (inside a spout): no cell.
  const std::size_t layer = std::size_t(m_f.nx) * m_f.ny;
  std::size_t c = inC;
  for (int up = 0; up < 4 && m_f.solid[c] && c + layer < m_f.cells(); ++up) c += layer;
  if (!m_f.solid[c]) return c;
  const int i = int(inC % std::size_t(m_f.nx)), j = int((inC / std::size_t(m_f.nx)) % std::size_t(m_f.ny)),
            k = int(inC / layer);
  for (int dk = 1; dk >= -1; --dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int a = i + di, b = j + dj, d = k + dk;
        if (a < 0 || b < 0 || d < 0 || a >= m_f.nx || b >= m_f.ny || d >= m_f.nz) continue;
        if (!m_f.solid[m_f.index(a, b, d)]) return m_f.index(a, b, d);
      }
  return kNoCell;
}

void AirGrid::deposit(std::size_t inC, double inVapour, double inHeat) {
  const double volume = double(m_f.cell) * m_f.cell * m_f.cell;
  m_f.vapour[inC] += static_cast<float>(inVapour / volume);
  m_f.temperature[inC] += static_cast<float>(inHeat / (moist_air::kAirDensity * moist_air::kAirHeatCapacity * volume));
}

bool AirGrid::filled(int i, int j, int k) const {
  if (i < 0 || j < 0 || k < 0 || i >= m_f.nx || j >= m_f.ny || k >= m_f.nz) return false;
  return m_f.solid[m_f.index(i, j, k)] != 0;
}

float AirGrid::sampleFace(const std::vector<float>& inF, int inNx, int inNy, int inNz, float inX, float inY, float inZ) const {
  // Every dimension is at least 2 (the grid has at least 2 cells per axis), so the cell (i, j, k) and its
  // far corner (i + 1, j + 1, k + 1) are inside.
  const float x = std::clamp(inX, 0.0f, float(inNx - 1)), y = std::clamp(inY, 0.0f, float(inNy - 1)),
              z = std::clamp(inZ, 0.0f, float(inNz - 1));
  const int i = std::min(int(x), inNx - 2), j = std::min(int(y), inNy - 2), k = std::min(int(z), inNz - 2);
  const float fx = x - float(i), fy = y - float(j), fz = z - float(k);
  const std::size_t sy = std::size_t(inNx), sz = std::size_t(inNx) * inNy;
  const float* p = inF.data() + std::size_t(i) + sy * j + sz * k;
  const float c00 = p[0] + (p[1] - p[0]) * fx, c10 = p[sy] + (p[sy + 1] - p[sy]) * fx;
  const float c01 = p[sz] + (p[sz + 1] - p[sz]) * fx, c11 = p[sz + sy] + (p[sz + sy + 1] - p[sz + sy]) * fx;
  const float c0 = c00 + (c10 - c00) * fy, c1 = c01 + (c11 - c01) * fy;
  return c0 + (c1 - c0) * fz;
}

void AirGrid::updateNoise(double inTime) {
  // The potential psi lives on a lattice of the noise's length, blended between time frames one eddy
  // turnover (length / speed) apart; the velocity is its curl by central differences at the lattice
  // points, interpolated trilinearly between them (divergence-free up to the interpolation).
  const float l = m_p.noiseScale, amplitude = m_p.noise * l;
  const double period = l / std::max(m_p.noise, 1e-4f);
  const double ft = inTime / period;
  const int frame = static_cast<int>(std::floor(ft));
  const float blend = static_cast<float>(ft - frame), sb = blend * blend * (3.0f - 2.0f * blend);
  auto psi = [&](int i, int j, int k, int c) {
    return amplitude * (latticeValue(i, j, k, frame, c) * (1.0f - sb) + latticeValue(i, j, k, frame + 1, c) * sb);
  };
  const Vec3 hi = m_f.origin + Vec3{float(m_f.nx), float(m_f.ny), float(m_f.nz)} * m_f.cell;
  m_noiseLo[0] = static_cast<int>(std::floor(m_f.origin.x / l)) - 1;
  m_noiseLo[1] = static_cast<int>(std::floor(m_f.origin.y / l)) - 1;
  m_noiseLo[2] = static_cast<int>(std::floor(m_f.origin.z / l)) - 1;
  m_noiseN[0] = static_cast<int>(std::ceil(hi.x / l)) + 2 - m_noiseLo[0];
  m_noiseN[1] = static_cast<int>(std::ceil(hi.y / l)) + 2 - m_noiseLo[1];
  m_noiseN[2] = static_cast<int>(std::ceil(hi.z / l)) + 2 - m_noiseLo[2];
  m_noise.resize(3 * std::size_t(m_noiseN[0]) * m_noiseN[1] * m_noiseN[2]);
  const float inv = 0.5f / l;
  std::size_t q = 0;
  for (int c = 0; c < m_noiseN[2]; ++c)
    for (int b = 0; b < m_noiseN[1]; ++b)
      for (int a = 0; a < m_noiseN[0]; ++a) {
        const int i = a + m_noiseLo[0], j = b + m_noiseLo[1], k = c + m_noiseLo[2];
        m_noise[q++] = (psi(i, j + 1, k, 2) - psi(i, j - 1, k, 2) - psi(i, j, k + 1, 1) + psi(i, j, k - 1, 1)) * inv;
        m_noise[q++] = (psi(i, j, k + 1, 0) - psi(i, j, k - 1, 0) - psi(i + 1, j, k, 2) + psi(i - 1, j, k, 2)) * inv;
        m_noise[q++] = (psi(i + 1, j, k, 1) - psi(i - 1, j, k, 1) - psi(i, j + 1, k, 0) + psi(i, j - 1, k, 0)) * inv;
      }
}

float AirGrid::curlNoise(Vec3 inP, int inComponent) const {
  const float l = m_p.noiseScale;
  const float x = inP.x / l - float(m_noiseLo[0]), y = inP.y / l - float(m_noiseLo[1]), z = inP.z / l - float(m_noiseLo[2]);
  const int i = std::clamp(static_cast<int>(x), 0, m_noiseN[0] - 2), j = std::clamp(static_cast<int>(y), 0, m_noiseN[1] - 2),
            k = std::clamp(static_cast<int>(z), 0, m_noiseN[2] - 2);
  const float fx = std::clamp(x - float(i), 0.0f, 1.0f), fy = std::clamp(y - float(j), 0.0f, 1.0f), fz = std::clamp(z - float(k), 0.0f, 1.0f);
  const std::size_t sx = 3, sy = 3 * std::size_t(m_noiseN[0]), sz = sy * std::size_t(m_noiseN[1]);
  const float* p = m_noise.data() + 3 * std::size_t(i) + sy * j + sz * k + inComponent;
  const float c00 = p[0] + (p[sx] - p[0]) * fx, c10 = p[sy] + (p[sy + sx] - p[sy]) * fx;
  const float c01 = p[sz] + (p[sz + sx] - p[sz]) * fx, c11 = p[sz + sy] + (p[sz + sy + sx] - p[sz + sy]) * fx;
  const float c0 = c00 + (c10 - c00) * fy, c1 = c01 + (c11 - c01) * fy;
  return c0 + (c1 - c0) * fz;
}

void AirGrid::relocateCovered() {
  const int nx = m_f.nx, ny = m_f.ny, nz = m_f.nz;
  const float room = m_p.roomTemperature;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = m_f.index(i, j, k);
        if (!m_f.solid[c] || m_wasSolid[c]) continue;
        // A solid (the moving pot) or the tea took this cell: its air goes to an open neighbour, above first.
        const int order[6][3] = {{0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, -1}};
        for (const auto& o : order) {
          const int a = i + o[0], b = j + o[1], d = k + o[2];
          if (a < 0 || b < 0 || d < 0 || a >= nx || b >= ny || d >= nz || filled(a, b, d)) continue;
          const std::size_t t = m_f.index(a, b, d);
          m_f.mist[t] += m_f.mist[c], m_f.vapour[t] += m_f.vapour[c];
          m_f.temperature[t] += m_f.temperature[c] - room;
          m_f.mist[c] = 0.0f, m_f.vapour[c] = 0.0f, m_f.temperature[c] = room;
          break;
        }
      }
  m_wasSolid = m_f.solid;
}

void AirGrid::advectVelocity(const TaskPool& inPool, float inDt) {
  const int nx = m_f.nx, ny = m_f.ny, nz = m_f.nz;
  const float inv = 1.0f / m_f.cell;
  // Each face's component is traced back along the velocity at the face (its own component exactly,
  // the other two interpolated) and sampled there (Stam 1999 sec. 3.1), in index space: three
  // interpolations per face.
  const float s = inDt * inv;
  inPool.parallelFor(static_cast<uint32_t>(nz + 1), 1, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    for (uint32_t kk = inBegin; kk < inEnd; ++kk) {
      const int k = int(kk);
      const float z = float(k);
      for (int j = 0; j < ny + 1; ++j)
        for (int i = 0; i < nx + 1; ++i) {
          const float x = float(i), y = float(j);
          if (j < ny && k < nz) {  // x-face at (i, j + 1/2, k + 1/2)
            const float vu = m_u[u(i, j, k)];
            const float vv = sampleFace(m_v, nx, ny + 1, nz, x - 0.5f, y + 0.5f, z);
            const float vw = sampleFace(m_w, nx, ny, nz + 1, x - 0.5f, y, z + 0.5f);
            m_tmpU[u(i, j, k)] = sampleFace(m_u, nx + 1, ny, nz, x - vu * s, y - vv * s, z - vw * s);
          }
          if (i < nx && k < nz) {  // y-face at (i + 1/2, j, k + 1/2)
            const float vv = m_v[v(i, j, k)];
            const float vu = sampleFace(m_u, nx + 1, ny, nz, x + 0.5f, y - 0.5f, z);
            const float vw = sampleFace(m_w, nx, ny, nz + 1, x, y - 0.5f, z + 0.5f);
            m_tmpV[v(i, j, k)] = sampleFace(m_v, nx, ny + 1, nz, x - vu * s, y - vv * s, z - vw * s);
          }
          if (i < nx && j < ny) {  // z-face at (i + 1/2, j + 1/2, k)
            const float vw = m_w[w(i, j, k)];
            const float vu = sampleFace(m_u, nx + 1, ny, nz, x + 0.5f, y, z - 0.5f);
            const float vv = sampleFace(m_v, nx, ny + 1, nz, x, y + 0.5f, z - 0.5f);
            m_tmpW[w(i, j, k)] = sampleFace(m_w, nx, ny, nz + 1, x - vu * s, y - vv * s, z - vw * s);
          }
        }
    }
  });
  m_u.swap(m_tmpU);
  m_v.swap(m_tmpV);
  m_w.swap(m_tmpW);
}

void AirGrid::addForces(const TaskPool& inPool, float inDt) {
  const int nx = m_f.nx, ny = m_f.ny, nz = m_f.nz;
  const std::size_t n = m_f.cells();
  const float h = m_f.cell, room = m_p.roomTemperature;
  // Per-cell work in z-slabs on the pool; every cell writes only itself.
  auto slabs = [&](int inCount, auto&& inFn) {
    inPool.parallelFor(static_cast<uint32_t>(inCount), 1, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
      for (uint32_t k = inBegin; k < inEnd; ++k) inFn(int(k));
    });
  };
  for (auto* a : {&m_cu, &m_cv, &m_cw, &m_ox, &m_oy, &m_oz, &m_om, &m_fx, &m_fy, &m_fz}) a->resize(n);
  // Buoyancy per cell (Boussinesq on the virtual temperature, e.g. Emanuel 1994 "Atmospheric convection"
  // eq. 4.3.6): b = (T - T0) / T0 + 0.608 q_v - q_l, with q the vapour's and the mist's mass fractions;
  // the acceleration is -g b. Then the cell-centre velocities.
  const Vec3 g = m_p.gravity;
  slabs(nz, [&](int k) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = m_f.index(i, j, k);
        const float b = (m_f.temperature[c] - room) / (room + moist_air::kKelvin) +
                        (0.608f * m_f.vapour[c] - m_f.mist[c]) / moist_air::kAirDensity;
        m_fx[c] = -g.x * b, m_fy[c] = -g.y * b, m_fz[c] = -g.z * b;
        m_cu[c] = 0.5f * (m_u[u(i, j, k)] + m_u[u(i + 1, j, k)]);
        m_cv[c] = 0.5f * (m_v[v(i, j, k)] + m_v[v(i, j + 1, k)]);
        m_cw[c] = 0.5f * (m_w[w(i, j, k)] + m_w[w(i, j, k + 1)]);
      }
  });
  // Vorticity confinement (Fedkiw et al. 2001 eq. 9-11): omega = curl u, N = grad|omega| / |grad|omega||,
  // f = eps h (N x omega), by central differences (one-sided at the grid's sides).
  const float eps = m_p.vorticity * h;
  if (eps > 0.0f) {
    auto at = [&](const std::vector<float>& inF, int i, int j, int k) {
      return inF[m_f.index(std::clamp(i, 0, nx - 1), std::clamp(j, 0, ny - 1), std::clamp(k, 0, nz - 1))];
    };
    const float inv2h = 0.5f / h;
    slabs(nz, [&](int k) {
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = m_f.index(i, j, k);
          m_ox[c] = ((at(m_cw, i, j + 1, k) - at(m_cw, i, j - 1, k)) - (at(m_cv, i, j, k + 1) - at(m_cv, i, j, k - 1))) * inv2h;
          m_oy[c] = ((at(m_cu, i, j, k + 1) - at(m_cu, i, j, k - 1)) - (at(m_cw, i + 1, j, k) - at(m_cw, i - 1, j, k))) * inv2h;
          m_oz[c] = ((at(m_cv, i + 1, j, k) - at(m_cv, i - 1, j, k)) - (at(m_cu, i, j + 1, k) - at(m_cu, i, j - 1, k))) * inv2h;
          m_om[c] = std::sqrt(m_ox[c] * m_ox[c] + m_oy[c] * m_oy[c] + m_oz[c] * m_oz[c]);
        }
    });
    slabs(nz, [&](int k) {
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = m_f.index(i, j, k);
          if (m_f.solid[c]) continue;
          float nxv = (at(m_om, i + 1, j, k) - at(m_om, i - 1, j, k)) * inv2h;
          float nyv = (at(m_om, i, j + 1, k) - at(m_om, i, j - 1, k)) * inv2h;
          float nzv = (at(m_om, i, j, k + 1) - at(m_om, i, j, k - 1)) * inv2h;
          const float len = std::sqrt(nxv * nxv + nyv * nyv + nzv * nzv);
          if (len < 1e-12f) continue;
          nxv /= len, nyv /= len, nzv /= len;
          m_fx[c] += eps * (nyv * m_oz[c] - nzv * m_oy[c]);
          m_fy[c] += eps * (nzv * m_ox[c] - nxv * m_oz[c]);
          m_fz[c] += eps * (nxv * m_oy[c] - nyv * m_ox[c]);
        }
    });
  }
  // Faces take the mean of their two cells' forces (one cell at the grid's sides).
  slabs(nz + 1, [&](int k) {
    const int kc = std::min(k, nz - 1), kb = std::max(k - 1, 0);
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        if (j < ny && k < nz) {
          const float a = m_fx[m_f.index(std::max(i - 1, 0), j, k)], c = m_fx[m_f.index(std::min(i, nx - 1), j, k)];
          m_u[u(i, j, k)] += 0.5f * (a + c) * inDt;
        }
        if (i < nx && k < nz) {
          const float a = m_fy[m_f.index(i, std::max(j - 1, 0), k)], c = m_fy[m_f.index(i, std::min(j, ny - 1), k)];
          m_v[v(i, j, k)] += 0.5f * (a + c) * inDt;
        }
        if (i < nx && j < ny) {
          const float a = m_fz[m_f.index(i, j, kb)], c = m_fz[m_f.index(i, j, kc)];
          m_w[w(i, j, k)] += 0.5f * (a + c) * inDt;
        }
      }
  });
  // Drag of the fluid in partly filled cells: each of the cell's faces moves towards the particles'
  // mean velocity by the weight (the filled share, at most 1).
  for (std::size_t c : m_dragged) {
    const int i = int(c % std::size_t(nx)), j = int((c / std::size_t(nx)) % std::size_t(ny)), k = int(c / (std::size_t(nx) * ny));
    const float wgt = m_drag[4 * c + 3];
    const float blend = 0.5f * std::min(wgt, 1.0f), inv = 1.0f / wgt;
    const float tx = m_drag[4 * c] * inv, ty = m_drag[4 * c + 1] * inv, tz = m_drag[4 * c + 2] * inv;
    for (std::size_t f : {u(i, j, k), u(i + 1, j, k)}) m_u[f] += blend * (tx - m_u[f]);
    for (std::size_t f : {v(i, j, k), v(i, j + 1, k)}) m_v[f] += blend * (ty - m_v[f]);
    for (std::size_t f : {w(i, j, k), w(i, j, k + 1)}) m_w[f] += blend * (tz - m_w[f]);
  }
}

void AirGrid::applyBoundary() {
  const int nx = m_f.nx, ny = m_f.ny, nz = m_f.nz;
  // A face of a filled cell moves with it (both filled: their mean).
  auto set = [&](float& ioF, bool inA, std::size_t inCa, bool inB, std::size_t inCb, int inAxis) {
    if (inA && inB) ioF = 0.5f * (m_bv[3 * inCa + inAxis] + m_bv[3 * inCb + inAxis]);
    else if (inA) ioF = m_bv[3 * inCa + inAxis];
    else if (inB) ioF = m_bv[3 * inCb + inAxis];
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const bool a = filled(i - 1, j, k), b = filled(i, j, k);
        if (a || b) set(m_u[u(i, j, k)], a, a ? m_f.index(i - 1, j, k) : 0, b, b ? m_f.index(i, j, k) : 0, 0);
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const bool a = filled(i, j - 1, k), b = filled(i, j, k);
        if (a || b) set(m_v[v(i, j, k)], a, a ? m_f.index(i, j - 1, k) : 0, b, b ? m_f.index(i, j, k) : 0, 1);
      }
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const bool a = filled(i, j, k - 1), b = filled(i, j, k);
        if (a || b) set(m_w[w(i, j, k)], a, a ? m_f.index(i, j, k - 1) : 0, b, b ? m_f.index(i, j, k) : 0, 2);
      }
}

void AirGrid::project(const TaskPool& inPool) {
  const int nx = m_f.nx, ny = m_f.ny, nz = m_f.nz;
  const std::size_t n = m_f.cells(), slab = std::size_t(nx) * ny;
  const auto& solid = m_f.solid;
  // The system is  A psi = -D: D the net outflow of an open cell's faces, A the graph Laplacian over open
  // cells (out of the grid psi = 0, counted on the diagonal; solids are walls, not counted). Per cell
  // the six neighbour weights (1: an open cell inside the grid) and the diagonal; the vectors are padded
  // by a slab on each side so that every neighbour load stays in bounds.
  m_b.assign(n, 0.0f);
  m_diag.assign(n, 0.0f);
  m_weights.assign(6 * n, 0.0f);
  const std::ptrdiff_t step[6] = {-1, 1, -std::ptrdiff_t(nx), std::ptrdiff_t(nx), -std::ptrdiff_t(slab), std::ptrdiff_t(slab)};
  inPool.parallelFor(static_cast<uint32_t>(nz), 1, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
  for (int k = int(inBegin); k < int(inEnd); ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = m_f.index(i, j, k);
        if (solid[c]) continue;
        m_b[c] = -(m_u[u(i + 1, j, k)] - m_u[u(i, j, k)] + m_v[v(i, j + 1, k)] - m_v[v(i, j, k)] + m_w[w(i, j, k + 1)] -
                   m_w[w(i, j, k)]);
        const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k}, {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
        for (int q = 0; q < 6; ++q) {
          const int a = nb[q][0], b = nb[q][1], d = nb[q][2];
          const bool outside = a < 0 || b < 0 || d < 0 || a >= nx || b >= ny || d >= nz;
          if (outside) m_diag[c] += 1.0f;
          else if (!solid[m_f.index(a, b, d)]) m_diag[c] += 1.0f, m_weights[6 * c + q] = 1.0f;
        }
      }
  });
  const std::size_t pad = slab;
  m_d.assign(n + 2 * pad, 0.0f);
  m_r.resize(n), m_z.resize(n), m_q.resize(n);
  float* d = m_d.data() + pad;
  std::vector<double> partial(nz);
  auto sum = [&]() {
    double s = 0.0;
    for (double p : partial) s += p;
    return s;
  };
  // Slab-parallel loops whose partial sums add in slab order: the same result on any thread count.
  auto slabs = [&](auto&& inFn) {
    inPool.parallelFor(static_cast<uint32_t>(nz), 1, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
      for (uint32_t k = inBegin; k < inEnd; ++k) partial[k] = inFn(k * slab, (k + 1) * slab);
    });
    return sum();
  };
  // q = A x over [a, b), returning d . q (x is d's padded storage or psi's).
  auto applyRange = [&](const float* inX, std::size_t inA, std::size_t inB, bool inDot) {
    double s = 0.0;
    for (std::size_t c = inA; c < inB; ++c) {
      const float* wgt = m_weights.data() + 6 * c;
      float y = m_diag[c] * inX[c];
      for (int q = 0; q < 6; ++q) y -= wgt[q] * inX[std::ptrdiff_t(c) + step[q]];
      m_q[c] = y;
      if (inDot) s += double(inX[c]) * y;
    }
    return s;
  };
  // Preconditioned conjugate gradients (Jacobi) from the last step's psi: the flow changes little per step.
  std::copy(m_phi.begin(), m_phi.end(), d);
  for (std::size_t c = 0; c < n; ++c)
    if (solid[c]) d[c] = 0.0f, m_phi[c] = 0.0f;
  double rz = slabs([&](std::size_t inA, std::size_t inB) {
    applyRange(d, inA, inB, false);
    double s = 0.0;
    for (std::size_t c = inA; c < inB; ++c) {
      m_r[c] = m_diag[c] > 0.0f ? m_b[c] - m_q[c] : 0.0f;
      m_z[c] = m_diag[c] > 0.0f ? m_r[c] / m_diag[c] : 0.0f;
      s += double(m_r[c]) * m_z[c];
    }
    return s;
  });
  const double bNorm = std::sqrt(slabs([&](std::size_t inA, std::size_t inB) {
    double s = 0.0;
    for (std::size_t c = inA; c < inB; ++c) s += double(m_b[c]) * m_b[c];
    return s;
  }));
  // Stop at a residual of 1e-2 of the divergence, or 1e-6 m/s per cell: the scalars' transport conserves
  // water whatever the residual, which only leaves the flow that slightly compressible.
  const double tolerance = std::max(1e-2 * bNorm, 1e-6 * std::sqrt(double(n)));
  std::copy(m_z.begin(), m_z.end(), d);
  int iterations = 0;
  double rr = 0.0;
  while (iterations < m_p.maxIterations) {
    const double dq = slabs([&](std::size_t inA, std::size_t inB) { return applyRange(d, inA, inB, true); });
    if (!(dq > 0.0)) break;
    const float alpha = static_cast<float>(rz / dq);
    std::vector<double> rrPart(nz);
    const double rzNew = slabs([&](std::size_t inA, std::size_t inB) {
      double s = 0.0, s2 = 0.0;
      for (std::size_t c = inA; c < inB; ++c) {
        m_phi[c] += alpha * d[c];
        m_r[c] -= alpha * m_q[c];
        m_z[c] = m_diag[c] > 0.0f ? m_r[c] / m_diag[c] : 0.0f;
        s += double(m_r[c]) * m_z[c];
        s2 += double(m_r[c]) * m_r[c];
      }
      rrPart[inA / slab] = s2;
      return s;
    });
    rr = 0.0;
    for (double p : rrPart) rr += p;
    ++iterations;
    if (std::sqrt(rr) <= tolerance) break;
    const float beta = static_cast<float>(rzNew / rz);
    rz = rzNew;
    inPool.parallelFor(static_cast<uint32_t>(nz), 1, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
      for (std::size_t c = inBegin * slab; c < inEnd * slab; ++c) d[c] = m_z[c] + beta * d[c];
    });
  }
  // u -= grad psi on every face with no filled cell beside it (psi = 0 beyond the grid's sides).
  auto psi = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return 0.0f;
    return m_phi[m_f.index(i, j, k)];
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i <= nx; ++i)
        if (!filled(i - 1, j, k) && !filled(i, j, k)) m_u[u(i, j, k)] -= psi(i, j, k) - psi(i - 1, j, k);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (!filled(i, j - 1, k) && !filled(i, j, k)) m_v[v(i, j, k)] -= psi(i, j, k) - psi(i, j - 1, k);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (!filled(i, j, k - 1) && !filled(i, j, k)) m_w[w(i, j, k)] -= psi(i, j, k) - psi(i, j, k - 1);
}

Vec3 AirGrid::transportVelocity(int i, int j, int k) const {
  const Vec3 vel{0.5f * (m_u[u(i, j, k)] + m_u[u(i + 1, j, k)]), 0.5f * (m_v[v(i, j, k)] + m_v[v(i, j + 1, k)]),
           0.5f * (m_w[w(i, j, k)] + m_w[w(i, j, k + 1)])};
  return vel;
}

void AirGrid::advectScalars(const TaskPool& inPool, float inDt) {
  const int nx = m_f.nx, ny = m_f.ny, nz = m_f.nz;
  const std::size_t n = m_f.cells();
  const float room = m_p.roomTemperature, h = m_f.cell;
  const double volume = double(h) * h * h;
  // What moves: cells with content (1e-4 of saturated room air's vapour, 1 mK); the rest is room air,
  // which the transport would only shuffle.
  auto carries = [&](std::size_t inC) {
    return !m_f.solid[inC] && (std::abs(m_f.vapour[inC]) >= 2e-6f || m_f.mist[inC] >= 1e-9f ||
                               std::abs(m_f.temperature[inC] - room) >= 1e-3f);
  };
  m_carries.resize(n);
  for (std::size_t c = 0; c < n; ++c) m_carries[c] = carries(c);
  // 1. Backward: each open cell traces its centre back over the step and takes trilinear weights of the
  //    eight cells there (Stam 1999's semi-Lagrangian step), kept only for cells that carry something.
  m_sources.assign(8 * n, kNoSource);
  m_weightsSL.assign(8 * n, 0.0f);
  m_velocity.resize(3 * n);
  inPool.parallelFor(static_cast<uint32_t>(nz), 1, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    for (int k = int(inBegin); k < int(inEnd); ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = m_f.index(i, j, k);
          if (m_f.solid[c]) continue;
          const Vec3 vel = transportVelocity(i, j, k);
          m_velocity[3 * c] = vel.x, m_velocity[3 * c + 1] = vel.y, m_velocity[3 * c + 2] = vel.z;
          const float x = float(i) - vel.x * inDt / h, y = float(j) - vel.y * inDt / h, z = float(k) - vel.z * inDt / h;
          const int a0 = static_cast<int>(std::floor(x)), b0 = static_cast<int>(std::floor(y)), c0 = static_cast<int>(std::floor(z));
          const float fx = x - float(a0), fy = y - float(b0), fz = z - float(c0);
          for (int corner = 0; corner < 8; ++corner) {
            const int a = a0 + (corner & 1), b = b0 + ((corner >> 1) & 1), d = c0 + (corner >> 2);
            if (a < 0 || b < 0 || d < 0 || a >= nx || b >= ny || d >= nz) continue;  // room air flows in
            const std::size_t src = m_f.index(a, b, d);
            if (!m_carries[src]) continue;
            m_sources[8 * c + corner] = static_cast<uint32_t>(src);
            m_weightsSL[8 * c + corner] = ((corner & 1) ? fx : 1.0f - fx) * (((corner >> 1) & 1) ? fy : 1.0f - fy) *
                                          ((corner >> 2) ? fz : 1.0f - fz);
          }
        }
  });
  // 2. How much of each source the cells took, S_i. Content is conserved by giving each source out in
  //    shares w_ij / max(S_i, 1), so that all of it is given out, and never more (Lentine, Aanjaneya &
  //    Fedkiw 2011, "Mass and momentum conservation for fluid simulation", sec. 4, whose normalisation
  //    by S_i alone would pile a source that few cells take into those few); what is left, (1 - S_i) of
  //    it, goes forwards along the velocity (3). The sums run in two fixed halves of the targets, added
  //    in order: the same on any thread count.
  m_taken.assign(2 * n, 0.0f);
  inPool.parallelFor(2, 1, [&](uint32_t inHalf, uint32_t, uint32_t, uint32_t) {
    float* taken = m_taken.data() + inHalf * n;
    for (std::size_t q = inHalf * 4 * n; q < (inHalf + 1) * 4 * n; ++q)
      if (m_sources[q] != kNoSource) taken[m_sources[q]] += m_weightsSL[q];
  });
  for (std::size_t c = 0; c < n; ++c) m_taken[c] += m_taken[n + c];
  m_s0.assign(n, 0.0f), m_s1.assign(n, 0.0f), m_s2.assign(n, 0.0f);
  inPool.parallelFor(static_cast<uint32_t>(nz), 1, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    for (std::size_t c = inBegin * std::size_t(nx) * ny; c < inEnd * std::size_t(nx) * ny; ++c) {
      // Solids and cells without content keep theirs.
      if (!m_carries[c]) m_s0[c] = m_f.vapour[c], m_s1[c] = m_f.mist[c], m_s2[c] = m_f.temperature[c] - room;
      if (m_f.solid[c]) continue;
      float q0 = 0.0f, q1 = 0.0f, q2 = 0.0f;
      for (int corner = 0; corner < 8; ++corner) {
        const uint32_t src = m_sources[8 * c + corner];
        if (src == kNoSource) continue;
        const float share = m_weightsSL[8 * c + corner] / std::max(m_taken[src], 1.0f);
        q0 += share * m_f.vapour[src], q1 += share * m_f.mist[src], q2 += share * (m_f.temperature[src] - room);
      }
      m_s0[c] += q0, m_s1[c] += q1, m_s2[c] += q2;
    }
  });
  // 3. Forwards, what no cell took: split trilinearly over the eight cells where the velocity carries
  //    it; a solid's share stays, and what lands beyond the grid has left it.
  double left = 0.0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = m_f.index(i, j, k);
        if (!m_carries[c] || m_taken[c] >= 1.0f) continue;
        const float keep = 1.0f - m_taken[c];
        const float q0 = keep * m_f.vapour[c], q1 = keep * m_f.mist[c], q2 = keep * (m_f.temperature[c] - room);
        const Vec3 vel{m_velocity[3 * c], m_velocity[3 * c + 1], m_velocity[3 * c + 2]};
        const float x = float(i) + vel.x * inDt / h, y = float(j) + vel.y * inDt / h, z = float(k) + vel.z * inDt / h;
        const int a0 = static_cast<int>(std::floor(x)), b0 = static_cast<int>(std::floor(y)), c0 = static_cast<int>(std::floor(z));
        const float fx = x - float(a0), fy = y - float(b0), fz = z - float(c0);
        for (int corner = 0; corner < 8; ++corner) {
          const int a = a0 + (corner & 1), b = b0 + ((corner >> 1) & 1), d = c0 + (corner >> 2);
          const float wgt = ((corner & 1) ? fx : 1.0f - fx) * (((corner >> 1) & 1) ? fy : 1.0f - fy) * ((corner >> 2) ? fz : 1.0f - fz);
          if (wgt == 0.0f) continue;
          if (a < 0 || b < 0 || d < 0 || a >= nx || b >= ny || d >= nz) {
            left += double(wgt) * (double(q0) + q1) * volume;
            continue;
          }
          std::size_t t = m_f.index(a, b, d);
          if (m_f.solid[t]) t = c;
          m_s0[t] += wgt * q0, m_s1[t] += wgt * q1, m_s2[t] += wgt * q2;
        }
      }
  m_f.vapour.swap(m_s0);
  m_f.mist.swap(m_s1);
  for (std::size_t c = 0; c < n; ++c) m_f.temperature[c] = room + m_s2[c];
  m_f.leftGrid += left;
}

void AirGrid::adjustSaturation() {
  const float lOverCp = 1.0f / (moist_air::kAirDensity * moist_air::kAirHeatCapacity);
  for (std::size_t c = 0; c < m_f.cells(); ++c) {
    if (m_f.solid[c]) continue;
    const float t = m_f.temperature[c];
    const float sat = moist_air::saturationDensity(t);
    const float vap = m_ambient + m_f.vapour[c];
    // d rho_sat / dT of the Magnus form over the ideal gas; one Newton step on
    // vap - dm = rho_sat(T + L dm / (rho_a c_p)).
    const float dsat = sat * (17.625f * 243.04f / ((t + 243.04f) * (t + 243.04f)) - 1.0f / (t + moist_air::kKelvin));
    const float latent = moist_air::latentHeat(t) * lOverCp;
    float dm = (vap - sat) / (1.0f + latent * dsat);
    dm = std::max(dm, -m_f.mist[c]);
    if (dm == 0.0f) continue;
    m_f.mist[c] += dm;
    m_f.vapour[c] -= dm;
    m_f.temperature[c] += latent * dm;
  }
}

void AirGrid::save(ByteWriter& ioW) const {
  auto put = [&](const auto& inV) {
    ioW.put<uint64_t>(inV.size());
    ioW.putBytes(inV.data(), inV.size() * sizeof(inV[0]));
  };
  ioW.put(m_f.time);
  ioW.put(m_f.steps);
  ioW.put(m_f.released);
  ioW.put(m_f.leftGrid);
  ioW.put(m_noiseTime);
  for (const auto* f : {&m_f.mist, &m_f.vapour, &m_f.temperature, &m_u, &m_v, &m_w, &m_phi}) put(*f);
  put(m_f.solid);
}

bool AirGrid::load(ByteReader& ioR) {
  auto get = [&](auto& outV, std::size_t inSize) {
    uint64_t n = 0;
    if (!ioR.get(n) || n != inSize) return false;
    outV.resize(n);
    return ioR.getBytes(outV.data(), n * sizeof(outV[0]));
  };
  AirField f = m_f;
  std::vector<float> u, v, w, phi;
  double noiseTime = -1.0;
  bool ok = ioR.get(f.time) && ioR.get(f.steps) && ioR.get(f.released) && ioR.get(f.leftGrid) && ioR.get(noiseTime);
  const std::size_t n = m_f.cells();
  ok = ok && get(f.mist, n) && get(f.vapour, n) && get(f.temperature, n) && get(u, m_u.size()) && get(v, m_v.size()) &&
       get(w, m_w.size()) && get(phi, n) && get(f.solid, n);
  if (!ok || !std::isfinite(f.time) || !std::isfinite(noiseTime) || !std::isfinite(f.released) || !std::isfinite(f.leftGrid)) return false;
  for (const auto* a : {&f.mist, &f.vapour, &f.temperature, &u, &v, &w, &phi})
    if (!std::all_of(a->begin(), a->end(), [](float inX) { return std::isfinite(inX); })) return false;
  m_f = std::move(f);
  m_u = std::move(u), m_v = std::move(v), m_w = std::move(w), m_phi = std::move(phi);
  m_wasSolid = m_f.solid;
  m_noiseTime = noiseTime;
  return true;
}

void AirGrid::addNoise(const TaskPool& inPool, double inTime) {
  // The curl noise joins the flow as its change since the last step, before the projection: the flow
  // then carries it (and it decays as the flow mixes it), and the projection keeps it out of the solids,
  // which Bridson et al. do by ramping the potential to zero at them (sec. 2.3). Added directly to the
  // transport instead, its flow into the walls piled vapour and heat into the cells along them.
  if (m_p.noise <= 0.0f) return;
  const int nx = m_f.nx, ny = m_f.ny, nz = m_f.nz;
  const float h = m_f.cell;
  const Vec3 o = m_f.origin;
  // The lattice's change since the last step (its whole value at the first), then one interpolation per face.
  if (m_noiseTime >= 0.0) {
    updateNoise(m_noiseTime);
    m_noisePrevious.swap(m_noise);
  } else {
    m_noisePrevious.clear();
  }
  updateNoise(inTime);
  if (m_noisePrevious.size() == m_noise.size())
    for (std::size_t q = 0; q < m_noise.size(); ++q) m_noise[q] -= m_noisePrevious[q];
  inPool.parallelFor(static_cast<uint32_t>(nz + 1), 1, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    for (int k = int(inBegin); k < int(inEnd); ++k)
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
          const float x = o.x + float(i) * h, y = o.y + float(j) * h, z = o.z + float(k) * h;
          if (j < ny && k < nz) m_u[u(i, j, k)] += curlNoise({x, y + 0.5f * h, z + 0.5f * h}, 0);
          if (i < nx && k < nz) m_v[v(i, j, k)] += curlNoise({x + 0.5f * h, y, z + 0.5f * h}, 1);
          if (i < nx && j < ny) m_w[w(i, j, k)] += curlNoise({x + 0.5f * h, y + 0.5f * h, z}, 2);
        }
  });
  m_noiseTime = inTime;
}

void AirGrid::step(const TaskPool& inPool, float inDt, double inTime) {
  relocateCovered();
  advectVelocity(inPool, inDt);
  addForces(inPool, inDt);
  addNoise(inPool, inTime);
  applyBoundary();
  project(inPool);
  advectScalars(inPool, inDt);
  adjustSaturation();
  m_f.time = inTime;
  ++m_f.steps;
}

}  // namespace sph
