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
       {{"nu", 1e-3f, 0.0f, 1.0f, "kinematic viscosity [m^2/s] (water 1e-6; 1e-3..1e-2 damps coarse WCSPH)"},
        {"walls", 0.0f, 0.0f, 1.0f, "1: the solids are no-slip walls for the viscosity, 0: free-slip, between: partial slip"}},
       &makeViscosityMuller2003},
      {"xsph",
       "XSPH velocity smoothing, Monaghan 1989: v_i += c sum_j (m_j/rho_j) (v_j - v_i) W_ij",
       {{"c", 0.05f, 0.0f, 1.0f, "smoothing strength (0 = off, 0.01..0.1 typical)"}},
       &makeXsph},
      {"surface_tension",
       "Surface tension, Akinci, Akinci & Teschner 2013: cohesion plus curvature between fluid particles, "
       "scaled to the coefficient sigma",
       {{"sigma", 0.065f, 0.0f, 10.0f, "surface tension [N/m] (tea at 80 C: 0.065; water at 20 C: 0.073)"}},
       &makeSurfaceTensionAkinci2013},
      {"adhesion",
       "Wetting, Akinci et al. 2013: each solid pulls the fluid near it by its collider's `adhesion`. "
       "Needs surface_tension first",
       {},
       &makeAdhesionAkinci2013,
       "surface_tension",
       "the wall's pull is measured against the fluid's own cohesion"},
      {"heat",
       "Temperature carried by the fluid: conduction (Cleary & Monaghan 1999), convection and evaporation to "
       "the room's air at the free surface, exchange with solids that have a heat capacity",
       {{"conductivity", 0.67f, 0.0f, 1e5f, "k [W/(m K)] (water at 80 C: 0.67; more mimics stirring)"},
        {"heat_capacity", 4190.0f, 100.0f, 1e5f, "c [J/(kg K)] of the fluid (water 4190)"},
        {"convection", 10.0f, 0.0f, 1e5f, "h_c [W/(m^2 K)] to the air at the free surface (still air over a cup: 5-25)"},
        {"evaporation", 1.0f, 0.0f, 10.0f, "factor on the evaporative flux from h_c by Chilton-Colburn (0 = none)"},
        {"interval", 1.0f / 30.0f, 1e-4f, 1.0f, "seconds between the effect's own steps"}},
       &makeHeatCleary1999},
      {"steam",
       "The air over the tea on a grid (stable fluids, Stam 1999; vorticity confinement, Fedkiw et al. 2001): "
       "vapour from the heat effect, buoyancy, entrainment by the tea, mist where it condenses. Needs heat first",
       {{"cell", 0.007f, 0.001f, 0.1f, "grid cell [m] (7 mm: the pour's steam at its real-time cost, PROFILING.md)"},
        {"interval", 1.0f / 30.0f, 1e-3f, 0.5f, "seconds between air steps"},
        {"rise", 0.10f, 0.0f, 10.0f, "height [m] of air kept above the solids"},
        {"margin", 0.03f, 0.0f, 10.0f, "air [m] kept around the solids on every side"},
        {"vorticity", 0.6f, 0.0f, 5.0f, "vorticity confinement epsilon (Fedkiw et al. 2001 eq. 11)"},
        {"noise", 0.02f, 0.0f, 1.0f, "curl-noise speed [m/s] for the scales the grid cannot hold (Bridson et al. 2007)"},
        {"noise_scale", 0.02f, 0.001f, 1.0f, "curl-noise length [m]"}},
       &makeSteamStam1999,
       "heat",
       "the tea's temperature sets what evaporates"},
  };
  return kRegistry;
}

const EffectInfo* findEffect(std::string_view inType) {
  for (const EffectInfo& e : effectRegistry())
    if (inType == e.type) return &e;
  return nullptr;
}

Result<std::vector<float>> effectValues(const EffectDesc& inDesc, const std::string& inWhere) {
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
  return values;
}

std::string missingPrerequisite(std::string_view inType, const std::vector<std::string_view>& inEarlier) {
  const EffectInfo* info = findEffect(inType);
  if (info == nullptr || info->after == nullptr) return {};
  for (std::string_view t : inEarlier)
    if (t == info->after) return {};
  return std::string(inType) + " needs the " + info->after + " effect listed before it (" + info->afterWhy +
         "): add {\"type\": \"" + info->after + "\"} ahead of it";
}

Result<std::unique_ptr<Effect>> createEffect(const EffectDesc& inDesc, const EffectSetup& inSetup,
                                             const std::string& inWhere) {
  auto values = effectValues(inDesc, inWhere);
  if (!values) return values.errors();
  std::vector<std::string_view> earlier;
  for (const auto& e : inSetup.earlier) earlier.push_back(e->type());
  if (const std::string missing = missingPrerequisite(inDesc.type, earlier); !missing.empty())
    return Errors{inWhere + "/type: " + missing};
  auto made = findEffect(inDesc.type)->create(values.value(), inSetup);
  if (!made) {
    Errors errors;
    for (const std::string& e : made.errors()) errors.push_back(inWhere + (e.starts_with("/") ? "" : ": ") + e);
    return errors;
  }
  return made;
}

}  // namespace sph
