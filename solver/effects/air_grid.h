// AirGrid: the room's air over a box of cells, as stable fluids (Stam 1999, "Stable fluids", SIGGRAPH)
// with vorticity confinement (Fedkiw, Stam & Jensen 2001, "Visual simulation of smoke", SIGGRAPH, eq. 9-11),
// carrying water vapour, mist and heat. One step, at the steam effect's own rate:
//
//   1. content of cells a solid moved into goes to the cell above
//   2. velocity: semi-Lagrangian advection, each face traced back along its own velocity (Stam 1999
//      sec. 3.1)
//   3. forces: buoyancy of warm, moist air and the weight of its mist (Boussinesq, on the virtual
//      temperature), vorticity confinement, and the drag of fluid particles in partly filled cells; then
//      curl-noise detail (Bridson, Hourihan & Nordenstam 2007, "Curl-noise for procedural fluid flow")
//      for the scales the grid cannot hold, as its change since the last step
//   4. boundaries: faces of solid cells take their velocity (the pot pushes the air)
//   5. projection: the pressure Poisson equation by conjugate gradients with a Jacobi preconditioner,
//      warm-started from the last step; the grid's sides are open (pressure 0), solids are walls
//   6. vapour, mist and heat move by a conservative semi-Lagrangian step (after Lentine, Aanjaneya &
//      Fedkiw 2011): each cell takes from where its centre came from, every source gives out all it has
//      and never more, and what no cell takes moves forwards; water is conserved exactly, and what leaves
//      the grid's sides is counted.
//   7. saturation adjustment: vapour above saturation at the cell's temperature condenses into mist and
//      mist below it evaporates, with the latent heat, in one linearised step
//
// MAC layout: x-velocities on the faces normal to x, (nx + 1) ny nz of them, likewise y and z; scalars at
// cell centres, index i + nx (j + ny k).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/parallel.h"
#include "sph/air_field.h"

namespace sph {

class ByteReader;
class ByteWriter;

class AirGrid {
 public:
  struct Params {
    float roomTemperature = 20.0f;  ///< [deg C]
    float humidity = 0.5f;          ///< relative, of the room
    Vec3 gravity{0, 0, -9.81f};
    float vorticity = 0.6f;         ///< confinement strength epsilon (Fedkiw et al. 2001 eq. 11)
    float noise = 0.02f;            ///< curl-noise speed [m/s]
    float noiseScale = 0.02f;       ///< curl-noise length [m]
    int maxIterations = 60;         ///< of the pressure solve
  };

  AirGrid(Vec3 inOrigin, int inNx, int inNy, int inNz, float inCell, const Params& inParams);

  AirField& field() { return m_f; }
  const AirField& field() const { return m_f; }
  const Params& params() const { return m_p; }

  /// Cells that no solid ever leaves (set once).
  void setStatic(std::span<const uint8_t> inSolid) { m_static.assign(inSolid.begin(), inSolid.end()); }
  /// Starts a step's boundary: the static solids, no moving ones, no drag.
  void resetBoundary();
  /// Cell c is filled by a solid moving at inV.
  void setBoundary(std::size_t inC, Vec3 inV);
  /// Fluid particles at inV pull the air of cell c towards their velocity with weight w in [0, 1].
  void addDrag(std::size_t inC, Vec3 inV, float inWeight);
  /// The open cell that stands for cell c's air: c itself, the first open cell above it (within four),
  /// an open neighbour, or kNoCell.
  std::size_t openCellNear(std::size_t inC) const;
  static constexpr std::size_t kNoCell = ~std::size_t(0);
  /// The tea's vapour [kg] and heat [J] enter open cell c.
  void deposit(std::size_t inC, double inVapour, double inHeat);
  /// Vapour density of the room's humidity [kg/m^3] (the grid's vapour is what lies above it).
  float ambientVapour() const { return m_ambient; }
  /// The step above over inDt seconds, ending at time inTime.
  void step(const TaskPool& inPool, float inDt, double inTime);

  /// The whole state, for checkpoints; load() checks sizes and finiteness and changes nothing on failure.
  void save(ByteWriter& ioW) const;
  /// An upper bound of what save() writes [bytes].
  std::size_t saveSize() const { return 256 + 17 * m_f.cells() + 4 * (m_u.size() + m_v.size() + m_w.size()); }
  bool load(ByteReader& ioR);

 private:
  std::size_t u(int i, int j, int k) const { return std::size_t(i) + std::size_t(m_f.nx + 1) * (j + std::size_t(m_f.ny) * k); }
  std::size_t v(int i, int j, int k) const { return std::size_t(i) + std::size_t(m_f.nx) * (j + std::size_t(m_f.ny + 1) * k); }
  std::size_t w(int i, int j, int k) const { return std::size_t(i) + std::size_t(m_f.nx) * (j + std::size_t(m_f.ny) * k); }
  bool filled(int i, int j, int k) const;
  /// A staggered component at index-space coordinates, trilinear (clamped at the grid's sides).
  float sampleFace(const std::vector<float>& inF, int inNx, int inNy, int inNz, float inX, float inY, float inZ) const;
  /// The curl-noise velocity on its lattice for time t, and one component of m_noise at a point.
  void updateNoise(double inTime);
  float curlNoise(Vec3 inP, int inComponent) const;
  void relocateCovered();
  void advectVelocity(const TaskPool& inPool, float inDt);
  void addForces(const TaskPool& inPool, float inDt);
  void addNoise(const TaskPool& inPool, double inTime);
  void applyBoundary();
  void project(const TaskPool& inPool);
  void advectScalars(const TaskPool& inPool, float inDt);
  /// The velocity that carries the scalars out of cell (i, j, k): the mean of its faces.
  Vec3 transportVelocity(int i, int j, int k) const;
  void adjustSaturation();

  AirField m_f;
  Params m_p;
  float m_ambient;  ///< vapour density of the room's humidity [kg/m^3]
  std::vector<float> m_u, m_v, m_w, m_phi;
  std::vector<uint8_t> m_static, m_wasSolid;
  std::vector<float> m_bv;                 ///< boundary velocity per cell, 3 floats
  std::vector<float> m_drag;               ///< per cell: weight-summed velocity (3) and weight
  std::vector<std::size_t> m_dragged;      ///< the cells with drag this step
  std::vector<float> m_cu, m_cv, m_cw, m_ox, m_oy, m_oz, m_om, m_fx, m_fy, m_fz;  ///< the forces' scratch
  std::vector<float> m_tmpU, m_tmpV, m_tmpW, m_r, m_z, m_d, m_q, m_b, m_diag, m_weights;  ///< the solve's scratch
  std::vector<float> m_s0, m_s1, m_s2;    ///< the transported scalars
  std::vector<uint8_t> m_carries;          ///< the transport's scratch: which cells carry content,
  std::vector<uint32_t> m_sources;         ///< each cell's eight sources of the backward step,
  static constexpr uint32_t kNoSource = ~0u;
  std::vector<float> m_weightsSL, m_taken; ///< their weights, and how much of each source was taken,
  std::vector<float> m_velocity;           ///< and each cell's transport velocity
  std::vector<float> m_noise, m_noisePrevious;  ///< curl-noise velocity per lattice point, 3 floats
  int m_noiseLo[3] = {0, 0, 0}, m_noiseN[3] = {2, 2, 2};
  double m_noiseTime = -1.0;   ///< the time of the noise the flow holds (-1: none yet)
};

}  // namespace sph
