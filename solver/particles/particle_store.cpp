// ParticleStore: growth, permutation and compaction of all columns at once (see particle_store.h).
#include "particles/particle_store.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "core/assert.h"
#include "core/parallel.h"

namespace sph {
namespace {

// Padding after the last live particle: a full 16-lane load from the last index stays inside the column.
constexpr uint32_t kPadWords = 16;

uint32_t paddedCapacity(uint32_t inSize) { return (inSize + 15u) / 16u * 16u + kPadWords; }

}  // namespace

ParticleStore::ParticleStore() {
  const Persistence P = Persistence::Persistent, S = Persistence::Scratch;
  addColumn("pos_x", ColumnKind::Float, P);
  addColumn("pos_y", ColumnKind::Float, P);
  addColumn("pos_z", ColumnKind::Float, P);
  addColumn("vel_x", ColumnKind::Float, P);
  addColumn("vel_y", ColumnKind::Float, P);
  addColumn("vel_z", ColumnKind::Float, P);
  addColumn("acc_x", ColumnKind::Float, S);
  addColumn("acc_y", ColumnKind::Float, S);
  addColumn("acc_z", ColumnKind::Float, S);
  addColumn("density", ColumnKind::Float, S);
  addColumn("pressure", ColumnKind::Float, S);
  addColumn("mass", ColumnKind::Float, P);
  addColumn("id", ColumnKind::Uint, P);
  SPH_ASSERT(m_columns.size() == kBuiltinCount);
}

ColumnId ParticleStore::addColumn(std::string_view inName, ColumnKind inKind, Persistence inPersistence) {
  if (findColumn(inName)) throw std::logic_error("ParticleStore: column '" + std::string(inName) + "' exists");
  Column c{std::string(inName), inKind, inPersistence, AlignedBuffer(m_capacity), AlignedBuffer()};
  m_columns.push_back(std::move(c));
  return ColumnId{static_cast<uint16_t>(m_columns.size() - 1)};
}

std::optional<ColumnId> ParticleStore::findColumn(std::string_view inName) const {
  for (std::size_t i = 0; i < m_columns.size(); ++i)
    if (m_columns[i].name == inName) return ColumnId{static_cast<uint16_t>(i)};
  return std::nullopt;
}

void ParticleStore::grow(uint32_t inSize) {
  if (paddedCapacity(inSize) <= m_capacity) return;
  // Geometric growth so that repeated emission appends stay amortised O(1).
  const uint32_t newCapacity = paddedCapacity(std::max(inSize, m_size + m_size / 2));
  for (Column& c : m_columns) {
    AlignedBuffer bigger(newCapacity);
    if (m_size > 0) std::memcpy(bigger.data(), c.data.data(), std::size_t(m_size) * 4);
    c.data = std::move(bigger);
    c.spare = AlignedBuffer();
  }
  m_capacity = newCapacity;
}

void ParticleStore::resize(uint32_t inSize) {
  grow(inSize);
  if (inSize < m_size) {
    // Zero the released tail so the padding invariant (zeros after size) holds.
    for (Column& c : m_columns) std::memset(c.data.data() + inSize, 0, std::size_t(m_size - inSize) * 4);
  }
  m_size = inSize;
}

uint32_t ParticleStore::append(uint32_t inCount) {
  const uint32_t first = m_size;
  resize(m_size + inCount);
  return first;
}

void ParticleStore::permute(const TaskPool& inPool, std::span<const uint32_t> inPerm) {
  SPH_ASSERT(inPerm.size() == m_size);
  std::vector<Column*> moved;
  for (Column& c : m_columns) {
    if (c.persistence != Persistence::Persistent) continue;
    if (c.spare.words() != m_capacity) c.spare.allocate(m_capacity);
    moved.push_back(&c);
  }
  const uint32_t* perm = inPerm.data();
  // One pass over the permutation per block, gathering every column: perm is read once, and because the
  // previous step left particles sorted, perm is close to the identity and the gathers stay in cache.
  // Blocks of 2 048 (as the passes' kStreamBlock): within a held step a 10 000-particle sort splits over both threads.
  inPool.parallelFor(m_size, 2048, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    for (Column* c : moved) {
      const uint32_t* src = c->data.data();
      uint32_t* dst = c->spare.data();
      for (uint32_t i = inBegin; i < inEnd; ++i) dst[i] = src[perm[i]];
    }
  });
  for (Column* c : moved) std::swap(c->data, c->spare);
}

void ParticleStore::compact(std::span<const uint8_t> inKeep) {
  SPH_ASSERT(inKeep.size() == m_size);
  uint32_t kept = 0;
  for (uint32_t i = 0; i < m_size; ++i) kept += inKeep[i] ? 1u : 0u;
  for (Column& c : m_columns) {
    uint32_t* d = c.data.data();
    uint32_t out = 0;
    for (uint32_t i = 0; i < m_size; ++i)
      if (inKeep[i]) d[out++] = d[i];
    std::memset(d + kept, 0, std::size_t(m_size - kept) * 4);
  }
  m_size = kept;
}

std::size_t ParticleStore::bytes() const {
  std::size_t total = 0;
  for (const Column& c : m_columns) total += (c.data.words() + c.spare.words()) * 4;
  return total;
}

}  // namespace sph
