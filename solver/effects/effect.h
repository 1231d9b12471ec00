// Optional per-particle effects that a scene switches on by name (after SPlisHSPlasH's non-pressure force
// plugins, without their singletons). The registry (effect_registry.cpp) is one constant table: type name,
// description, and each parameter's name, default, range and meaning; the scene loader validates against
// it. An effect registers its own columns when it is created, so a scene that does not list it pays
// neither time nor memory. Effects run in the order the scene lists them, at their stage of the step.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/parallel.h"
#include "core/result.h"
#include "grid/cell_grid.h"
#include "grid/pair_list.h"
#include "kernels/sph_kernels.h"
#include "passes/fluid_view.h"
#include "sph/scene.h"

namespace sph {

/// Where in the step an effect runs.
enum class EffectStage : uint8_t {
  Forces,    ///< after the pressure force: adds to the acceleration columns
  Velocity,  ///< after the velocity update, before the position update: filters velocities
};

/// What an effect may read and write during one step.
struct EffectContext {
  const TaskPool& pool;
  const CellGrid& grid;
  const FluidView& view;
  KernelType kernel;
  float h;
  float dt;
  ListedPairs listed{};  ///< set when the step's pair list (with distances) matches the current velocities
};

/// An optional effect.
class Effect {
 public:
  virtual ~Effect() = default;
  virtual const char* type() const = 0;
  virtual EffectStage stage() const = 0;
  /// Runs the effect over all particles.
  virtual void apply(const EffectContext& inCtx) = 0;
  /// Largest stable step this effect allows for support radius h (infinity when unconstrained).
  virtual float maxTimeStep(float) const { return 1e30f; }
  /// A Forces-stage effect that is a Mueller-2003 viscosity term may be summed inside the pressure-force
  /// neighbour loop instead of a pass of its own (one neighbour walk instead of two; the sum is the same
  /// up to rounding). Returns its kinematic viscosity, or 0 if it cannot be fused.
  virtual float fusedViscosity() const { return 0.0f; }
  /// True for an effect that sums over EffectContext::listed when it is set (DFSPH's pair list, which
  /// then also stores each pair's distance for it) instead of walking the cells.
  virtual bool readsPairList() const { return false; }
};

/// One parameter of an effect, declared once for the loader, the docs and the error messages.
struct EffectParam {
  const char* name;
  float defaultValue, minValue, maxValue;
  const char* description;
};

/// A registry entry.
struct EffectInfo {
  const char* type;
  const char* description;
  std::vector<EffectParam> params;
  std::unique_ptr<Effect> (*create)(const std::vector<float>& inValues, ParticleStore& ioStore);
};

/// Every effect teapour has, in a fixed order.
const std::vector<EffectInfo>& effectRegistry();
/// The entry for a type name, or nullptr.
const EffectInfo* findEffect(std::string_view inType);
/// Creates the effect a scene asked for; inWhere prefixes error messages (e.g. "scene.json: /effects/1").
Result<std::unique_ptr<Effect>> createEffect(const EffectDesc& inDesc, ParticleStore& ioStore,
                                             const std::string& inWhere);

std::unique_ptr<Effect> makeViscosityMuller2003(const std::vector<float>& inValues, ParticleStore& ioStore);
std::unique_ptr<Effect> makeXsph(const std::vector<float>& inValues, ParticleStore& ioStore);

}  // namespace sph
