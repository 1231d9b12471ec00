// Mesh colliders: the distance field of a closed and an open mesh, the committed teapot and teacup
// meshes, and fluid poured into the cup that never ends a step inside its wall.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "colliders/collide.h"
#include "colliders/collider.h"
#include "colliders/mesh_sdf.h"
#include "core/parallel.h"
#include "passes/wall_term.h"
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
  p.normalReach = (2.0f / 3.0f) * p.band;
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

// An axis-aligned box as a closed mesh of 12 triangles, facing outward (or inward when inInsideOut).
void addBox(IndexedMesh& ioMesh, Vec3 inLo, Vec3 inHi, bool inInsideOut = false) {
  const uint32_t base = static_cast<uint32_t>(ioMesh.positions.size());
  for (int c = 0; c < 8; ++c)
    ioMesh.positions.push_back({c & 1 ? inHi.x : inLo.x, c & 2 ? inHi.y : inLo.y, c & 4 ? inHi.z : inLo.z});
  // Corners by bits (x = 1, y = 2, z = 4); each face's quad counter-clockwise seen from outside.
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    const uint32_t tris[2][3] = {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}};
    for (const auto& t : tris) {
      if (inInsideOut) ioMesh.indices.insert(ioMesh.indices.end(), {base + t[0], base + t[2], base + t[1]});
      else ioMesh.indices.insert(ioMesh.indices.end(), {base + t[0], base + t[1], base + t[2]});
    }
  }
}

// Inside a closed mesh is decided by winding number, not by the facing of the nearest triangle. Two
// overlapping boxes (a union, as the teacup's handle buried in its wall is): near a buried face the
// nearest triangle faces the point, so its facing said "outside" and left a pocket inside the solid.
// Also: a solid deeper than the band is inside all through, and an inside-out box is still a solid.
TEST(MeshSdf, ClosedPartsAreInsideByWindingNumber) {
  IndexedMesh pair;
  addBox(pair, {0, 0, 0}, {1, 1, 1});
  addBox(pair, {0.5f, 0.25f, 0.25f}, {1.5f, 0.75f, 0.75f});
  ASSERT_TRUE(isWatertight(pair));
  MeshSdf::Params p;
  p.cellSize = 0.02f;
  p.band = 0.2f;
  p.normalReach = (2.0f / 3.0f) * p.band;
  p.shell = false;
  auto sdf = MeshSdf::build(pair, p);
  ASSERT_TRUE(sdf.ok()) << sdf.message();
  // Through the overlap along x at y = z = 0.5: inside from 0 to 1.5 without a gap, and the buried faces
  // (x = 0.5 of the second box, x = 1 of the first) leave no positive reading near them.
  int inside = 0;
  for (float x = 0.03f; x < 1.47f; x += 0.01f) {
    const float d = sdf.value()->distanceOnly({x, 0.5f, 0.5f});
    ASSERT_LT(d, 0.0f) << "inside the union at x = " << x;
    ++inside;
  }
  EXPECT_GT(inside, 140);
  // Outside the union the distance is to its surface: above the second box's top face, and beside it.
  EXPECT_NEAR(sdf.value()->distanceOnly({1.25f, 0.5f, 0.85f}), 0.1f, 0.005f);
  EXPECT_NEAR(sdf.value()->distanceOnly({1.6f, 0.5f, 0.5f}), 0.1f, 0.005f);
  EXPECT_NEAR(sdf.value()->lipschitz(), std::sqrt(3.0f), 0.02f) << "no pocket steepens the field";
  // The first box's centre lies 0.5 deep, beyond the band of 0.2: inside, the band's depth.
  EXPECT_NEAR(sdf.value()->distanceOnly({0.3f, 0.5f, 0.5f}), -0.2f, 1e-6f);

  IndexedMesh flipped;
  addBox(flipped, {0, 0, 0}, {1, 1, 1}, true);
  auto flippedSdf = MeshSdf::build(flipped, p);
  ASSERT_TRUE(flippedSdf.ok());
  EXPECT_NEAR(flippedSdf.value()->distanceOnly({0.9f, 0.5f, 0.5f}), -0.1f, 0.005f) << "inside-out is still solid";
  EXPECT_NEAR(flippedSdf.value()->distanceOnly({1.1f, 0.5f, 0.5f}), 0.1f, 0.005f);

  // Closed but not consistently oriented (one triangle of the +x face turned round): still a solid,
  // and the lines through the bad triangle do not read inside beyond the box.
  IndexedMesh bad;
  addBox(bad, {0, 0, 0}, {1, 1, 1});
  std::swap(bad.indices[3 * 10 + 1], bad.indices[3 * 10 + 2]);
  ASSERT_TRUE(isWatertight(bad));
  auto badSdf = MeshSdf::build(bad, p);
  ASSERT_TRUE(badSdf.ok());
  for (float y = 0.25f; y < 0.8f; y += 0.05f)
    for (float z = 0.25f; z < 0.8f; z += 0.05f) {
      ASSERT_NEAR(badSdf.value()->distanceOnly({0.9f, y, z}), -0.1f, 0.005f) << "inside at y " << y << ", z " << z;
      ASSERT_NEAR(badSdf.value()->distanceOnly({1.15f, y, z}), 0.15f, 0.005f) << "outside at y " << y << ", z " << z;
    }
}

