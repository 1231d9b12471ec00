// MeshSdf: a triangle mesh as a distance field on a uniform grid, for mesh colliders (Koschier et al. 2019,
// sec. 5.2: boundaries as distance fields, sampled trilinearly; the normal blends the nodes' gradients).
//
// Only a narrow band around the surface is exact (nodes within `band` of a triangle); beyond it the field
// holds `band`, which the solver reads as "no wall here" (the band is wider than the kernel support).
// Watertight meshes give a signed distance (negative inside, inside decided by winding number, so unions
// of overlapping closed parts and solids deeper than the band are inside throughout); open meshes, like
// the teapot's patch shell, are walls of a thickness: the distance is the unsigned one minus half the
// thickness, so the solid is the shell around the surface.
#pragma once

#include <memory>
#include <vector>

#include "sph/result.h"
#include "geometry/triangle_mesh.h"
#include "sph/math.h"

namespace sph {

class MeshSdf {
 public:
  struct Params {
    float cellSize = 0.001f;   ///< grid spacing [m]; a third to a half of the particle spacing
    float normalReach = 0.0067f;  ///< distances up to this get a normal (the support radius h) [m]
    float band = 0.01f;        ///< exact distances within this of the surface [m]; > normalReach
    float thickness = 0.003f;  ///< shell thickness for open meshes [m]
    bool shell = true;         ///< false: signed distance of a watertight mesh
  };

  /// Builds the field in the mesh's own frame. Fails (with the reason) for an empty mesh or a grid that
  /// would exceed 64 M nodes.
  static Result<std::shared_ptr<const MeshSdf>> build(const IndexedMesh& inMesh, const Params& inParams);

  /// Distance (negative inside the solid) and unit normal (grad of the field) at a local point. Farther
  /// than Params::normalReach the normal is not computed: (0, 0, 1).
  float distance(Vec3 inP, Vec3& outN) const;
  /// As distance() where the distance is below inNear; elsewhere it may return a lower bound >= inNear
  /// instead (with the normal (0, 0, 1)): the least node of the point's block of 2 x 2 x 2 cells, one load
  /// from a table a sixty-fourth the field's size. For the wall term, which ignores walls beyond the
  /// support radius: most fluid particles lie there, and their sample missed the caches.
  float distanceNear(Vec3 inP, float inNear, Vec3& outN) const;
  /// The distance alone (one trilinear sample).
  float distanceOnly(Vec3 inP) const;
  float band() const { return m_band; }
  /// How fast the sampled distance can fall along a path that starts outside the solid: by at most
  /// lipschitz() per metre while it stays above 0, plus jump() once where the path leaves the grid (the
  /// step between the border nodes and the band returned outside it). lipschitz is sqrt 3 times the
  /// largest node difference per cell over the cells with a node outside; about sqrt 3 for a true
  /// distance field within its band.
  float lipschitz() const { return m_lipschitz; }
  float jump() const { return m_jump; }
  Vec3 lo() const { return m_origin; }
  Vec3 hi() const { return m_hi; }

 private:
  float node(int inI, int inJ, int inK) const { return m_d[(std::size_t(inK) * m_ny + inJ) * m_nx + inI]; }
  /// A point's cell: its first node and the trilinear weights along x, y, z.
  struct Cell {
    std::size_t base;
    float u, v, w;
    int i, j, k;
  };
  /// Whether a point lies strictly inside the grid, lo() < p < hi().
  bool contains(Vec3 inP) const;
  /// For a point inside the grid (contains(p), which every caller checks first).
  Cell locate(Vec3 inP) const;
  template <class T>
  T blend(const T* inNodes, const Cell& inC) const;
  void measureBounds();
  void buildBlocks();
  /// distance() for a point inside the grid, from its cell.
  float sample(const Cell& c, Vec3& outN) const;
  std::size_t blockOf(const Cell& inC) const;

  Vec3 m_origin;
  Vec3 m_hi;  ///< the last node, m_origin + (n - 1) m_cell per axis
  float m_cell = 1.0f, m_invCell = 1.0f, m_band = 0.0f, m_normalReach = 0.0f, m_lipschitz = 0.0f, m_jump = 0.0f;
  int m_nx = 0, m_ny = 0, m_nz = 0;
  std::vector<float> m_d;  ///< distance per node
  std::vector<Vec3> m_n;   ///< the distance's gradient per node, by central differences
  /// Per block of 2 x 2 x 2 cells (block (i, j, k) holds cells 2i..2i+1, ...): the least of its 27 nodes,
  /// so no point in it samples below (a trilinear value is a blend of its cell's nodes).
  std::vector<float> m_blockMin;
  int m_bnx = 0, m_bny = 0;
};

}  // namespace sph
