// Probes: the dam break's surge front and residual column, measured on particles placed by hand, in the
// order the scene lists them, and nothing for a scene that lists none.
#include <gtest/gtest.h>

#include "particles/particle_store.h"
#include "probes/probes.h"

namespace sph {
namespace {

SceneDesc damScene(std::vector<ProbeType> inProbes) {
  SceneDesc s;
  s.fluid.spacing = 0.01f;
  s.blocks.push_back({{0.1f, 0.0f, 0.05f}, {0.2f, 0.1f, 0.25f}, {0, 0, 0}});
  s.probes = std::move(inProbes);
  return s;
}

void place(ParticleStore& ioStore, const std::vector<Vec3>& inPoints) {
  const uint32_t first = ioStore.append(static_cast<uint32_t>(inPoints.size()));
  for (std::size_t k = 0; k < inPoints.size(); ++k) {
    ioStore.floats(ParticleStore::kPosX)[first + k] = inPoints[k].x;
    ioStore.floats(ParticleStore::kPosY)[first + k] = inPoints[k].y;
    ioStore.floats(ParticleStore::kPosZ)[first + k] = inPoints[k].z;
  }
}

TEST(Probes, SurgeFrontAndColumnHeightAgainstTheFirstBlock) {
  ParticleStore store;
  // The front is the largest x; the column counts only particles within 2 s = 2 cm of the block's min-x
  // side (x < 0.12), so the tall particle at x = 0.13 is not the column.
  place(store, {{0.105f, 0.05f, 0.15f}, {0.115f, 0.05f, 0.18f}, {0.13f, 0.05f, 0.30f}, {0.42f, 0.05f, 0.06f}});
  const std::vector<float> v = measureProbes(damScene({ProbeType::SurgeFront, ProbeType::ColumnHeight}), store);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_FLOAT_EQ(v[0], 0.42f - 0.1f);
  EXPECT_FLOAT_EQ(v[1], 0.18f - 0.05f);
  // The scene's order is the columns' order.
  const std::vector<float> w = measureProbes(damScene({ProbeType::ColumnHeight, ProbeType::SurgeFront}), store);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_FLOAT_EQ(w[0], v[1]);
  EXPECT_FLOAT_EQ(w[1], v[0]);
}

TEST(Probes, ASceneWithoutProbesMeasuresNothing) {
  ParticleStore store;
  place(store, {{0.105f, 0.05f, 0.15f}});
  EXPECT_TRUE(measureProbes(damScene({}), store).empty());
  EXPECT_STREQ(probeName(ProbeType::SurgeFront), "surge_front");
  EXPECT_STREQ(probeName(ProbeType::ColumnHeight), "column_height");
}

}  // namespace
}  // namespace sph
