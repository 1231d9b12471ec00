// The heat effect (Cleary & Monaghan 1999 conduction; convection and evaporation to the air; lumped solids):
// conservation, the mass-weighted mean, Newton's law at the coefficient set, the solids' share, and that a
// scene without it has no temperature at all.
#include <gtest/gtest.h>

#include <cmath>

#include "effects/heat_cleary1999.h"
#include "effects/moist_air.h"
#include "physics_checks.h"

namespace sph {
namespace {

using test::make;

constexpr float kSpacing = 0.005f;

/// Fluid at rest in an open box (4 x 4 cm, 2 cm deep): DFSPH, two blocks side by side at two temperatures,
/// heat with the given parameters, walls insulating unless the test says otherwise.
SceneDesc box(float inHot, float inCold, float inSplitX, std::vector<std::pair<std::string, float>> inHeat) {
  SceneDesc s = test::blockScene({0, 0, 0}, {inSplitX, 0.04f, 0.02f}, kSpacing);
  s.blocks[0].temperature = inHot;
  if (inSplitX < 0.04f) {
    s.blocks.push_back({{inSplitX, 0, 0}, {0.04f, 0.04f, 0.02f}, {0, 0, 0}});
    s.blocks[1].temperature = inCold;
  }
  s.colliders.push_back(test::openBox({0, 0, 0}, {0.04f, 0.04f, 0.06f}, 0.01f));
  s.solver.type = SolverType::Dfsph;
  s.solver.maxTimeStep = 0.004f;
  s.effects.push_back({"viscosity", {{"nu", 1e-4f}}});
  s.effects.push_back({"heat", std::move(inHeat)});
  return s;
}

const HeatCleary1999& heatOf(const World& inW) {
  for (const auto& e : inW.effects())
    if (std::string(e->type()) == "heat") return static_cast<const HeatCleary1999&>(*e);
  throw std::runtime_error("no heat effect");
}

/// Sum of m c T over the fluid [J, from 0 deg C], and the fluid's mass.
double thermalEnergy(const World& inW, double& outMass) {
  const HeatCleary1999& heat = heatOf(inW);
  const ParticleStore& p = inW.particles();
  const float* t = p.floats(heat.temperatureColumn());
  const float* m = p.floats(ParticleStore::kMass);
  double e = 0.0;
  outMass = 0.0;
  for (uint32_t i = 0; i < p.size(); ++i) e += double(m[i]) * heat.params().heatCapacity * t[i], outMass += m[i];
  return e;
}

TEST(Heat, InsulatedBoxConservesItsHeat) {
  // No air, insulating walls: conduction only, between a hot and a cold half.
  auto w = make(box(80.0f, 20.0f, 0.02f, {{"conductivity", 200.0f}, {"convection", 0.0f}, {"evaporation", 0.0f}}));
  double mass = 0.0;
  const double e0 = thermalEnergy(*w, mass);
  w->advanceTo(1.0);
  const double e1 = thermalEnergy(*w, mass);
  // Heat did flow: the halves' means approached each other from 60 K apart ...
  const ParticleStore& p = w->particles();
  const float* t = p.floats(heatOf(*w).temperatureColumn());
  double hot = 0.0, cold = 0.0;
  uint32_t nHot = 0;
  for (uint32_t i = 0; i < p.size(); ++i) {
    const bool isHot = p.floats(ParticleStore::kPosX)[i] < 0.02f;
    (isHot ? hot : cold) += t[i];
    nHot += isHot;
  }
  const double spread = hot / nHot - cold / (p.size() - nHot);
  EXPECT_LT(spread, 55.0) << "the halves should have exchanged heat";
  // ... and the total stayed within 0.1 % of the heat the fluid holds above the cold half's temperature.
  const double held = e0 - mass * heatOf(*w).params().heatCapacity * 20.0;
  EXPECT_LT(std::abs(e1 - e0), 1e-3 * held) << "e0 " << e0 << " e1 " << e1;
}

TEST(Heat, TwoBlocksInContactReachTheMassWeightedMean) {
  // Unequal blocks (1 cm and 3 cm of the box's 4 cm) at 90 and 10 deg C: the mean is 30 by mass.
  auto w = make(box(90.0f, 10.0f, 0.01f, {{"conductivity", 2000.0f}, {"convection", 0.0f}, {"evaporation", 0.0f}}));
  const ParticleStore& p = w->particles();
  const float* x = p.floats(ParticleStore::kPosX);
  double massHot = 0.0, massAll = 0.0;
  for (uint32_t i = 0; i < p.size(); ++i) {
    massAll += p.floats(ParticleStore::kMass)[i];
    if (x[i] < 0.01f) massHot += p.floats(ParticleStore::kMass)[i];
  }
  const double mean = (massHot * 90.0 + (massAll - massHot) * 10.0) / massAll;
  ASSERT_NEAR(mean, 30.0, 1.0);
  w->advanceTo(3.0);
  const float* t = p.floats(heatOf(*w).temperatureColumn());
  float lo = 1e9f, hi = -1e9f;
  for (uint32_t i = 0; i < p.size(); ++i) lo = std::min(lo, t[i]), hi = std::max(hi, t[i]);
  EXPECT_GT(lo, mean - 0.5) << "coldest particle";
  EXPECT_LT(hi, mean + 0.5) << "hottest particle";
}

TEST(Heat, StillCupCoolsByNewtonsLawAtTheCoefficientSet) {
  // Convection only (no evaporation), a conductivity that keeps the water lumped (Biot number
  // h d / k = 0.05): T - T_air = (T0 - T_air) exp(-h A t / (M c)), with A the box's open top.
  const float h = 5000.0f;
  SceneDesc s = box(80.0f, 80.0f, 0.04f, {{"conductivity", 2000.0f}, {"convection", h}, {"evaporation", 0.0f}});
  auto w = make(s);
  double mass = 0.0;
  const double c = heatOf(*w).params().heatCapacity;
  auto meanT = [&]() { return thermalEnergy(*w, mass) / (mass * c); };
  const double t0 = meanT();
  w->advanceTo(0.5);
  const double tA = meanT();
  w->advanceTo(2.5);
  const double tB = meanT();
  const double area = 0.04 * 0.04;
  const double expected = h * area / (mass * c);
  const double measured = std::log((tA - 20.0) / (tB - 20.0)) / 2.0;
  EXPECT_NEAR(measured, expected, 0.1 * expected) << "T " << t0 << " " << tA << " " << tB << ", surface seen "
                                                  << heatOf(*w).surfaceArea() << " m^2 of " << area;
}

TEST(Heat, AColdCupTakesTheHeatTheTeaLoses) {
  // The box is porcelain of 20 J/K at 20 deg C; no air. The fluid cools, the box warms, and the two
  // together keep their heat.
  SceneDesc s = box(80.0f, 80.0f, 0.04f, {{"conductivity", 50.0f}, {"convection", 0.0f}, {"evaporation", 0.0f}});
  s.colliders[0].heatCapacity = 20.0f;
  s.colliders[0].temperature = 20.0f;
  auto w = make(s);
  double mass = 0.0;
  const double e0 = thermalEnergy(*w, mass) + 20.0 * 20.0;
  w->advanceTo(1.5);
  const HeatCleary1999& heat = heatOf(*w);
  const double solid = heat.solidTemperature(0);
  const double e1 = thermalEnergy(*w, mass) + 20.0 * solid;
  EXPECT_GT(solid, 21.0) << "the box should warm";
  EXPECT_LT(solid, 80.0);
  EXPECT_NEAR(heat.ledger().toSolids, 20.0 * (solid - 20.0), 1e-3 * 20.0 * (solid - 20.0));
  EXPECT_LT(std::abs(e1 - e0), 1e-3 * (20.0 * (solid - 20.0))) << "fluid and box together";
}

TEST(Heat, EvaporationTakesItsLatentHeat) {
  // At 80 deg C into 50 % humid air at 20: vapour leaves, carrying L(T) per kilogram, and the water cools
  // faster than by convection alone.
  auto dry = make(box(80.0f, 80.0f, 0.04f, {{"conductivity", 2000.0f}, {"convection", 500.0f}, {"evaporation", 0.0f}}));
  auto wet = make(box(80.0f, 80.0f, 0.04f, {{"conductivity", 2000.0f}, {"convection", 500.0f}, {"evaporation", 1.0f}}));
  dry->advanceTo(1.0);
  wet->advanceTo(1.0);
  double m = 0.0;
  const double eDry = thermalEnergy(*dry, m), eWet = thermalEnergy(*wet, m);
  const HeatCleary1999::Ledger& l = heatOf(*wet).ledger();
  EXPECT_GT(l.evaporated, 0.0);
  EXPECT_NEAR(l.toAirLatent / l.evaporated, moist_air::latentHeat(80.0f), 0.01 * moist_air::latentHeat(80.0f));
  EXPECT_LT(eWet, eDry - 0.5 * l.toAirLatent) << "evaporation should cool the water";
  // Chilton-Colburn: the latent flux against the convective one is L h_m (rho_sat(T) - RH rho_sat(T_air)) / (h dT).
  const double ratio = moist_air::latentHeat(80.0f) * moist_air::massTransferCoefficient(1.0f) *
                       (moist_air::saturationDensity(80.0f) - 0.5 * moist_air::saturationDensity(20.0f)) / 60.0;
  EXPECT_NEAR(l.toAirLatent / l.toAirConvected, ratio, 0.1 * ratio);
}

TEST(Heat, SettingsThatWouldBlowUpAreRefusedWithTheFix) {
  auto refused = [](SceneDesc inS, const char* inWhat) {
    auto w = World::create(inS, 1);
    ASSERT_FALSE(w.ok()) << inWhat;
    EXPECT_NE(w.message().find(inWhat), std::string::npos) << w.message();
  };
  // Conduction that would need 10^4 sub-steps per interval.
  refused(box(80.0f, 20.0f, 0.02f, {{"conductivity", 1e5f}, {"interval", 0.5f}}), "/effects/1/conductivity: ");
  // Convection that would cool a surface particle past the air's temperature in one step.
  refused(box(80.0f, 20.0f, 0.02f, {{"convection", 1e5f}}), "/effects/1/convection: ");
  // A solid whose surface conducts so well that the first step overshoots.
  SceneDesc s = box(80.0f, 20.0f, 0.02f, {{"conductivity", 1e4f}});
  s.colliders[0].heatCapacity = 10.0f;
  s.colliders[0].conductivity = 1e4f;
  refused(s, "/effects/1/interval: the exchange with /colliders/0");
}

TEST(Heat, ASolidOfLittleHeatCapacityNeitherOvershootsNorLosesHeat) {
  // 0.05 J/K of box against 40 g of water at 80 deg C: within a step the box would pass the water's
  // temperature; the exchange is slowed instead, and heat is still conserved.
  SceneDesc s = box(80.0f, 80.0f, 0.04f, {{"conductivity", 50.0f}, {"convection", 0.0f}, {"evaporation", 0.0f}});
  s.colliders[0].heatCapacity = 0.05f;
  auto w = make(s);
  double mass = 0.0;
  const double e0 = thermalEnergy(*w, mass) + 0.05 * 20.0;
  float last = 20.0f;
  for (int k = 1; k <= 10; ++k) {
    w->advanceTo(0.1 * k);
    const float solid = heatOf(*w).solidTemperature(0);
    EXPECT_GE(solid, last - 1e-3f) << "the box only warms";
    EXPECT_LE(solid, 80.0f + 1e-3f) << "and never past the water";
    last = solid;
  }
  EXPECT_GT(last, 70.0f) << "it reaches the water's temperature";
  EXPECT_NEAR(thermalEnergy(*w, mass) + 0.05 * last, e0, 1e-4 * e0);
}

TEST(Heat, ASceneWithoutItHasNoTemperature) {
  SceneDesc s = box(80.0f, 20.0f, 0.02f, {});
  s.effects.pop_back();
  auto w = make(s);
  EXPECT_FALSE(w->particles().findColumn("temperature"));
  EXPECT_FALSE(w->particles().findColumn("surface_area"));
}

}  // namespace
}  // namespace sph
