// What the tea-look tests share: a world from a scene, the tea view of a preset, the real teacup on the
// table with tea on its floor, and a camera looking straight down into it.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "io/stl_loader.h"
#include "scene/scene_renderer.h"
#include "test_scenes.h"

namespace sph::gl::test {

inline std::unique_ptr<World> makeWorld(const SceneDesc& inScene) {
  auto w = World::create(inScene, 1);
  EXPECT_TRUE(w.ok()) << w.message();
  return w.ok() ? std::move(w.value()) : nullptr;
}

inline ViewOptions teaView(const char* inPreset = "realtime") {
  ViewOptions v;
  v.look = Look::Tea;
  v.quality = qualityPreset(inPreset).value();
  return v;
}

/// The real teacup on a table with still tea of height inDepth on its floor (z = 6.5 mm): a block 3.2 cm
/// square in the middle, or (inWholeFloor) a cylinder over the whole floor, clipped to the cup's wall.
inline SceneDesc cupScene(float inDepth, bool inWholeFloor = false) {
  const float s = 0.0025f, half = inWholeFloor ? 0.03f : 0.016f;
  SceneDesc scene = sph::test::blockScene({-half, -half, 0.0065f}, {half, half, 0.0065f + inDepth}, s);
  if (inWholeFloor) scene.blocks[0].shape = BlockShape::Cylinder;
  scene.blocks[0].clearOfWalls = inWholeFloor;
  scene.colliders.push_back(sph::test::ground(0.0f));
  ColliderDesc cup;
  cup.type = ColliderType::Mesh;
  cup.file = std::string(SPH_SCENES_DIR) + "/meshes/teacup.stl";
  cup.thickness = s;
  scene.colliders.push_back(cup);
  std::vector<std::string> warnings;
  EXPECT_TRUE(loadMeshes(scene.colliders, warnings).ok());
  return scene;
}

/// Looking straight down into the cup.
inline OrbitCamera topCamera() {
  OrbitCamera c;
  c.target = {0.0f, 0.0f, 0.01f};
  c.yaw = -1.2f;
  c.pitch = 1.45f;
  c.distance = 0.22f;
  return c;
}

}  // namespace sph::gl::test
