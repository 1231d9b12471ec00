// Surface tension of Akinci, Akinci & Teschner 2013 (see surface_tension_akinci2013.h): one neighbour walk
// for the normals, one for the forces; both over the step's pair list where it has one.
#include "effects/surface_tension_akinci2013.h"

#include <cmath>
#include <numbers>

#include "grid/cell_gather.h"
#include "grid/pair_list.h"

namespace sph {

SurfaceTensionAkinci2013::SurfaceTensionAkinci2013(float inSigma, const EffectSetup& inSetup)
    : m_sigma(inSigma),
      m_rho0(inSetup.scene.fluid.restDensity),
      m_spacing(inSetup.scene.fluid.spacing),
      m_store(inSetup.store) {
  m_gamma = inSigma / (kLambda * m_rho0 * m_rho0 * inSetup.h * inSetup.h);
  m_n[0] = m_store.addColumn("st_nx", ColumnKind::Float, Persistence::Scratch);
  m_n[1] = m_store.addColumn("st_ny", ColumnKind::Float, Persistence::Scratch);
  m_n[2] = m_store.addColumn("st_nz", ColumnKind::Float, Persistence::Scratch);
}

float SurfaceTensionAkinci2013::maxTimeStep(float) const {
  // Brackbill et al. 1992 eq. (61): the capillary wave of the shortest resolved length, s.
  if (m_sigma <= 0.0f) return 1e30f;
  return std::sqrt(m_rho0 * m_spacing * m_spacing * m_spacing / (2.0f * std::numbers::pi_v<float> * m_sigma));
}

void SurfaceTensionAkinci2013::apply(const EffectContext& inCtx) {
  if (m_sigma <= 0.0f || inCtx.view.n == 0) return;
  const PairList* list = inCtx.neighbours.pairList.pairs;
  withKernel(inCtx.kernel, inCtx.h, [&](const auto& inK) {
    // Both walks over the step's pair list where it has one with its distances (a DFSPH step, which
    // stores them because needs() asks), else over the cells.
    if (list && list->distances) {
      listedNormals(inCtx, *list);
      listedForces(inCtx, *list, inK);
    } else {
      normals(inCtx, inK);
      forces(inCtx);
    }
  });
}

void SurfaceTensionAkinci2013::listedNormals(const EffectContext& inCtx, const PairList& inList) {
  // n_i = h sum_j G_ij / rho_j with the list's G_ij = m_j grad W_ij.
  using F = simd::FloatP;
  const FluidView& v = inCtx.view;
  float* nx = m_store.floats(m_n[0]);
  float* ny = m_store.floats(m_n[1]);
  float* nz = m_store.floats(m_n[2]);
  const float scale = inCtx.h * inList.gStep;
  // The force walk's records, (nx, ny, nz, rho) in 16 bytes, so one load per neighbour fetches them.
  m_normalRho.resize(4 * std::size_t(v.n));
  float* nr = m_normalRho.data();
  inCtx.pool.parallelFor(v.n, kListBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    const PairBlock& pairs = inList.blocks[inBegin / kPassBlock];
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      F gx(0.0f), gy(0.0f), gz(0.0f);
      forEachPair<F>(pairs, inList.begin[i], inList.end[i], [&](const int32_t* inJ, F inGx, F inGy, F inGz) {
        const F invRho = F(1.0f) / simd::loadLanes(v.rho, inJ, F{});
        gx = simd::fma(inGx, invRho, gx);
        gy = simd::fma(inGy, invRho, gy);
        gz = simd::fma(inGz, invRho, gz);
      });
      nx[i] = scale * simd::reduceAdd(gx), ny[i] = scale * simd::reduceAdd(gy), nz[i] = scale * simd::reduceAdd(gz);
      float* b = nr + 4 * std::size_t(i);
      b[0] = nx[i], b[1] = ny[i], b[2] = nz[i], b[3] = v.rho[i];
    }
  });
}

template <class K>
void SurfaceTensionAkinci2013::listedForces(const EffectContext& inCtx, const PairList& inList, const K& inK) {
  // The list's G_ij = m_j W'(r) x_ij / r gives the cohesion's m_j C(r) x_ij / r as G_ij C(r) / W'(r):
  // the neighbour's mass and direction without its position (W' < 0 on (0, h), so the ratio is finite).
  using F = simd::FloatP;
  constexpr int W = simd::Traits<F>::kWidth;
  const FluidView& v = inCtx.view;
  const float h = inCtx.h, invH = 1.0f / h;
  const float cScale = 32.0f / (std::numbers::pi_v<float> * h * h * h);
  const float gamma = m_gamma, twoRho0 = 2.0f * m_rho0, tiny = 1e-6f * h, cg = cScale * inList.gStep;
  const float* nr = m_normalRho.data();
  inCtx.pool.parallelFor(v.n, kListBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    const PairBlock& pairs = inList.blocks[inBegin / kPassBlock];
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      const float* b = nr + 4 * std::size_t(i);
      const F nxi(b[0]), nyi(b[1]), nzi(b[2]), rhoi(b[3]);
      F ax(0.0f), ay(0.0f), az(0.0f);
      for (uint32_t k = inList.begin[i]; k < inList.end[i]; k += W) {
        F nxj, nyj, nzj, rhoj;
        simd::loadXyzwLanes(nr, pairs.j.data() + k, nxj, nyj, nzj, rhoj);
        const F r = simd::load<F>(pairs.r.data() + k);
        // The padding pairs (i, i) are at r = 0 and add neither term; a pair at r = h (W' = 0 and C = 0)
        // adds no cohesion.
        const auto pair = r > F(tiny);
        const F kij = simd::select(pair, F(twoRho0) / (rhoi + rhoj), F(0.0f));
        const F dw = inK.dwdr(r);
        const auto pulls = pair & (dw < F(0.0f));
        const F coh = simd::select(pulls, kij * F(cg) * cohesionShape(r * F(invH)) / simd::select(pulls, dw, F(-1.0f)), F(0.0f));
        ax = simd::fma(coh, simd::loadFixed16(pairs.gx.data() + k, F{}), simd::fma(kij, nxi - nxj, ax));
        ay = simd::fma(coh, simd::loadFixed16(pairs.gy.data() + k, F{}), simd::fma(kij, nyi - nyj, ay));
        az = simd::fma(coh, simd::loadFixed16(pairs.gz.data() + k, F{}), simd::fma(kij, nzi - nzj, az));
      }
      v.ax[i] -= gamma * simd::reduceAdd(ax);
      v.ay[i] -= gamma * simd::reduceAdd(ay);
      v.az[i] -= gamma * simd::reduceAdd(az);
    }
  });
}

