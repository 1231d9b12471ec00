// The probes (see probes.h), each one pass over the particles.
#include "probes/probes.h"

#include <algorithm>

namespace sph {

const std::vector<std::string_view>& probeNames() {
  // Indexed by ProbeType; a function-local constant, never modified.
  static const std::vector<std::string_view> kNames = {"surge_front", "column_height"};
  return kNames;
}

const char* probeName(ProbeType inType) { return probeNames()[static_cast<std::size_t>(inType)].data(); }

namespace {

/// Both dam-break probes measure against the first block, the column before it collapses.
float measure(ProbeType inType, const SceneDesc& inScene, const ParticleStore& inStore) {
  if (inScene.blocks.empty() || inStore.size() == 0) return 0.0f;
  const BlockDesc& first = inScene.blocks[0];
  const float* x = inStore.floats(ParticleStore::kPosX);
  const float* z = inStore.floats(ParticleStore::kPosZ);
  const uint32_t n = inStore.size();
  if (inType == ProbeType::SurgeFront) {
    float front = -1e30f;
    for (uint32_t i = 0; i < n; ++i) front = std::max(front, x[i]);
    return front - first.min.x;
  }
  float column = -1e30f;
  for (uint32_t i = 0; i < n; ++i)
    if (x[i] < first.min.x + 2.0f * inScene.fluid.spacing) column = std::max(column, z[i]);
  return column > -1e29f ? column - first.min.z : 0.0f;
}

}  // namespace

std::vector<float> measureProbes(const SceneDesc& inScene, const ParticleStore& inStore) {
  std::vector<float> values;
  for (ProbeType p : inScene.probes) values.push_back(measure(p, inScene, inStore));
  return values;
}

}  // namespace sph
