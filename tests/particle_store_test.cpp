// ParticleStore: alignment and padding of every column, permute keeps every persistent column aligned
// with the others, scratch columns are left alone, compact keeps order, growth preserves data.
#include "particles/particle_store.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "core/parallel.h"

namespace sph {

TEST(ParticleStore, ColumnsAreAlignedAndPadded) {
  ParticleStore s;
  const ColumnId extra = s.addColumn("kappa", ColumnKind::Float, Persistence::Persistent);
  for (uint32_t n : {0u, 1u, 15u, 16u, 17u, 1000u}) {
    s.resize(n);
    EXPECT_GE(s.capacity(), n + 16u);
    EXPECT_EQ(s.capacity() % 16u, 0u);
    for (uint16_t c = 0; c < s.columnCount(); ++c) {
      if (s.capacity() == 0) continue;
      EXPECT_EQ(reinterpret_cast<uintptr_t>(s.floats(ColumnId{c})) % 64u, 0u) << s.columnName(ColumnId{c});
    }
    for (uint32_t i = n; i < s.capacity(); ++i) ASSERT_EQ(s.floats(extra)[i], 0.0f);
  }
}

TEST(ParticleStore, DuplicateColumnNameIsRejected) {
  ParticleStore s;
  EXPECT_THROW(s.addColumn("density", ColumnKind::Float, Persistence::Scratch), std::logic_error);
  EXPECT_TRUE(s.findColumn("pos_x").has_value());
  EXPECT_FALSE(s.findColumn("nope").has_value());
}

TEST(ParticleStore, PermuteMovesEveryPersistentColumnTogether) {
  for (int threads : {1, 2}) {
    TaskPool pool(threads);
    ParticleStore s;
    const ColumnId kappa = s.addColumn("kappa", ColumnKind::Float, Persistence::Persistent);
    const ColumnId scratch = s.addColumn("tmp", ColumnKind::Float, Persistence::Scratch);
    const uint32_t n = 50000;
    s.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
      s.uints(ParticleStore::kId)[i] = i;
      for (uint16_t c = 0; c < s.columnCount(); ++c)
        if (ColumnId{c} != ParticleStore::kId) s.floats(ColumnId{c})[i] = float(i) * 10.0f + float(c);
    }
    std::vector<uint32_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0u);
    std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
    s.permute(pool, perm);
    ASSERT_EQ(s.size(), n);
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t id = s.uints(ParticleStore::kId)[i];
      ASSERT_EQ(id, perm[i]);
      for (ColumnId c : {ParticleStore::kPosX, ParticleStore::kVelZ, ParticleStore::kMass, kappa})
        ASSERT_EQ(s.floats(c)[i], float(id) * 10.0f + float(c.index));
      // Scratch is recomputed each step, so permute leaves it where it was.
      ASSERT_EQ(s.floats(scratch)[i], float(i) * 10.0f + float(scratch.index));
    }
  }
}

TEST(ParticleStore, CompactKeepsOrderAndGrowPreservesData) {
  ParticleStore s;
  s.resize(10);
  for (uint32_t i = 0; i < 10; ++i) s.floats(ParticleStore::kPosY)[i] = float(i);
  const uint32_t first = s.append(5000);  // forces a reallocation
  EXPECT_EQ(first, 10u);
  for (uint32_t i = 0; i < 10; ++i) EXPECT_EQ(s.floats(ParticleStore::kPosY)[i], float(i));
  EXPECT_EQ(s.floats(ParticleStore::kPosY)[4000], 0.0f);
  s.resize(10);
  std::vector<uint8_t> keep = {1, 0, 1, 0, 1, 0, 1, 0, 1, 1};
  s.compact(keep);
  ASSERT_EQ(s.size(), 6u);
  const float expected[] = {0, 2, 4, 6, 8, 9};
  for (uint32_t i = 0; i < 6; ++i) EXPECT_EQ(s.floats(ParticleStore::kPosY)[i], expected[i]);
  EXPECT_EQ(s.floats(ParticleStore::kPosY)[6], 0.0f);
}

}  // namespace sph