template <class K>
void SurfaceTensionAkinci2013::normals(const EffectContext& inCtx, const K& inK) {
  using F = simd::FloatW;
  const FluidView& v = inCtx.view;
  float* nx = m_store.floats(m_n[0]);
  float* ny = m_store.floats(m_n[1]);
  float* nz = m_store.floats(m_n[2]);
  const float h = inCtx.h;
  // n_i = h sum_j V_j grad W_ij (Akinci 2013 eq. 5): zero inside, about 1 / 2 at a flat free surface,
  // pointing into the fluid.
  inCtx.pool.parallelFor(v.n, kPassBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    CellGather<F, 1> gather(inCtx.neighbours.grid, v.x, v.y, v.z, {v.vol});
    for (uint32_t i = inBegin; i < inEnd;) {
      const uint32_t groupEnd = gather.gather(i, inEnd);
      for (; i < groupEnd; ++i) {
        F gx(0.0f), gy(0.0f), gz(0.0f);
        gather.forEachChunk(v.x[i], v.y[i], v.z[i], [&](uint32_t inJ, auto inMask, F inDx, F inDy, F inDz, F inR2) {
          const F g = simd::select(inMask, simd::load<F>(gather.col(0) + inJ) * inK.gradScale(simd::sqrt(inR2)), F(0.0f));
          gx = simd::fma(g, inDx, gx);
          gy = simd::fma(g, inDy, gy);
          gz = simd::fma(g, inDz, gz);
        });
        nx[i] = h * simd::reduceAdd(gx);
        ny[i] = h * simd::reduceAdd(gy);
        nz[i] = h * simd::reduceAdd(gz);
      }
    }
  });
}

void SurfaceTensionAkinci2013::forces(const EffectContext& inCtx) {
  using F = simd::FloatW;
  const FluidView& v = inCtx.view;
  const float* nx = m_store.floats(m_n[0]);
  const float* ny = m_store.floats(m_n[1]);
  const float* nz = m_store.floats(m_n[2]);
  const float h = inCtx.h, invH = 1.0f / h;
  // Akinci 2013 eq. (2): C = 32 / (pi h^3) cohesionShape(r / h).
  const float cScale = 32.0f / (std::numbers::pi_v<float> * h * h * h);
  const float gamma = m_gamma, twoRho0 = 2.0f * m_rho0, tiny2 = 1e-12f * h * h;
  inCtx.pool.parallelFor(v.n, kPassBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    CellGather<F, 5> gather(inCtx.neighbours.grid, v.x, v.y, v.z, {v.m, v.rho, nx, ny, nz});
    for (uint32_t i = inBegin; i < inEnd;) {
      const uint32_t groupEnd = gather.gather(i, inEnd);
      for (; i < groupEnd; ++i) {
        const F rhoi(v.rho[i]), nxi(nx[i]), nyi(ny[i]), nzi(nz[i]);
        F ax(0.0f), ay(0.0f), az(0.0f);
        gather.forEachChunk(v.x[i], v.y[i], v.z[i], [&](uint32_t inJ, auto inMask, F inDx, F inDy, F inDz, F inR2) {
          const auto pair = inMask & (inR2 > F(tiny2));
          const F r = simd::sqrt(simd::max(inR2, F(tiny2)));
          const F c = F(cScale) * cohesionShape(r * F(invH));
          const F k = F(twoRho0) / (rhoi + simd::load<F>(gather.col(1) + inJ));
          // Cohesion along x_ij / r, and the curvature term (n_i - n_j); the self pair adds neither.
          const F coh = simd::select(pair, k * simd::load<F>(gather.col(0) + inJ) * c / r, F(0.0f));
          const F kc = simd::select(pair, k, F(0.0f));
          ax = simd::fma(coh, inDx, simd::fma(kc, nxi - simd::load<F>(gather.col(2) + inJ), ax));
          ay = simd::fma(coh, inDy, simd::fma(kc, nyi - simd::load<F>(gather.col(3) + inJ), ay));
          az = simd::fma(coh, inDz, simd::fma(kc, nzi - simd::load<F>(gather.col(4) + inJ), az));
        });
        v.ax[i] -= gamma * simd::reduceAdd(ax);
        v.ay[i] -= gamma * simd::reduceAdd(ay);
        v.az[i] -= gamma * simd::reduceAdd(az);
      }
    }
  });
}

Result<std::unique_ptr<Effect>> makeSurfaceTensionAkinci2013(const std::vector<float>& inValues, const EffectSetup& inSetup) {
  return std::unique_ptr<Effect>(std::make_unique<SurfaceTensionAkinci2013>(inValues.at(0), inSetup));
}

}  // namespace sph
