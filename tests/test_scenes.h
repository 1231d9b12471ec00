// Small scenes built in code for the physics tests (fast enough for the default suite).
#pragma once

#include "sph/scene.h"

namespace sph::test {

/// A scene with one block [lo, hi] at spacing s, no colliders, no effects.
inline SceneDesc blockScene(Vec3 inLo, Vec3 inHi, float inSpacing) {
  SceneDesc s;
  s.name = "test";
  s.fluid.spacing = inSpacing;
  s.blocks.push_back({inLo, inHi, {0, 0, 0}});
  return s;
}

/// An open box collider.
inline ColliderDesc openBox(Vec3 inLo, Vec3 inHi, float inThickness) {
  ColliderDesc c;
  c.type = ColliderType::OpenBox;
  c.min = inLo;
  c.max = inHi;
  c.thickness = inThickness;
  return c;
}

/// A horizontal ground plane at height z.
inline ColliderDesc ground(float inZ) {
  ColliderDesc c;
  c.type = ColliderType::Plane;
  c.point = {0, 0, inZ};
  c.normal = {0, 0, 1};
  return c;
}

}  // namespace sph::test
