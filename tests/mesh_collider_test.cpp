// Mesh colliders: the distance field of a closed and an open mesh, the committed teapot and teacup
// meshes, and fluid poured into the cup that never ends a step inside its wall.
#include <gtest/gtest.h>

#include <cmath>

#include "colliders/mesh_sdf.h"
#include "io/stl_loader.h"
#include "physics_checks.h"

namespace sph {
namespace {

IndexedMesh loadMesh(const std::string& inPath) {
  auto stl = loadStl(inPath);
  EXPECT_TRUE(stl.ok()) << stl.message();
  return stl.ok() ? weld(stl.value().soup) : IndexedMesh{};
}

double signedVolume(const IndexedMesh& inM) {
  double v = 0;
  for (uint32_t t = 0; t < inM.triangles(); ++t) {
    const Vec3 a = inM.positions[inM.indices[3 * t]], b = inM.positions[inM.indices[3 * t + 1]],
               c = inM.positions[inM.indices[3 * t + 2]];
    v += (a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) + a.z * (b.x * c.y - b.y * c.x)) / 6.0;
  }
  return v;
}

TEST(MeshSdf, ClosedCubeIsSignedWithOutwardNormals) {
  const IndexedMesh cube = loadMesh(SPH_TEST_DATA_DIR "/stl/good_cube_binary.stl");
  ASSERT_TRUE(isWatertight(cube));
  MeshSdf::Params p;
  p.cellSize = 0.02f;
  p.band = 0.3f;
  p.shell = false;
  auto sdf = MeshSdf::build(cube, p);
  ASSERT_TRUE(sdf.ok()) << sdf.message();
  Vec3 n;
  EXPECT_NEAR(sdf.value()->distance({1.1f, 0.5f, 0.5f}, n), 0.1f, 0.01f);
  EXPECT_GT(n.x, 0.99f);
  EXPECT_NEAR(sdf.value()->distance({0.5f, 0.5f, 0.85f}, n), -0.15f, 0.01f) << "inside is negative";
  EXPECT_GT(n.z, 0.99f);
  EXPECT_NEAR(sdf.value()->distance({0.5f, -0.2f, 0.5f}, n), 0.2f, 0.01f);
  EXPECT_LT(n.y, -0.99f);
  // Beyond the band (and outside the grid) the field reads as "no wall here".
  EXPECT_GE(sdf.value()->distance({5, 5, 5}, n), p.band);
  EXPECT_GE(sdf.value()->distance({NAN, 0, 0}, n), p.band);
}

TEST(MeshSdf, OpenMeshIsAShellOfItsThickness) {
  const IndexedMesh open = loadMesh(SPH_TEST_DATA_DIR "/stl/good_open.stl");
  ASSERT_FALSE(isWatertight(open));
  MeshSdf::Params p;
  p.cellSize = 0.02f;
  p.band = 0.3f;
  p.thickness = 0.1f;
  auto sdf = MeshSdf::build(open, p);
  ASSERT_TRUE(sdf.ok()) << sdf.message();
  Vec3 n;
  // Inside the open-topped cube, 0.2 above its floor: 0.2 - 0.05 from the shell, pushed up.
  EXPECT_NEAR(sdf.value()->distance({0.5f, 0.5f, 0.2f}, n), 0.15f, 0.01f);
  EXPECT_GT(n.z, 0.99f);
  // The same height outside, below the floor: the shell is two-sided.
  EXPECT_NEAR(sdf.value()->distance({0.5f, 0.5f, -0.2f}, n), 0.15f, 0.01f);
  EXPECT_LT(n.z, -0.99f);
  EXPECT_LT(sdf.value()->distance({0.5f, 0.5f, 0.0f}, n), 0.0f) << "on the surface is inside the shell";
}

TEST(MeshSdf, RefusesAGridThatIsFarTooLarge) {
  const IndexedMesh cube = loadMesh(SPH_TEST_DATA_DIR "/stl/good_cube_binary.stl");
  MeshSdf::Params p;
  p.cellSize = 1e-4f;
  p.band = 1e-3f;
  auto sdf = MeshSdf::build(cube, p);
  ASSERT_FALSE(sdf.ok());
  EXPECT_NE(sdf.message().find("too large"), std::string::npos) << sdf.message();
}

// The pot's body side wall (off the spout and handle, below the rim, above the bottom edge) faces away
// from the pot's axis.
void expectBodyFacesOutward(const IndexedMesh& inPot) {
  int outward = 0, body = 0;
  for (std::size_t i = 0; i < inPot.positions.size(); ++i) {
    const Vec3 p = inPot.positions[i], n = inPot.normals[i];
    const float r = std::sqrt(p.x * p.x + p.y * p.y);
    if (std::abs(p.y) < 0.5f * r || r < 0.02f || p.z < 0.01f || p.z > 0.085f) continue;
    ++body;
    outward += (p.x * n.x + p.y * n.y) > 0.0f ? 1 : 0;
  }
  ASSERT_GT(body, 100);
  EXPECT_GT(outward, 0.99 * body) << outward << " of " << body << " body vertices face outward";
}

TEST(Tableware, CupIsWatertightAndTeapotShellFacesOutward) {
  const IndexedMesh cup = loadMesh(SPH_SCENES_DIR "/meshes/teacup.stl");
  EXPECT_TRUE(isWatertight(cup)) << "the cup is generated closed";
  EXPECT_GT(signedVolume(cup), 0.0) << "outward normals enclose a positive volume";
  Vec3 lo, hi;
  bounds(cup, lo, hi);
  EXPECT_NEAR(hi.z - lo.z, 0.0625, 0.003) << "cup height [m]";
  const IndexedMesh pot = loadMesh(SPH_SCENES_DIR "/meshes/teapot.stl");
  EXPECT_FALSE(isWatertight(pot)) << "Newell's patches are an open shell";
  EXPECT_GT(signedVolume(pot), 0.0);
  expectBodyFacesOutward(pot);
  bounds(pot, lo, hi);
  EXPECT_NEAR(lo.z, 0.0f, 1e-4f);
  EXPECT_NEAR(hi.z, 0.125f, 0.003f) << "pot height for 0.8 l [m]";
}

// The filled pot's mesh (teapot_open.stl) is the same pot with the body opened into the spout: along the
// spout's axis from inside the body out into the spout, no wall of it comes within 2 mm, while the closed
// pot's body wall crosses that path. Its body still faces outward.
TEST(Tableware, OpenPotLetsTeaFromTheBodyIntoTheSpout) {
  MeshSdf::Params params;
  params.cellSize = 0.001f;
  params.band = 0.004f;
  params.thickness = 0.0f;  // the surface itself: the distance is to the nearest triangle
  const IndexedMesh closed = loadMesh(SPH_SCENES_DIR "/meshes/teapot.stl");
  const IndexedMesh open = loadMesh(SPH_SCENES_DIR "/meshes/teapot_open.stl");
  ASSERT_GT(open.positions.size(), closed.positions.size()) << "generated at twice the density";
  auto closedSdf = MeshSdf::build(closed, params);
  auto openSdf = MeshSdf::build(open, params);
  ASSERT_TRUE(closedSdf.ok() && openSdf.ok());
  float closedMin = 1.0f, openMin = 1.0f;
  // The junction: the spout's base ring spans z 24-57 mm at x = 52 mm; the body wall is at r ~ 61 mm.
  for (float x = 0.050f; x <= 0.070f; x += 0.0005f) {
    Vec3 n;
    closedMin = std::min(closedMin, closedSdf.value()->distance({x, 0.0f, 0.040f}, n));
    openMin = std::min(openMin, openSdf.value()->distance({x, 0.0f, 0.040f}, n));
  }
  EXPECT_LT(closedMin, 0.0007f) << "the closed pot's body wall crosses the spout's axis";
  EXPECT_GT(openMin, 0.002f) << "the open pot leaves the way from the body into the spout free";
  EXPECT_GT(signedVolume(open), 0.0);
  expectBodyFacesOutward(open);
}

TEST(MeshCollider, FluidDroppedIntoTheTeacupStaysInIt) {
  SceneDesc scene = test::blockScene({-0.02f, -0.02f, 0.012f}, {0.02f, 0.02f, 0.042f}, 0.0025f);
  scene.solver.type = SolverType::Dfsph;
  scene.solver.maxTimeStep = 0.002f;
  ColliderDesc cup;
  cup.type = ColliderType::Mesh;
  cup.file = SPH_SCENES_DIR "/meshes/teacup.stl";
  cup.thickness = 0.0025f;
  scene.colliders.push_back(cup);
  scene.colliders.push_back(test::ground(0.0f));
  scene.effects.push_back({"viscosity", {{"nu", 1e-4f}}});
  auto w = test::make(scene);
  ASSERT_TRUE(w);
  const uint32_t n = w->particles().size();
  const double budget = test::energyBudget(*w, 0.0f);
  for (int frame = 1; frame <= 12; ++frame) {
    const StepStatus st = w->advanceTo(frame * 0.025);
    EXPECT_EQ(st.flags & kNonFinite, 0u);
    test::expectSane(*w, n, budget);
  }
  // No particle ever ended a step inside the 3 mm wall (expectSane, every frame). At the end the tea is
  // in the cup: above its floor (6 mm), below its rim (61 mm), within its inner radius; the few droplets
  // that splashed over the rim are counted, not hidden. They are the jets of a flat impact (the block
  // lands at 0.34 m/s and its edges jet at up to 1.6 m/s, some over the rim), and their number is chaotic
  // in the rounding: 21-29 in the AVX2 and AVX-512 builds, 36 in the SPH_SIMD=scalar build, 39 with one
  // pair sum's products added in another order (sixth session). Hence 2 %, not the 1 % that the first
  // builds suggested, which failed the scalar build.
  const ParticleStore& s = w->particles();
  uint32_t outside = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const float x = s.floats(ParticleStore::kPosX)[i], y = s.floats(ParticleStore::kPosY)[i],
                z = s.floats(ParticleStore::kPosZ)[i];
    outside += (z < 0.006f || z > 0.061f || std::sqrt(x * x + y * y) > 0.038f) ? 1u : 0u;
  }
  EXPECT_LE(outside, n / 50) << outside << " of " << n << " particles splashed out of the cup";
  EXPECT_LT(w->stats().meanDensityError, 0.005f);
}

}  // namespace
}  // namespace sph