TEST(MeshSdf, OpenMeshIsAShellOfItsThickness) {
  const IndexedMesh open = loadMesh(SPH_TEST_DATA_DIR "/stl/good_open.stl");
  ASSERT_FALSE(isWatertight(open));
  MeshSdf::Params p;
  p.cellSize = 0.02f;
  p.band = 0.3f;
  p.normalReach = (2.0f / 3.0f) * p.band;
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
  p.normalReach = (2.0f / 3.0f) * p.band;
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
  params.normalReach = (2.0f / 3.0f) * params.band;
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
  auto w = test::make(test::teaInTheCup({-0.02f, -0.02f, 0.012f}, {0.02f, 0.02f, 0.042f}));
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
  // pair sum's products added in another order. Hence 2 %: 1 % fails the scalar build.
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

// Tea settling in the teacup (DFSPH, 2.5 mm, the pour's settings): the particles in the cup's concave
// floor ring stay near rest density. The most compressed particle, averaged over the frames from 1.0 to
// 1.5 s: 5.2 % over rest density with the normal taken as central differences of the interpolated
// distance half a cell apart, 3.2 % with the nodes' gradients blended (two cells wide, as MeshSdf does);
// AVX2 build, measured.
TEST(MeshColliderSlow, TeaAtRestInTheCupHasNoCompressedFloorRing) {
  SceneDesc scene = test::teaInTheCup({-0.02f, -0.02f, 0.0075f}, {0.02f, 0.02f, 0.045f});
  scene.colliders[0].friction = 0.05f;  // the cup as the pour places it
  scene.colliders[0].rotationDegrees = 90.0f;
  auto w = test::make(scene);
  ASSERT_TRUE(w);
  const uint32_t n = w->particles().size();
  const double budget = test::energyBudget(*w, 0.0f);
  double sum = 0.0;  // of each frame's most compressed particle, from 1.0 to 1.5 s (16 frames)
  for (int frame = 1; frame <= 45; ++frame) {
    const StepStatus st = w->advanceTo(frame / 30.0);
    ASSERT_EQ(st.flags & kNonFinite, 0u);
    test::expectSane(*w, n, budget);
    if (frame >= 30) sum += w->stats().maxDensityError;
  }
  EXPECT_LT(sum / 16.0, 0.04) << "the most compressed particle, averaged over the frames from 1.0 to 1.5 s";
  EXPECT_LT(w->stats().meanDensityError, 0.002f);
  EXPECT_LT(w->stats().maxSpeed, 0.1f) << "at rest";
}

TEST(MeshSdf, FallsNoFasterThanItsBoundFromOutside) {
  // collide skips a particle when its clearance at the step's start, less lipschitz * move + jump, still
  // exceeds the contact distance. Walk random segments from outside points through the committed
  // meshes' fields (as the pour builds them) and a closed cube's: while the field stays above 0, it
  // never falls below that bound. The cube's field is a true distance within its band (its band covers
  // its interior): its bound is sqrt 3.
  const float s = 0.0025f, h = 2.0f * s;
  std::vector<ColliderDesc> colliders(2);
  colliders[0].type = colliders[1].type = ColliderType::Mesh;
  colliders[0].file = SPH_SCENES_DIR "/meshes/teacup.stl";
  colliders[0].thickness = 0.0025f;
  colliders[1].file = SPH_SCENES_DIR "/meshes/teapot.stl";
  colliders[1].thickness = 0.002f;
  std::vector<std::string> warnings;
  ASSERT_TRUE(loadMeshes(colliders, warnings).ok());
  auto prims = buildPrimitives(colliders, s, h);
  ASSERT_TRUE(prims.ok()) << prims.message();
  const IndexedMesh cube = loadMesh(SPH_TEST_DATA_DIR "/stl/good_cube_binary.stl");
  MeshSdf::Params cubeParams;
  cubeParams.cellSize = 0.02f;
  cubeParams.band = 0.6f;
  cubeParams.normalReach = (2.0f / 3.0f) * cubeParams.band;
  cubeParams.shell = false;
  auto cubeSdf = MeshSdf::build(cube, cubeParams);
  ASSERT_TRUE(cubeSdf.ok());
  EXPECT_NEAR(cubeSdf.value()->lipschitz(), std::sqrt(3.0f), 0.02f);
  std::vector<const MeshSdf*> fields{prims.value()[0].mesh.get(), prims.value()[1].mesh.get(), cubeSdf.value().get()};
  std::mt19937 rng(11);
  for (const MeshSdf* f : fields) {
    // Closed or shell, the fields are distances: no pocket inside a solid steepens them (the teacup's
    // handle overlaps its wall; before the winding-number sign its bound was 9.75).
    EXPECT_LT(f->lipschitz(), 1.8f) << "a looser bound makes collide check more particles";
    const Vec3 lo = f->lo(), hi = f->hi(), size = hi - lo;
    std::uniform_real_distribution<float> u(-0.05f, 1.05f), dir(-1.0f, 1.0f);
    const float reach = 4.0f * f->band();
    int walked = 0, nearWall = 0;
    while (walked < 4000) {
      const Vec3 a{lo.x + u(rng) * size.x, lo.y + u(rng) * size.y, lo.z + u(rng) * size.z};
      const float da = f->distanceOnly(a);
      if (!(da > 0.0f)) continue;
      const Vec3 step = normalize(Vec3{dir(rng), dir(rng), dir(rng)}) * (reach / 200.0f);
      ++walked;
      for (int k = 1; k <= 200; ++k) {
        const Vec3 p = a + step * float(k);
        const float d = f->distanceOnly(p);
        if (!(d > 0.0f)) break;
        nearWall += d < 0.5f * f->band() ? 1 : 0;
        ASSERT_GE(d, da - f->lipschitz() * length(p - a) - f->jump() - 1e-6f)
            << "from (" << a.x << ", " << a.y << ", " << a.z << ") at step " << k;
      }
    }
    EXPECT_GT(nearWall, 1000) << "the segments must pass close to the walls";
  }
}

TEST(MeshSdf, NearSampleIsExactWithinReachAndABoundBeyond) {
  // The wall term reads a mesh through distanceNear(p, h): the same sample as distance() where it is below
  // h, and beyond it possibly the least node of the point's 2 x 2 x 2 cells, which must never exceed the
  // sample (collide takes it as the clearance). Random points over the committed cup's field, as the pour
  // builds it.
  const float s = 0.0025f, h = 2.0f * s;
  std::vector<ColliderDesc> colliders(1);
  colliders[0].type = ColliderType::Mesh;
  colliders[0].file = SPH_SCENES_DIR "/meshes/teacup.stl";
  colliders[0].thickness = 0.0025f;
  std::vector<std::string> warnings;
  ASSERT_TRUE(loadMeshes(colliders, warnings).ok());
  auto prims = buildPrimitives(colliders, s, h);
  ASSERT_TRUE(prims.ok()) << prims.message();
  const MeshSdf& f = *prims.value()[0].mesh;
  const Vec3 lo = f.lo(), size = f.hi() - f.lo();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.02f, 1.02f);
  int near = 0, bounded = 0, beyond = 0;
  for (int k = 0; k < 200000; ++k) {
    const Vec3 p{lo.x + u(rng) * size.x, lo.y + u(rng) * size.y, lo.z + u(rng) * size.z};
    Vec3 n, nNear;
    const float d = f.distance(p, n), dNear = f.distanceNear(p, h, nNear);
    if (d < h) {
      ++near;
      ASSERT_EQ(dNear, d) << "at (" << p.x << ", " << p.y << ", " << p.z << ")";
      ASSERT_EQ(nNear.x, n.x);
      ASSERT_EQ(nNear.y, n.y);
      ASSERT_EQ(nNear.z, n.z);
    } else {
      ++beyond;
      ASSERT_GE(dNear, h) << "a point beyond h must read as beyond it";
      ASSERT_LE(dNear, d) << "the bound may not exceed the sample, at (" << p.x << ", " << p.y << ", " << p.z << ")";
      bounded += dNear < d ? 1 : 0;
    }
  }
  EXPECT_GT(near, 10000);
  // Most points beyond h take the block's bound (they would otherwise all be sampled).
  EXPECT_GT(bounded, beyond / 2);
}

