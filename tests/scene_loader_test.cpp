// Scene loading: every shipped scene loads and builds; every bad fixture in tests/data fails with the
// messages listed in tests/data/bad_scenes.txt (file name and JSON path included), all at once.
#include "io/scene_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "colliders/collider.h"
#include "core/parallel.h"
#include "effects/effect.h"
#include "emitters/emitter.h"
#include "grid/cell_grid.h"
#include "particles/particle_store.h"
#include "sph/world.h"

namespace sph {
namespace {

const std::string kData = SPH_TEST_DATA_DIR;
const std::string kScenes = SPH_SCENES_DIR;

std::string trim(std::string inS) {
  while (!inS.empty() && std::isspace(static_cast<unsigned char>(inS.back()))) inS.pop_back();
  while (!inS.empty() && std::isspace(static_cast<unsigned char>(inS.front()))) inS.erase(inS.begin());
  return inS;
}

}  // namespace

TEST(SceneLoader, EveryShippedSceneLoadsAndBuilds) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kScenes)) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    auto scene = loadScene(entry.path().string());
    ASSERT_TRUE(scene.ok()) << scene.message();
    auto world = World::create(scene.value(), 1);
    ASSERT_TRUE(world.ok()) << entry.path() << ": " << world.message();
    EXPECT_TRUE(world.value()->particles().size() > 0 || !scene.value().emitters.empty()) << entry.path();
  }
  EXPECT_GE(count, 3);
}

TEST(SceneLoader, MinimalSceneGetsDefaults) {
  auto scene = loadScene(kData + "/good_minimal.json");
  ASSERT_TRUE(scene.ok()) << scene.message();
  EXPECT_EQ(scene.value().fluid.spacing, 0.02f);
  EXPECT_EQ(scene.value().solver.cfl, 0.25f);
  EXPECT_EQ(scene.value().neighborMode, NeighborMode::Exact);
  EXPECT_TRUE(scene.value().effects.empty());
}

TEST(SceneLoader, CameraIsReadWhereGivenAndUnsetOtherwise) {
  auto pour = loadScene(kScenes + "/pour.json");
  ASSERT_TRUE(pour.ok()) << pour.message();
  EXPECT_TRUE(pour.value().camera.set);
  EXPECT_GT(pour.value().camera.distance, 0.1f);
  EXPECT_GT(pour.value().camera.pitchDegrees, 0.0f);
  auto minimal = loadScene(kData + "/good_minimal.json");
  ASSERT_TRUE(minimal.ok());
  EXPECT_FALSE(minimal.value().camera.set);
}

TEST(SceneLoader, EveryBadFixtureFailsWithItsMessages) {
  std::ifstream list(kData + "/bad_scenes.txt");
  ASSERT_TRUE(list) << "missing bad_scenes.txt";
  std::map<std::string, std::vector<std::string>> expected;
  for (std::string line; std::getline(list, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto bar = line.find('|');
    ASSERT_NE(bar, std::string::npos) << line;
    expected[trim(line.substr(0, bar))].push_back(trim(line.substr(bar + 1)));
  }
  // Every bad_*.json has at least one expectation, so no fixture goes unchecked.
  for (const auto& entry : std::filesystem::directory_iterator(kData)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("bad_", 0) == 0 && entry.path().extension() == ".json") {
      EXPECT_TRUE(expected.count(name)) << name;
    }
  }
  for (const auto& [file, substrings] : expected) {
    auto scene = loadScene(kData + "/" + file);
    ASSERT_FALSE(scene.ok()) << file << " loaded but should fail";
    const std::string all = scene.message();
    for (const std::string& sub : substrings) EXPECT_NE(all.find(sub), std::string::npos) << file << ": wanted '" << sub << "' in:\n" << all;
    // Messages name the file.
    for (const std::string& e : scene.errors()) EXPECT_NE(e.find(file), std::string::npos) << e;
  }
}

