// Optional per-particle effects that a scene switches on by name (after SPlisHSPlasH's non-pressure force
// plugins, without their singletons). The registry (effect_registry.cpp) is one constant table: type name,
// description, and each parameter's name, default, range and meaning; the scene loader validates against
// it. An effect registers its own columns when it is created, so a scene that does not list it pays
// neither time nor memory. Effects run in the order the scene lists them, at their stage of the step.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "colliders/near_walls.h"
#include "core/parallel.h"
#include "grid/pair_list.h"
#include "sph/result.h"
#include "kernels/sph_kernels.h"
#include "passes/fluid_view.h"
#include "sph/scene.h"

namespace sph {

struct AirField;
struct Primitive;
class WallKernelTable;

/// Where in the step an effect runs.
enum class EffectStage : uint8_t {
  Forces,    ///< after the pressure force: adds to the acceleration columns
  Velocity,  ///< after the velocity update, before the position update: filters velocities
};

/// What an effect may read and write during one step.
struct EffectContext {
  const TaskPool& pool;
  const FluidView& view;
  KernelType kernel;
  float h;
  float dt;
  NeighbourSource neighbours;  ///< the grid, and a pair list where the step has one that matches the state
  double time;                 ///< simulated time at the start of the step [s]
  const std::vector<Primitive>& prims;  ///< the solids, posed for the start of the step (collider k is prims[k])
  const WallKernelTable& wallTable;     ///< the walls' kernel fraction (empty without solids)
  /// Per particle, the wall pieces within h as this step's density pass found them (EffectNeeds::
  /// nearWalls; null unless an effect asks, and outside the forces stage).
  const NearWalls* nearWalls = nullptr;
};

/// What an effect may read when it is created.
struct EffectSetup {
  ParticleStore& store;                 ///< where it registers its columns
  const SceneDesc& scene;
  const std::vector<Primitive>& prims;  ///< the solids at their t = 0 pose
  float h;                              ///< support radius [m]
  /// The effects listed before this one, for an effect that builds on another (steam on heat).
  const std::vector<std::unique_ptr<class Effect>>& earlier;
};

/// What an effect reads beyond its own particle, declared so that the step decides how to serve it.
struct EffectNeeds {
  /// Sums over the neighbours' velocities and volumes at their distances |x_ij|: the step may hand it a
  /// pair list with distances (NeighbourSource::pairList) instead of the cells.
  bool neighbourVelocities = false;
  /// > 0: the effect's acceleration is exactly nu sum_j V_j (v_j - v_i) lap W_visc(r_ij) (Mueller et al.
  /// 2003 eq. 22) with this nu, so a neighbour pass that the step runs anyway may add it in place of apply()
  /// (the sum is the same up to rounding).
  float viscosityNu = 0.0f;
  /// The wall pieces within h of each particle: the density pass, which samples every solid anyway, then
  /// keeps them (EffectContext::nearWalls), so a force effect does not sample the solids again.
  bool nearWalls = false;
  /// Sums over the pair list's G_ij = m_j grad W_ij at its distances |x_ij| (a DFSPH step): the list then
  /// stores them (PairBlock::r).
  bool pairDistances = false;
};

/// An optional effect.
class Effect {
 public:
  virtual ~Effect() = default;
  virtual const char* type() const = 0;
  virtual EffectStage stage() const = 0;
  /// Runs the effect over all particles.
  virtual void apply(const EffectContext& inCtx) = 0;
  /// Where a step's neighbour pass took the effect's fluid sum in place of apply() (EffectNeeds::
  /// viscosityNu), what it leaves to the effect (the viscosity's walls); runs in apply()'s place.
  virtual void applyBeyondFused(const EffectContext&) {}
  /// Largest stable step this effect allows for support radius h (infinity when unconstrained).
  virtual float maxTimeStep(float) const { return 1e30f; }
  /// What it reads (EffectNeeds); the default reads nothing beyond its own particle.
  virtual EffectNeeds needs() const { return {}; }
  /// State it carries between steps outside its particle columns (which the store saves), for
  /// checkpoints; validState() says whether bytes are such a state, before setState() takes them.
  virtual std::vector<uint8_t> state() const { return {}; }
  virtual bool validState(std::span<const uint8_t> inBytes) const { return inBytes.empty(); }
  virtual void setState(std::span<const uint8_t>) {}
  /// Particles [inFirst, inFirst + inCount) were just added by a block or an emitter whose fluid is at
  /// inTemperature [deg C]: an effect with columns of its own sets their starting values.
  virtual void particlesAdded(ParticleStore&, uint32_t /*inFirst*/, uint32_t /*inCount*/, float /*inTemperature*/) {}
  /// A field on a grid that the effect simulates and renderers draw (the steam's air), or nullptr.
  virtual const AirField* airField() const { return nullptr; }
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
  Result<std::unique_ptr<Effect>> (*create)(const std::vector<float>& inValues, const EffectSetup& inSetup);
  const char* after = nullptr;     ///< an effect that must be listed before this one (its create() reads it)
  const char* afterWhy = nullptr;  ///< why, for the error message
};

/// Every effect teapour has, in a fixed order.
const std::vector<EffectInfo>& effectRegistry();
/// The entry for a type name, or nullptr.
const EffectInfo* findEffect(std::string_view inType);
/// The parameter values of an effect a scene asked for, defaults filled in, or errors naming each
/// unknown type, unknown parameter and value out of range; inWhere prefixes them ("scene.json: /effects/1").
Result<std::vector<float>> effectValues(const EffectDesc& inDesc, const std::string& inWhere);
/// The error when an effect of type inType needs one listed before it that inEarlier (the types listed before
/// it) lacks, naming the fix; empty when nothing is missing. The loader and createEffect both ask.
std::string missingPrerequisite(std::string_view inType, const std::vector<std::string_view>& inEarlier);
/// Creates the effect a scene asked for (effectValues' checks, then what the effect itself needs).
Result<std::unique_ptr<Effect>> createEffect(const EffectDesc& inDesc, const EffectSetup& inSetup,
                                             const std::string& inWhere);

Result<std::unique_ptr<Effect>> makeViscosityMuller2003(const std::vector<float>& inValues, const EffectSetup& inSetup);
Result<std::unique_ptr<Effect>> makeXsph(const std::vector<float>& inValues, const EffectSetup& inSetup);
Result<std::unique_ptr<Effect>> makeHeatCleary1999(const std::vector<float>& inValues, const EffectSetup& inSetup);
Result<std::unique_ptr<Effect>> makeSurfaceTensionAkinci2013(const std::vector<float>& inValues, const EffectSetup& inSetup);
Result<std::unique_ptr<Effect>> makeAdhesionAkinci2013(const std::vector<float>& inValues, const EffectSetup& inSetup);
Result<std::unique_ptr<Effect>> makeSteamStam1999(const std::vector<float>& inValues, const EffectSetup& inSetup);

}  // namespace sph
