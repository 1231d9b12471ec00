// The pour (scenes/pour.json): a tilting teapot with a spout emitter pours into the teacup. Nothing is
// lost (particles = emitted), nothing ends a step inside a wall, and the tea is in the cup, in flight or
// spilled on the table, with the spill counted. The filled variant pours by the tilt alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "io/scene_loader.h"
#include "physics_checks.h"

namespace sph {
namespace {

TEST(PourHeavy, TeaLeavesTheSpoutAndFillsTheCup) {
  auto scene = loadScene(SPH_SCENES_DIR "/pour.json");
  ASSERT_TRUE(scene.ok()) << scene.message();
  auto w = test::make(scene.value());
  ASSERT_TRUE(w);
  EXPECT_EQ(w->particles().size(), 0u) << "the pot starts full, the scene empty";
  const float r = 0.5f * scene.value().fluid.spacing;
  for (int frame = 1; frame <= 25; ++frame) {  // 2.5 s: the pour is under way
    const StepStatus st = w->advanceTo(frame * 0.1);
    ASSERT_EQ(st.flags & kNonFinite, 0u);
    const ParticleStore& s = w->particles();
    ASSERT_EQ(uint64_t(s.size()), w->stats().emitted) << "particles lost or created";
    for (uint32_t i = 0; i < s.size(); ++i)
      for (const Primitive& p : w->primitives()) {
        Vec3 n;
        ASSERT_GE(p.distance(s.floats(ParticleStore::kPosX)[i], s.floats(ParticleStore::kPosY)[i],
                             s.floats(ParticleStore::kPosZ)[i], n),
                  r * (1.0f - 1e-3f))
            << "particle " << i << " inside collider " << (&p - w->primitives().data()) << " at frame " << frame
            << " at (" << s.floats(ParticleStore::kPosX)[i] << ", " << s.floats(ParticleStore::kPosY)[i] << ", "
            << s.floats(ParticleStore::kPosZ)[i] << ")";
      }
  }
  const ParticleStore& s = w->particles();
  uint32_t cup = 0, spilled = 0, flight = 0;
  for (uint32_t i = 0; i < s.size(); ++i) {
    const float x = s.floats(ParticleStore::kPosX)[i], y = s.floats(ParticleStore::kPosY)[i],
                z = s.floats(ParticleStore::kPosZ)[i];
    const float rad = std::sqrt(x * x + y * y);
    if (rad < 0.038f && z > 0.006f && z < 0.0615f) ++cup;
    else if (z < 0.01f) ++spilled;
    else ++flight;
  }
  EXPECT_EQ(cup + spilled + flight, s.size());
  EXPECT_GT(s.size(), 1000u) << "the spout must have poured";
  EXPECT_GT(cup, 0.8 * s.size()) << cup << " in the cup, " << flight << " in flight, " << spilled << " spilled";
  EXPECT_LT(spilled, 0.02 * s.size()) << spilled << " spilled on the table";
}

// The whole pour, step by step (Release only: ~10 s). After every step every particle centre is s/2 from
// every wall, as the README promises, within 0.5 % (6 um: the contacts' projection and the fields'
// trilinear sampling), the tilting teapot included: collide meets it where the step leaves it (measured:
// 1.250 mm at the closest; against the step's starting pose, which the next step turns into the
// particles, the closest was 1.0 mm).
// Every emitted particle is there. At the end the tea is accounted for: in the cup, in flight or
// spilled on the table, each particle carrying m / rho0 of tea; at least 10 000 particles in the cup
// (what the real-time pour promises), at most 1 % spilled, and the tea in the cup holds its volume: sum
// m / rho_i over the cup's particles within 3 % of their rest volume (measured: 0.5 % less; a solve
// that let the tea compress would sink the level).
TEST(PourSlow, WholePourKeepsEveryParticleOutOfTheWallsAndAccountsForTheTea) {
  auto scene = loadScene(SPH_SCENES_DIR "/pour.json");
  ASSERT_TRUE(scene.ok()) << scene.message();
  auto w = test::make(scene.value());
  ASSERT_TRUE(w);
  const double end = scene.value().duration;
  const float contact = 0.5f * scene.value().fluid.spacing;
  uint64_t steps = 0;
  float closest = 1e30f;
  while (w->time() < end - 1e-9) {
    const StepStatus st = w->step(static_cast<float>(end - w->time()));
    ++steps;
    ASSERT_EQ(st.flags & kNonFinite, 0u) << "step " << steps;
    const ParticleStore& s = w->particles();
    ASSERT_EQ(uint64_t(s.size()), w->stats().emitted) << "particles lost or created at step " << steps;
    // The check itself on the world's threads: 10 000 particles x 3 solids x ~5 700 steps.
    struct Nearest {
      float d = 1e30f;
      uint32_t i = 0;
    };
    std::vector<Nearest> nearest(TaskPool::blockCount(s.size(), 1024));
    w->pool().parallelFor(s.size(), 1024, [&](uint32_t inBlock, uint32_t inBegin, uint32_t inEnd, uint32_t) {
      for (uint32_t i = inBegin; i < inEnd; ++i)
        for (const Primitive& p : w->primitives()) {
          Vec3 n;
          const float d = p.distance(s.floats(ParticleStore::kPosX)[i], s.floats(ParticleStore::kPosY)[i],
                                     s.floats(ParticleStore::kPosZ)[i], n);
          if (!(d >= nearest[inBlock].d)) nearest[inBlock] = {d, i};
        }
    });
    for (const Nearest& e : nearest) {
      closest = std::min(closest, e.d);
      ASSERT_GE(e.d, 0.995f * contact) << "particle " << e.i << " closer than s/2 to a wall after step " << steps
                                     << " at t = " << w->time() << " s: (" << s.floats(ParticleStore::kPosX)[e.i]
                                     << ", " << s.floats(ParticleStore::kPosY)[e.i] << ", "
                                     << s.floats(ParticleStore::kPosZ)[e.i] << ")";
    }
  }
  const ParticleStore& s = w->particles();
  const float rho0 = scene.value().fluid.restDensity;
  uint32_t cup = 0, spilled = 0, flight = 0;
  double cupVolume = 0.0, cupRestVolume = 0.0;
  for (uint32_t i = 0; i < s.size(); ++i) {
    const float x = s.floats(ParticleStore::kPosX)[i], y = s.floats(ParticleStore::kPosY)[i],
                z = s.floats(ParticleStore::kPosZ)[i];
    if (std::sqrt(x * x + y * y) < 0.038f && z > 0.006f && z < 0.0615f) {
      ++cup;
      cupVolume += s.floats(ParticleStore::kMass)[i] / s.floats(ParticleStore::kDensity)[i];
      cupRestVolume += s.floats(ParticleStore::kMass)[i] / rho0;
    } else if (z < 0.01f) {
      ++spilled;
    } else {
      ++flight;
    }
  }
  EXPECT_EQ(uint64_t(cup + spilled + flight), w->stats().emitted);
  EXPECT_GE(cup, 10000u) << cup << " in the cup, " << flight << " in flight, " << spilled << " spilled";
  EXPECT_LE(spilled, s.size() / 100) << spilled << " spilled on the table";
  EXPECT_NEAR(cupVolume / cupRestVolume, 1.0, 0.03)
      << "tea in the cup: " << cupVolume * 1e6 << " ml from its densities, " << cupRestVolume * 1e6 << " ml at rest density";
  std::printf("whole pour: %llu steps, closest to a wall %.3f mm, %u in the cup (%.2f ml from its densities, %.2f ml at "
              "rest density), %u in flight, %u spilled\n",
              static_cast<unsigned long long>(steps), closest * 1e3, cup, cupVolume * 1e6, cupRestVolume * 1e6, flight, spilled);
}

// The slower, finer variant (scenes/pour_filled.json): the pot starts full and no emitter runs; the tilt
// alone must bring the tea through the opened spout into the cup. Over the first 4 s (the pour starts
// near 2.5 s, at ~38 degrees): nothing is lost; no particle centre comes within s/4 of a wall (the contact
// keeps them s/2 away; in the concave joint of spout and body its sweeps can end ~10 um short of that,
// still 0.99 mm clear of the shell); tea has reached the cup, and every particle in it went through the
// spout: after every step each particle is looked up in the pot's own frame, and one found within 12 mm
// of the spout's opening (Newell's ring at (3.0, 0, 2.4), z stretched by 1.3, at the mesh's 0.0291 m a
// unit; the opening's half-width is 6 mm, the lid's opening 45 mm away) is marked, by id; at most a tenth
// of the cup's count is on the table (droplets flung from the narrow spout tip). Measured: 1 663 in the
// cup, all of them marked, 1 916 marked in all, 1 on the table.
TEST(PourSlow, FilledPotPoursThroughTheSpoutByTiltAlone) {
  auto scene = loadScene(SPH_SCENES_DIR "/pour_filled.json");
  ASSERT_TRUE(scene.ok()) << scene.message();
  ASSERT_TRUE(scene.value().emitters.empty());
  auto w = test::make(scene.value());
  ASSERT_TRUE(w);
  const uint32_t n = w->particles().size();
  ASSERT_GT(n, 30000u) << "the pot holds ~330 ml at 2 mm";
  const float r = 0.5f * scene.value().fluid.spacing;
  constexpr std::size_t kPot = 2;
  ASSERT_GT(w->primitives().size(), kPot);
  const Vec3 mouth{3.0f * 0.0291f, 0.0f, 2.4f * 1.3f * 0.0291f};
  uint32_t ids = 0;
  for (uint32_t i = 0; i < n; ++i) ids = std::max(ids, w->particles().uints(ParticleStore::kId)[i] + 1);
  std::vector<uint8_t> throughSpout(ids, 0);
  auto markSpout = [&] {
    const ParticleStore& s = w->particles();
    const Primitive& pot = w->primitives()[kPot];
    for (uint32_t i = 0; i < s.size(); ++i) {
      const Vec3 q = pot.toLocal(s.floats(ParticleStore::kPosX)[i], s.floats(ParticleStore::kPosY)[i],
                                 s.floats(ParticleStore::kPosZ)[i]);
      if (length(q - mouth) < 0.012f) throughSpout[s.uints(ParticleStore::kId)[i]] = 1;
    }
  };
  for (int frame = 1; frame <= 40; ++frame) {
    while (w->time() < frame * 0.1 - 1e-9) {
      const StepStatus st = w->step(static_cast<float>(frame * 0.1 - w->time()));
      ASSERT_EQ(st.flags & kNonFinite, 0u);
      markSpout();
    }
    const ParticleStore& s = w->particles();
    ASSERT_EQ(s.size(), n) << "particles lost or created";
    for (uint32_t i = 0; i < s.size(); ++i)
      for (const Primitive& p : w->primitives()) {
        Vec3 nrm;
        ASSERT_GE(p.distance(s.floats(ParticleStore::kPosX)[i], s.floats(ParticleStore::kPosY)[i],
                             s.floats(ParticleStore::kPosZ)[i], nrm),
                  0.5f * r)
            << "particle " << i << " inside collider " << (&p - w->primitives().data()) << " at frame " << frame;
      }
  }
  const ParticleStore& s = w->particles();
  uint32_t cup = 0, table = 0, cupThroughSpout = 0, passed = 0;
  for (uint32_t i = 0; i < s.size(); ++i) {
    const float x = s.floats(ParticleStore::kPosX)[i], y = s.floats(ParticleStore::kPosY)[i],
                z = s.floats(ParticleStore::kPosZ)[i];
    const bool spout = throughSpout[s.uints(ParticleStore::kId)[i]] != 0;
    passed += spout ? 1u : 0u;
    if (std::sqrt(x * x + y * y) < 0.038f && z > 0.006f && z < 0.0615f) {
      ++cup;
      cupThroughSpout += spout ? 1u : 0u;
    } else if (z < 0.01f) {
      ++table;
    }
  }
  std::printf("filled pot at 4 s: %u through the spout, %u in the cup (%u of them through the spout), %u on the table\n",
              passed, cup, cupThroughSpout, table);
  EXPECT_GT(cup, 1000u) << "the tilt must have poured tea through the spout into the cup";
  EXPECT_EQ(cupThroughSpout, cup) << "tea reached the cup without passing the spout's opening";
  EXPECT_LE(table, cup / 10) << table << " particles on the table, " << cup << " in the cup";
}

}  // namespace
}  // namespace sph
