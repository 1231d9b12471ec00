// ParticleStore: every per-particle column, structure-of-arrays, and the one place that reorders them.
//
//   column  posX | posY | posZ | velX | ... | <registered by a stage> ...
//   memory  [0 .. size) live particles, then zeroed padding up to capacity (a multiple of 16 words,
//           plus 16 spare words), so a W-lane load that starts at any live index stays in bounds.
//
// Columns are Persistent (state carried across steps: moved by permute and compact) or Scratch
// (recomputed every step before use: density, pressure, accelerations; permute leaves them alone, which
// saves their bandwidth). A stage that needs its own column registers it once with addColumn and keeps
// the ColumnId; it can never forget to reorder it, because permute walks every persistent column.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/aligned_buffer.h"

namespace sph {

class TaskPool;

/// Element type of a column (both are 4 bytes).
enum class ColumnKind : uint8_t { Float, Uint };
/// Whether a column's values survive from one step to the next.
enum class Persistence : uint8_t { Persistent, Scratch };

/// Handle of a column in one ParticleStore.
struct ColumnId {
  uint16_t index = 0xffff;
  friend bool operator==(ColumnId, ColumnId) = default;
};

/// Structure-of-arrays particle storage with aligned, padded columns.
class ParticleStore {
 public:
  // Built-in columns, registered in this order by the constructor.
  static constexpr ColumnId kPosX{0}, kPosY{1}, kPosZ{2};     ///< position [m]
  static constexpr ColumnId kVelX{3}, kVelY{4}, kVelZ{5};     ///< velocity [m/s]
  static constexpr ColumnId kAccX{6}, kAccY{7}, kAccZ{8};     ///< acceleration [m/s^2] (scratch)
  static constexpr ColumnId kDensity{9};                      ///< density [kg/m^3] (scratch)
  static constexpr ColumnId kPressure{10};                    ///< pressure [Pa] (scratch)
  static constexpr ColumnId kMass{11};                        ///< mass [kg]
  static constexpr ColumnId kId{12};                          ///< stable particle id (uint)
  static constexpr uint16_t kBuiltinCount = 13;

  ParticleStore();

  /// Registers a column (zero-filled); a name may be registered once.
  ColumnId addColumn(std::string_view inName, ColumnKind inKind, Persistence inPersistence);
  /// The column with this name, if any.
  std::optional<ColumnId> findColumn(std::string_view inName) const;
  /// Number of registered columns.
  uint16_t columnCount() const { return static_cast<uint16_t>(m_columns.size()); }
  /// Name of a column.
  const std::string& columnName(ColumnId inId) const { return m_columns[inId.index].name; }

  /// Live particle count.
  uint32_t size() const { return m_size; }
  /// Words allocated per column (>= size + 16).
  uint32_t capacity() const { return m_capacity; }
  /// Resizes every column; new particles are zero in every column. Never shrinks the allocation.
  void resize(uint32_t inSize);
  /// Appends inCount zeroed particles and returns the index of the first.
  uint32_t append(uint32_t inCount);

  /// Raw column pointers, valid for [0, capacity).
  float* floats(ColumnId inId) { return m_columns[inId.index].data.floats(); }
  const float* floats(ColumnId inId) const { return m_columns[inId.index].data.floats(); }
  uint32_t* uints(ColumnId inId) { return m_columns[inId.index].data.data(); }
  const uint32_t* uints(ColumnId inId) const { return m_columns[inId.index].data.data(); }
  /// Live span of a float column.
  std::span<float> floatSpan(ColumnId inId) { return {floats(inId), m_size}; }
  std::span<const float> floatSpan(ColumnId inId) const { return {floats(inId), m_size}; }

  /// Reorders every persistent column: new[i] = old[inPerm[i]]. inPerm must be a permutation of [0, size).
  void permute(const TaskPool& inPool, std::span<const uint32_t> inPerm);
  /// Keeps only particles with inKeep[i] != 0, preserving order, in every persistent column.
  void compact(std::span<const uint8_t> inKeep);

  /// Bytes held by all columns (including permute's spare buffers).
  std::size_t bytes() const;

 private:
  struct Column {
    std::string name;
    ColumnKind kind;
    Persistence persistence;
    AlignedBuffer data;
    AlignedBuffer spare;  ///< permute's destination, swapped with data afterwards
  };
  void grow(uint32_t inSize);

  std::vector<Column> m_columns;
  uint32_t m_size = 0;
  uint32_t m_capacity = 0;
};

}  // namespace sph
