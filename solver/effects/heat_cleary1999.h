// Heat in the fluid (effect "heat"): a temperature per particle, carried with it, and three exchanges.
//
//   conduction   between particles, Cleary & Monaghan 1999 ("Conduction modelling using smoothed particle
//                hydrodynamics", J. Comput. Phys. 148, eq. 12 with the harmonic mean of eq. 13):
//                  c dT_i/dt = sum_j (4 m_j / (rho_i rho_j)) (k_i k_j / (k_i + k_j)) (T_i - T_j)
//                              x_ij . grad_i W_ij / (r_ij^2 + eta^2),   eta^2 = 0.01 h^2;
//                each pair's term is antisymmetric, so the fluid's heat is conserved to rounding.
//   the air      at the free surface, Newton's convection h_c A (T - T_air) plus evaporation: the vapour
//                flux h_m A (rho_sat(T) - rho_v,air) with h_m from h_c by the Chilton-Colburn analogy,
//                carrying its latent heat (effects/moist_air.h), with the room's air (scene `air`). With
//                steam listed the steam effect makes this exchange instead, with its grid's air over each
//                particle (effects/steam_stam1999.cpp), from the areas this effect leaves in the
//                "surface_area" column.
//   the solids   each collider with a heat capacity is one lumped body at its own temperature; the heat
//                crosses the particle's clearance d through the fluid and a surface layer of the solid,
//                U = 1 / (d / k + (s/2) / k_wall), and warms the body.
//
// Surface and contact areas come from the kernel, without classifying particles: the fluid's colour
// gradient plus the walls' fraction gradient, A_i = V_i |sum_j V_j grad W_ij + grad Phi_i| / kappa_air, is
// zero inside the fluid and at wetted walls (the wall term completes the kernel there) and integrates to
// the free surface's area; a wall's share is A_ib = V_i |Phi_b'(d)| / kappa_wall. The kappas are those
// sums over a flat lattice surface per unit area, computed once from the kernel and the spacing, so both
// are exact for the lattice a scene starts from.
//
// Heat changes over seconds, the fluid's step over milliseconds: the effect keeps its own clock (the
// `interval` parameter) and steps by the time since its last step, sub-stepping conduction at Cleary &
// Monaghan's explicit limit dt <= 0.1 rho c h^2 / k when a conductivity asks for it.
#pragma once

#include <vector>

#include "effects/effect.h"
#include "effects/own_clock.h"

namespace sph {

/// The heat effect (see above). Tests and tools read its ledger.
class HeatCleary1999 final : public Effect {
 public:
  struct Params {
    float conductivity = 0.67f;   ///< k [W/(m K)], water at 80 deg C
    float heatCapacity = 4190.0f; ///< c [J/(kg K)]
    float convection = 10.0f;     ///< h_c [W/(m^2 K)] to the air above the free surface
    float evaporation = 1.0f;     ///< factor on the evaporative flux (0: none)
    float interval = 1.0f / 30.0f;  ///< [s] between the effect's own steps
  };
  /// Energy and mass that left the fluid since creation.
  struct Ledger {
    double toAirConvected = 0;  ///< [J] by convection
    double toAirLatent = 0;     ///< [J] carried by the vapour
    double evaporated = 0;      ///< [kg]
    double toSolids = 0;        ///< [J] into the solids (negative when they warmed the fluid)
  };

  HeatCleary1999(const Params& inParams, const EffectSetup& inSetup);
  const char* type() const override { return "heat"; }
  EffectStage stage() const override { return EffectStage::Forces; }
  void apply(const EffectContext& inCtx) override;
  void particlesAdded(ParticleStore& ioStore, uint32_t inFirst, uint32_t inCount, float inTemperature) override;
  std::vector<uint8_t> state() const override;
  bool validState(std::span<const uint8_t> inBytes) const override;
  void setState(std::span<const uint8_t> inBytes) override;

  ColumnId temperatureColumn() const { return m_temperature; }
  /// Each particle's free-surface area [m^2] at the effect's last step.
  ColumnId areaColumn() const { return m_areaColumn; }
  const Params& params() const { return m_p; }
  /// From now on another effect (steam) exchanges heat and vapour with the air; this one leaves it.
  void handAirToSteam() { m_airBySteam = true; }
  const Ledger& ledger() const { return m_ledger; }
  /// The lumped temperature of collider k [deg C] (its starting one where it has no heat capacity).
  float solidTemperature(std::size_t inCollider) const { return m_solidT[inCollider]; }
  /// The free-surface area the last step of the effect saw [m^2] (the sum of A_i).
  double surfaceArea() const { return m_area; }

 private:
  /// One explicit step of length inDt over every exchange; inMeasure (the own step's first sub-step) also
  /// takes the free-surface areas and the solids' conductances, which depend on the positions alone.
  void advance(const EffectContext& inCtx, float inDt, bool inMeasure);
  /// The conduction walk's rates, and with kMeasure the areas.
  template <bool kMeasure, class K>
  void conduct(const EffectContext& inCtx, const K& inK);
  void measureSolids(const EffectContext& inCtx);

  Params m_p;
  ParticleStore& m_store;
  ColumnId m_temperature, m_rate, m_areaColumn;
  float m_spacing, m_rho0, m_airT, m_humidity;
  float m_kappaAir = 1.0f, m_kappaWall = 1.0f;
  std::vector<ColliderDesc> m_solids;   ///< each collider's thermal properties
  std::vector<float> m_solidT;          ///< state: each collider's temperature
  OwnClock m_clock;                     ///< state
  Ledger m_ledger;                      ///< state
  double m_area = 0.0;
  bool m_airBySteam = false;
  std::vector<std::vector<float>> m_ua; ///< each particle's conductance to each solid, this own step
  std::vector<double> m_sumUa;          ///< their sums per solid
};

}  // namespace sph
