// STL loading, binary and ASCII. Binary is recognised by size (84 + 50 n bytes for the count n in the
// header), never by a leading "solid" (many binary files start with it). Every error names the file and
// the byte offset or line: truncated files, counts that disagree with the size, huge counts (checked
// against the size before anything is allocated), non-finite coordinates, empty meshes, files that are not
// STL. Degenerate triangles (zero area) are skipped with a warning.
#pragma once

#include <string>

#include "sph/result.h"
#include "geometry/triangle_mesh.h"
#include "sph/scene.h"

namespace sph {

/// A loaded mesh plus the warnings worth telling the user.
struct StlMesh {
  TriangleSoup soup;
  bool binary = false;
  uint32_t skippedDegenerate = 0;
  std::vector<std::string> warnings;
};

/// Parses STL bytes; inName labels the messages.
Result<StlMesh> parseStl(const std::string& inBytes, const std::string& inName);
/// Reads and parses an STL file.
Result<StlMesh> loadStl(const std::string& inPath);
/// Reads every mesh collider's STL (ColliderDesc::file) into ColliderDesc::mesh, welded; appends the
/// loaders' warnings (each naming its file) to ioWarnings. Errors name the file and the reason.
Result<bool> loadMeshes(std::vector<ColliderDesc>& ioColliders, std::vector<std::string>& ioWarnings);
/// Writes a binary STL (for generated meshes and tests).
Result<bool> writeStlBinary(const std::string& inPath, const IndexedMesh& inMesh);

}  // namespace sph
