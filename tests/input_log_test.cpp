// A hand on the pour (World::steer, refill, removeAllParticles) and its input log: tea leaves the spout
// only while the tilt is past the pouring angle and the cup fills; a recorded log replays to the same
// state; bad logs are refused with the line.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <string_view>

#include "effects/effect.h"
#include "io/input_log.h"
#include "io/scene_loader.h"
#include "particles/particle_store.h"
#include "sph/air_field.h"
#include "sph/world.h"

namespace sph {
namespace {

constexpr std::size_t kPot = 2;  // the pour's teapot collider

/// The pour without its heat and steam (the hand does not need them), from its first key on held still.
SceneDesc handPour() {
  auto s = loadScene(std::string(SPH_SCENES_DIR) + "/pour.json");
  EXPECT_TRUE(s.ok()) << s.message();
  SceneDesc scene = s.value();
  std::erase_if(scene.effects, [](const EffectDesc& inE) { return inE.type == "heat" || inE.type == "steam"; });
  return scene;
}

uint32_t inCup(const World& inW) {
  const ParticleStore& p = inW.particles();
  uint32_t n = 0;
  for (uint32_t i = 0; i < p.size(); ++i) {
    const float x = p.floats(ParticleStore::kPosX)[i], y = p.floats(ParticleStore::kPosY)[i], z = p.floats(ParticleStore::kPosZ)[i];
    n += std::sqrt(x * x + y * y) < 0.04f && z > 0.0f && z < 0.0615f ? 1 : 0;
  }
  return n;
}

TEST(HandPour, TeaLeavesTheSpoutOnlyPastThePouringAngleAndTheCupFills) {
  const SceneDesc scene = handPour();
  const float pouring = scene.emitters[0].startAngle;  // 30 degrees: no flow below it
  auto created = World::create(scene, 2);
  ASSERT_TRUE(created.ok()) << created.message();
  World& w = *created.value();
  // The hand takes the pot at once: to 20 degrees (short of pouring), at 0.6 s on to 50, at 2.0 s back to 10.
  ASSERT_TRUE(w.steer(kPot, 20.0f).ok());
  uint32_t cupBefore = 0;
  uint64_t emittedLast = 0;
  for (int frame = 1; frame <= 90; ++frame) {
    const double t = frame / 30.0;
    if (frame == 18) {
      ASSERT_TRUE(w.steer(kPot, 50.0f).ok());
    }
    if (frame == 60) {
      cupBefore = inCup(w);
      ASSERT_TRUE(w.steer(kPot, 10.0f).ok());
    }
    const float angleBefore = w.angle(kPot);
    w.advanceTo(t);
    const float angleAfter = w.angle(kPot);
    const uint64_t emitted = w.stats().emitted;
    // Tea leaves only in frames that reach past the pouring angle, and always in frames that stay well
    // past it (a quarter of the full flow or more, at least a layer a frame).
    if (emitted > emittedLast) {
      EXPECT_GT(std::max(angleBefore, angleAfter), pouring) << "tea left the spout at " << angleBefore << "-"
                                                            << angleAfter << " degrees, frame " << frame;
    }
    if (std::min(angleBefore, angleAfter) > pouring + 5.0f) {
      EXPECT_GT(emitted, emittedLast) << "frame " << frame;
    }
    emittedLast = emitted;
  }
  EXPECT_GT(emittedLast, 500u);
  EXPECT_NEAR(w.angle(kPot), 10.0f, 1e-4f);
  EXPECT_GT(inCup(w), cupBefore) << "what was in flight lands in the cup";
  EXPECT_GT(cupBefore, 300u);
}

TEST(HandPour, RefillAndEmpty) {
  SceneDesc scene = handPour();
  scene.emitters[0].volume = 2e-6f;  // 2 ml: spent within the first second of full flow
  auto w = std::move(World::create(scene, 2).value());
  ASSERT_TRUE(w->steer(kPot, 55.0f).ok());
  w->advanceTo(1.5);
  const uint64_t spent = w->stats().emitted;
  w->advanceTo(2.0);
  EXPECT_EQ(w->stats().emitted, spent) << "an empty pot pours nothing";
  w->refill();
  w->advanceTo(2.5);
  EXPECT_GT(w->stats().emitted, spent) << "a refilled pot pours again";
  w->removeAllParticles();
  EXPECT_EQ(w->particles().size(), 0u);
  w->refill();
  w->advanceTo(3.0);
  EXPECT_GT(w->particles().size(), 0u) << "the run goes on, pouring into the emptied cup";
  EXPECT_FALSE(w->steer(0, 30.0f).ok()) << "the table has no motion to steer";
}

TEST(InputLog, ARecordedLogReplaysToTheSameState) {
  const SceneDesc scene = handPour();
  // Live: events at frame boundaries, logged with the time they acted at.
  auto live = std::move(World::create(scene, 2).value());
  InputLog log;
  auto act = [&](World& ioW, InputEvent inE) {
    inE.time = ioW.time();
    ASSERT_TRUE(applyInput(ioW, inE).ok());
    log.events.push_back(inE);
  };
  for (int frame = 1; frame <= 60; ++frame) {
    if (frame == 3) act(*live, {InputEvent::Kind::Tilt, 0.0, 2, 52.0f});
    if (frame == 35) act(*live, {InputEvent::Kind::Tilt, 0.0, 2, 40.0f});
    if (frame == 45) act(*live, {InputEvent::Kind::Empty});
    if (frame == 50) act(*live, {InputEvent::Kind::Refill});
    if (frame == 52) act(*live, {InputEvent::Kind::Effect, 0.0, 0, 0.0f});      // viscosity off
    if (frame == 55) act(*live, {InputEvent::Kind::Tolerance, 0.0, 0, 0.001f});
    if (frame == 56) act(*live, {InputEvent::Kind::Temperature, 0.0, 0, 60.0f});
    live->advanceTo(frame / 30.0);
  }
  // Replayed from the log's text.
  auto parsed = parseInputLog(formatInputLog(log), "live.inputs");
  ASSERT_TRUE(parsed.ok()) << parsed.message();
  ASSERT_EQ(parsed.value().events.size(), 7u);
  auto replay = std::move(World::create(scene, 2).value());
  std::size_t next = 0;
  for (int frame = 1; frame <= 60; ++frame) {
    ASSERT_TRUE(applyInputs(*replay, parsed.value(), next).ok());
    replay->advanceTo(frame / 30.0);
  }
  EXPECT_EQ(next, 7u);
  EXPECT_FALSE(replay->effectOn(0));
  EXPECT_EQ(replay->particles().size(), live->particles().size());
  EXPECT_EQ(replay->stateHash(), live->stateHash());
}

TEST(HandPour, AnEffectSwitchedOffRunsNothingUntilSwitchedOn) {
  auto s = loadScene(std::string(SPH_SCENES_DIR) + "/pour.json");
  ASSERT_TRUE(s.ok());
  auto w = std::move(World::create(s.value(), 2).value());
  std::size_t steam = 0;
  while (steam < w->effects().size() && std::string_view(w->effects()[steam]->type()) != "steam") ++steam;
  ASSERT_LT(steam, w->effects().size()) << "the pour lists steam";
  w->advanceTo(1.2);
  const uint64_t airSteps = w->airField()->steps;
  ASSERT_GT(airSteps, 30u);
  ASSERT_TRUE(w->setEffectOn(steam, false).ok());
  w->advanceTo(2.0);
  EXPECT_EQ(w->airField()->steps, airSteps) << "steam switched off steps no air";
  ASSERT_TRUE(w->setEffectOn(steam, true).ok());
  w->advanceTo(2.5);
  EXPECT_GT(w->airField()->steps, airSteps + 10) << "and steps it again once on";
  EXPECT_FALSE(w->setEffectOn(w->effects().size(), false).ok());
}

TEST(InputLog, BadLogsAreRefusedWithTheLine) {
  EXPECT_NE(parseInputLog("hello\n", "a.inputs").message().find("a.inputs: line 1: expected \"teapour input log 1\""),
            std::string::npos);
  const auto bad = parseInputLog("teapour input log 1\n0.5 tilt 2 40\n0.2 refill\nx\n1.0 pour\n1.1 tilt 2\n1.2 empty now\n",
                                 "b.inputs");
  ASSERT_FALSE(bad.ok());
  const std::string m = bad.message();
  EXPECT_NE(m.find("b.inputs: line 3: times must not decrease"), std::string::npos) << m;
  EXPECT_NE(m.find("b.inputs: line 4: expected a time in seconds"), std::string::npos) << m;
  EXPECT_NE(m.find("b.inputs: line 5: unknown event \"pour\"; valid: tilt, refill, empty, effect, tolerance, temperature, end"), std::string::npos) << m;
  EXPECT_NE(m.find("b.inputs: line 6: expected \"tilt <collider index> <degrees"), std::string::npos) << m;
  EXPECT_NE(m.find("b.inputs: line 7: unexpected \"now\""), std::string::npos) << m;
  EXPECT_FALSE(readInputLog("/nonexistent/x.inputs").ok());
  EXPECT_NE(parseInputLog("teapour input log 1\n1 end\n2 refill\n", "c.inputs").message().find("line 3: nothing may follow"),
            std::string::npos);
  const auto ended = parseInputLog("teapour input log 1\n0.5 refill\n2.25 end\n", "d.inputs");
  ASSERT_TRUE(ended.ok()) << ended.message();
  EXPECT_EQ(ended.value().end, 2.25);
}

}  // namespace
}  // namespace sph