// A cylinder block keeps the lattice points inside the ellipse inscribed in its box; clear of walls, it
// also drops those within s/2 of a collider (here a sphere standing in the block, and the box's floor).
TEST(SceneLoader, CylinderBlockClearOfWallsFollowsTheWalls) {
  const char* kJson = R"({ "duration": 0.1, "fluid": { "spacing": 0.01 },
    "colliders": [ { "type": "sphere", "center": [0, 0, 0.1], "radius": 0.05 },
                   { "type": "plane", "point": [0, 0, 0.004], "normal": [0, 0, 1] } ],
    "blocks": [ { "min": [-0.1, -0.2, 0], "max": [0.1, 0.2, 0.2], "shape": "cylinder", "clear_of_walls": true },
                { "min": [0.3, 0, 0], "max": [0.4, 0.1, 0.1], "shape": "cylinder" } ] })";
  const std::string path = ::testing::TempDir() + "/cylinder_block.json";
  std::ofstream(path) << kJson;
  auto scene = loadScene(path);
  ASSERT_TRUE(scene.ok()) << scene.message();
  auto world = World::create(scene.value(), 1);
  ASSERT_TRUE(world.ok()) << world.message();
  const ParticleStore& st = world.value()->particles();
  uint32_t first = 0, second = 0;
  for (uint32_t i = 0; i < st.size(); ++i) {
    const float x = st.floats(ParticleStore::kPosX)[i], y = st.floats(ParticleStore::kPosY)[i],
                z = st.floats(ParticleStore::kPosZ)[i];
    if (x < 0.2f) {
      ++first;
      EXPECT_LE((x / 0.1f) * (x / 0.1f) + (y / 0.2f) * (y / 0.2f), 1.0f) << "outside the cylinder";
      for (const Primitive& p : world.value()->primitives()) {
        Vec3 n;
        EXPECT_GE(p.distance(x, y, z, n), 0.005f - 1e-6f) << "closer than s/2 to a wall at " << x << " " << y << " " << z;
      }
    } else {
      ++second;
      const float u = (x - 0.35f) / 0.05f, v = (y - 0.05f) / 0.05f;
      EXPECT_LE(u * u + v * v, 1.0f);
    }
  }
  // Lattice 20 x 40 x 20 = 16 000; the ellipse keeps ~pi/4 of it, the sphere (~52 points) and the
  // floor's first layer (z = 0.005 < 0.004 + s/2: 1/20 of it) go.
  EXPECT_GT(first, 0.70 * 16000 * 0.785);
  EXPECT_LT(first, 0.95 * 16000 * 0.785);
  // No walls are consulted for the plain cylinder: 10 x 10 x 10 lattice, ~pi/4 kept.
  EXPECT_GT(second, 700u);
  EXPECT_LT(second, 860u);
}

// A bound derived from a float setting accepts the value it prints as: thickness 0.001 is half of the
// spacing 0.002 (0.00100000005 once the float spacing is widened), 0.0009 is not.
TEST(SceneLoader, BoundFromAFloatSettingAcceptsItsPrintedValue) {
  const std::string stl = kData + "/stl/good_cube_binary.stl";
  for (const auto& [thickness, ok] : {std::pair{"0.001", true}, std::pair{"0.0009", false}}) {
    const std::string json = std::string(R"({ "duration": 0.1, "fluid": { "spacing": 0.002 },
      "colliders": [ { "type": "mesh", "file": ")") + stl + R"(", "thickness": )" + thickness + R"( } ],
      "blocks": [ { "min": [2, 2, 2], "max": [2.01, 2.01, 2.01] } ] })";
    const std::string path = ::testing::TempDir() + "/thickness_bound.json";
    std::ofstream(path) << json;
    auto scene = loadScene(path);
    EXPECT_EQ(scene.ok(), ok) << thickness << ": " << (scene.ok() ? std::string("loaded") : scene.message());
  }
}

TEST(SceneLoader, AllProblemsAreReportedAtOnce) {
  auto scene = loadScene(kData + "/bad_many.json");
  ASSERT_FALSE(scene.ok());
  EXPECT_GE(scene.errors().size(), 7u) << scene.message();
}

TEST(SceneLoader, MissingFileNamesThePath) {
  auto scene = loadScene(kData + "/does_not_exist.json");
  ASSERT_FALSE(scene.ok());
  EXPECT_NE(scene.message().find("does_not_exist.json: cannot open"), std::string::npos);
}

}  // namespace sph
