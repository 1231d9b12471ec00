// The effect registry: one constant table of every effect and its parameters (see effect.h).
#include <cmath>
#include <sstream>

#include "effects/effect.h"

namespace sph {
namespace {

std::string fmt(float inV) {
  std::ostringstream s;
  s << inV;
  return s.str();
}

}  // namespace

const std::vector<EffectInfo>& effectRegistry() {
  // Function-local constant: built once, never modified, no global mutable state.
  static const std::vector<EffectInfo> kRegistry = {
      {"viscosity",
       "Laminar viscosity, Mueller et al. 2003 eq. (22) Laplacian, as an acceleration",
       {{"nu", 1e-3f, 0.0f, 1.0f, "kinematic viscosity [m^2/s] (water 1e-6; 1e-3..1e-2 damps coarse WCSPH)"}},
       &makeViscosityMuller2003},
      {"xsph",
       "XSPH velocity smoothing, Monaghan 1989: v_i += c sum_j (m_j/rho_j) (v_j - v_i) W_ij",
       {{"c", 0.05f, 0.0f, 1.0f, "smoothing strength (0 = off, 0.01..0.1 typical)"}},
       &makeXsph},
  };
  return kRegistry;
}

const EffectInfo* findEffect(std::string_view inType) {
  for (const EffectInfo& e : effectRegistry())
    if (inType == e.type) return &e;
  return nullptr;
}

Result<std::unique_ptr<Effect>> createEffect(const EffectDesc& inDesc, ParticleStore& ioStore,
                                             const std::string& inWhere) {
  Errors errors;
  const EffectInfo* info = findEffect(inDesc.type);
  if (info == nullptr) {
    std::string names;
    for (const EffectInfo& e : effectRegistry()) names += std::string(names.empty() ? "" : ", ") + e.type;
    errors.push_back(inWhere + "/type: unknown effect '" + inDesc.type + "'; valid types: " + names);
    return errors;
  }
  std::vector<float> values;
  for (const EffectParam& p : info->params) values.push_back(p.defaultValue);
  for (const auto& [name, value] : inDesc.params) {
    bool found = false;
    for (std::size_t k = 0; k < info->params.size(); ++k) {
      const EffectParam& p = info->params[k];
      if (name != p.name) continue;
      found = true;
      if (!std::isfinite(value) || value < p.minValue || value > p.maxValue) {
        errors.push_back(inWhere + "/" + name + ": expected a number in [" + fmt(p.minValue) + ", " +
                         fmt(p.maxValue) + "], found " + fmt(value) + " (" + p.description + ")");
      }
      values[k] = value;
    }
    if (!found) {
      std::string names;
      for (const EffectParam& p : info->params) names += std::string(names.empty() ? "" : ", ") + p.name;
      errors.push_back(inWhere + "/" + name + ": unknown parameter of effect '" + inDesc.type +
                       "'; valid: type, " + names);
    }
  }
  if (!errors.empty()) return errors;
  return info->create(values, ioStore);
}

}  // namespace sph
