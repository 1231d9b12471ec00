// Probes: measurements that only some scenes mean something by (the dam break's surge front and residual
// column against Martin & Moyce 1952), asked for by name in a scene's `probes` list and written as extra
// stats.csv columns. FrameStats holds only what every scene shares.
#pragma once

#include <string_view>
#include <vector>

#include "particles/particle_store.h"
#include "sph/scene.h"

namespace sph {

/// The probe's name in scenes and as a stats.csv column.
const char* probeName(ProbeType inType);
/// Every probe name, for the loader's error messages.
const std::vector<std::string_view>& probeNames();
/// Each of the scene's probes measured on the particles, in the scene's order.
std::vector<float> measureProbes(const SceneDesc& inScene, const ParticleStore& inStore);

}  // namespace sph