TEST(MeshCollider, CollideSkipsOnlyParticlesItWouldLeaveAlone) {
  // The pour's solids (table, teacup, teapot). Particles anywhere around the cup, at up to 2 m/s, take a
  // 2 ms step; collide with the clearances the density pass would have written must leave every
  // particle exactly where collide without them does.
  const float s = 0.0025f, h = 2.0f * s, dt = 0.002f;
  std::vector<ColliderDesc> colliders(3);
  colliders[0] = test::ground(0.0f);
  colliders[1].type = colliders[2].type = ColliderType::Mesh;
  colliders[1].file = SPH_SCENES_DIR "/meshes/teacup.stl";
  colliders[1].thickness = 0.0025f;
  colliders[2].file = SPH_SCENES_DIR "/meshes/teapot.stl";
  colliders[2].thickness = 0.002f;
  colliders[2].position = {-0.115f, 0.0f, 0.075f};
  std::vector<std::string> warnings;
  ASSERT_TRUE(loadMeshes(colliders, warnings).ok());
  auto prims = buildPrimitives(colliders, s, h);
  ASSERT_TRUE(prims.ok()) << prims.message();
  const WallKernelTable table(KernelType::CubicSpline, h, s);
  constexpr uint32_t n = 20000;
  std::vector<std::vector<float>> cols(16, std::vector<float>(n + 64, 0.0f));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> ux(-0.05f, 0.05f), uz(-0.002f, 0.09f), uv(-1.2f, 1.2f);
  std::vector<float> clearance(n);
  const WallSet walls{&prims.value(), &table, 1000.0f, h, clearance.data()};
  for (uint32_t i = 0; i < n;) {
    const float x = ux(rng), y = ux(rng), z = uz(rng);
    float c;
    Vec3 g;
    wallTerm(walls, x, y, z, g, c);
    if (c < 0.5f * s) continue;  // the last step's collide left every particle s/2 clear
    cols[0][i] = x, cols[1][i] = y, cols[2][i] = z, clearance[i] = c;
    cols[3][i] = uv(rng), cols[4][i] = uv(rng), cols[5][i] = uv(rng);
    ++i;
  }
  auto view = [&](std::vector<std::vector<float>>& c) {
    FluidView v{};
    v.n = n;
    v.x = c[0].data(), v.y = c[1].data(), v.z = c[2].data(), v.vx = c[3].data(), v.vy = c[4].data(), v.vz = c[5].data();
    v.ax = c[6].data(), v.ay = c[7].data(), v.az = c[8].data(), v.rho = c[9].data(), v.p = c[10].data();
    v.m = c[11].data(), v.pOverRho2 = c[12].data(), v.vol = c[13].data(), v.wgx = c[14].data(), v.wgy = c[15].data();
    v.wgz = c[15].data();
    return v;
  };
  TaskPool pool(2);
  auto skipped = cols, full = cols;
  integratePosition(pool, view(skipped), dt);
  integratePosition(pool, view(full), dt);
  const CollideResult a = collide(pool, prims.value(), 0.5f * s, dt, view(skipped), clearance.data());
  const CollideResult b = collide(pool, prims.value(), 0.5f * s, dt, view(full), nullptr);
  EXPECT_EQ(a.projected, b.projected);
  EXPECT_GT(b.projected, n / 100) << "enough particles must reach a wall for the comparison to mean something";
  for (int c = 0; c < 6; ++c)
    for (uint32_t i = 0; i < n; ++i) ASSERT_EQ(skipped[c][i], full[c][i]) << "column " << c << ", particle " << i;
}

}  // namespace
}  // namespace sph
