// STL loading: binary (detected by size, even when its header starts with "solid") and ASCII load the
// same cube; welding makes it watertight with outward normals; every bad fixture in tests/data/stl fails
// with the message listed in bad_stl.txt; degenerate triangles are skipped with a warning.
#include "io/stl_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

namespace sph {
namespace {

const std::string kDir = std::string(SPH_TEST_DATA_DIR) + "/stl";

}  // namespace

TEST(StlLoader, BinaryWithSolidHeaderAndAsciiGiveTheSameCube) {
  auto bin = loadStl(kDir + "/good_cube_binary.stl");
  auto asc = loadStl(kDir + "/good_cube_ascii.stl");
  ASSERT_TRUE(bin.ok()) << bin.message();
  ASSERT_TRUE(asc.ok()) << asc.message();
  EXPECT_TRUE(bin.value().binary);
  EXPECT_FALSE(asc.value().binary);
  EXPECT_EQ(bin.value().soup.vertices.size(), 36u);
  EXPECT_EQ(bin.value().soup.vertices, asc.value().soup.vertices);
  EXPECT_TRUE(bin.value().warnings.empty());
  const IndexedMesh m = weld(bin.value().soup);
  EXPECT_EQ(m.positions.size(), 8u);
  EXPECT_EQ(m.triangles(), 12u);
  EXPECT_TRUE(isWatertight(m));
  // Smooth normals at the corners point outwards, away from the cube's centre.
  for (std::size_t i = 0; i < m.positions.size(); ++i) EXPECT_GT(dot(m.normals[i], m.positions[i] - Vec3{0.5f, 0.5f, 0.5f}), 0.5f);
}

TEST(StlLoader, DegenerateTrianglesAreSkippedWithAWarning) {
  auto r = loadStl(kDir + "/good_degenerate.stl");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r.value().skippedDegenerate, 2u);
  EXPECT_EQ(r.value().soup.vertices.size(), 36u);
  ASSERT_FALSE(r.value().warnings.empty());
  EXPECT_NE(r.value().warnings[0].find("skipped 2 degenerate"), std::string::npos);
}

TEST(StlLoader, OpenMeshLoadsWithAWatertightWarning) {
  auto r = loadStl(kDir + "/good_open.stl");
  ASSERT_TRUE(r.ok()) << r.message();
  bool warned = false;
  for (const auto& w : r.value().warnings) warned = warned || w.find("not watertight") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(StlLoader, EveryBadFixtureFailsWithItsMessage) {
  std::ifstream list(kDir + "/bad_stl.txt");
  ASSERT_TRUE(list);
  std::map<std::string, std::string> expected;
  for (std::string line; std::getline(list, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto bar = line.find(" | ");
    expected[line.substr(0, bar)] = line.substr(bar + 3);
  }
  for (const auto& e : std::filesystem::directory_iterator(kDir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("bad_", 0) == 0 && e.path().extension() == ".stl") {
      EXPECT_TRUE(expected.count(name)) << name << " has no expected message";
    }
  }
  for (const auto& [file, message] : expected) {
    auto r = loadStl(kDir + "/" + file);
    ASSERT_FALSE(r.ok()) << file;
    EXPECT_NE(r.message().find(message), std::string::npos) << file << ": wanted '" << message << "' in " << r.message();
    EXPECT_NE(r.message().find(file), std::string::npos) << "the message must name the file";
  }
  EXPECT_NE(loadStl(kDir + "/missing.stl").message().find("cannot open"), std::string::npos);
}

TEST(StlLoader, WrittenBinaryReadsBack) {
  auto r = loadStl(kDir + "/good_cube_ascii.stl");
  ASSERT_TRUE(r.ok());
  const IndexedMesh m = weld(r.value().soup);
  const std::string path = (std::filesystem::temp_directory_path() / "teapour_roundtrip.stl").string();
  ASSERT_TRUE(writeStlBinary(path, m).ok());
  auto back = loadStl(path);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(weld(back.value().soup).positions.size(), 8u);
  std::filesystem::remove(path);
}

}  // namespace sph
