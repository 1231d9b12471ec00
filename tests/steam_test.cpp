// The steam effect: the air grid over hot water (stable fluids with the tea's vapour and heat). Water is
// accounted for, a warm plume rises, the grid answers to solids, a restored run continues exactly, thread
// counts agree, and a scene without steam has no air.
#include <gtest/gtest.h>

#include <cmath>

#include "physics_checks.h"
#include "sph/air_field.h"

namespace sph {
namespace {

using test::make;

/// Water at 85 deg C, 2 cm deep in an open box 4 x 4 cm, in a room at 20 deg C and 50 % humidity.
SceneDesc hotBox(float inTemperature = 85.0f) {
  SceneDesc s = test::blockScene({0, 0, 0}, {0.04f, 0.04f, 0.02f}, 0.005f);
  s.blocks[0].temperature = inTemperature;
  s.colliders.push_back(test::openBox({0, 0, 0}, {0.04f, 0.04f, 0.05f}, 0.01f));
  s.solver.type = SolverType::Dfsph;
  s.solver.maxTimeStep = 0.004f;
  s.effects.push_back({"viscosity", {{"nu", 1e-4f}}});
  s.effects.push_back({"heat", {}});
  s.effects.push_back({"steam", {{"cell", 0.005f}, {"rise", 0.12f}, {"margin", 0.02f}}});
  return s;
}

/// Mean height of a field over the grid, weighted by it [m].
double meanHeight(const AirField& inF, const std::vector<float>& inField) {
  double sum = 0.0, weighted = 0.0;
  for (int k = 0; k < inF.nz; ++k)
    for (int j = 0; j < inF.ny; ++j)
      for (int i = 0; i < inF.nx; ++i) {
        const double q = std::max(0.0f, inField[inF.index(i, j, k)]);
        sum += q;
        weighted += q * inF.centre(i, j, k).z;
      }
  return sum > 0.0 ? weighted / sum : 0.0;
}

TEST(Steam, EveryKilogramOfVapourIsAccountedFor) {
  auto w = make(hotBox());
  const AirField* air = w->airField();
  ASSERT_NE(air, nullptr);
  for (int s = 1; s <= 6; ++s) {
    w->advanceTo(0.5 * s);
    const double inAir = air->vapourMass(), mist = air->mistMass();
    // released = in the air + condensed (the mist) + left the grid
    EXPECT_GT(air->released, 0.0);
    EXPECT_NEAR(inAir + mist + air->leftGrid, air->released, 0.01 * air->released)
        << "t " << w->time() << ": vapour " << inAir << " mist " << mist << " left " << air->leftGrid;
  }
  EXPECT_GT(air->mistMass(), 0.0) << "vapour rising into the room's air should condense into mist";
}

TEST(Steam, AWarmPlumeRises) {
  auto w = make(hotBox());
  const AirField& air = *w->airField();
  w->advanceTo(0.8);
  const double mist1 = meanHeight(air, air.mist), vapour1 = meanHeight(air, air.vapour);
  w->advanceTo(1.6);
  const double mist2 = meanHeight(air, air.mist), vapour2 = meanHeight(air, air.vapour);
  EXPECT_GT(mist1, 0.02) << "the mist starts above the water";
  EXPECT_GT(mist2, mist1 + 0.005) << "the mist's mean height should grow";
  EXPECT_GT(vapour2, vapour1);
  // The air over the water is warm, and never warmer than the water.
  float hottest = -1e9f;
  for (float t : air.temperature) hottest = std::max(hottest, t);
  EXPECT_GT(hottest, 25.0f);
  EXPECT_LT(hottest, 86.0f);
}

TEST(Steam, WaterAtRoomTemperatureMakesNextToNoMist) {
  // At the room's temperature, below the room's saturation, the water's vapour saturates only the air
  // at its own (evaporatively cooled) surface; what mixing such air makes is a trace of what hot tea makes.
  auto cold = make(hotBox(20.0f));
  auto hot = make(hotBox(85.0f));
  cold->advanceTo(1.0);
  hot->advanceTo(1.0);
  EXPECT_GT(hot->airField()->mistMass(), 0.0);
  EXPECT_LT(cold->airField()->mistMass(), 1e-3 * hot->airField()->mistMass());
}

TEST(Steam, SolidsAreWallsToTheAir) {
  auto w = make(hotBox());
  const AirField& air = *w->airField();
  uint32_t solid = 0;
  for (int k = 0; k < air.nz; ++k)
    for (int j = 0; j < air.ny; ++j)
      for (int i = 0; i < air.nx; ++i) {
        const Vec3 c = air.centre(i, j, k);
        const bool inWall = (c.x < 0.0f || c.x > 0.04f || c.y < 0.0f || c.y > 0.04f || c.z < 0.0f) &&
                            c.x > -0.01f && c.x < 0.05f && c.y > -0.01f && c.y < 0.05f && c.z > -0.01f && c.z < 0.05f;
        if (inWall) {
          EXPECT_TRUE(air.solid[air.index(i, j, k)]) << i << " " << j << " " << k;
          ++solid;
        }
      }
  EXPECT_GT(solid, 0u);
  w->advanceTo(1.0);
  // Nothing lives inside the walls.
  for (std::size_t c = 0; c < air.cells(); ++c) {
    if (air.solid[c]) {
      EXPECT_EQ(air.mist[c], 0.0f) << c;
    }
  }
}

TEST(Steam, ARestoredRunContinuesExactly) {
  auto a = make(hotBox());
  a->advanceTo(0.6);
  const std::vector<uint8_t> saved = a->saveState();
  auto b = make(hotBox());
  ASSERT_TRUE(b->restoreState(saved).ok());
  a->advanceTo(1.2);
  b->advanceTo(1.2);
  EXPECT_EQ(a->stateHash(), b->stateHash());
  EXPECT_EQ(a->airField()->mist, b->airField()->mist);
  EXPECT_EQ(a->airField()->temperature, b->airField()->temperature);
  EXPECT_EQ(a->airField()->released, b->airField()->released);
  // A damaged air state is refused and changes nothing.
  std::vector<uint8_t> cut(saved.begin(), saved.end() - 9);
  EXPECT_FALSE(b->restoreState(cut).ok());
  EXPECT_EQ(b->airField()->mist, a->airField()->mist);
}

TEST(Steam, TheAirIsTheSameOnOneThreadAndTwo) {
  auto one = make(hotBox(), 1);
  auto two = make(hotBox(), 2);
  one->advanceTo(0.8);
  two->advanceTo(0.8);
  EXPECT_EQ(one->stateHash(), two->stateHash());
  EXPECT_EQ(one->airField()->mist, two->airField()->mist);
  EXPECT_EQ(one->airField()->vapour, two->airField()->vapour);
}

TEST(Steam, NeedsHeatListedBeforeIt) {
  SceneDesc s = hotBox();
  std::swap(s.effects[1], s.effects[2]);
  auto w = World::create(s, 1);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.message().find("/effects/1"), std::string::npos) << w.message();
  EXPECT_NE(w.message().find("heat"), std::string::npos) << w.message();
}

TEST(Steam, AGridTooFineForTheSceneIsRefusedWithTheFix) {
  SceneDesc s = hotBox();
  s.effects[2].params = {{"cell", 0.001f}, {"rise", 10.0f}};
  auto w = World::create(s, 1);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.message().find("/effects/2: steam's grid over the scene's solids would have"), std::string::npos) << w.message();
  EXPECT_NE(w.message().find("raise its cell"), std::string::npos) << w.message();
}

TEST(Steam, ASceneWithoutItHasNoAir) {
  SceneDesc s = hotBox();
  s.effects.pop_back();
  auto w = make(s);
  EXPECT_EQ(w->airField(), nullptr);
}

}  // namespace
}  // namespace sph
