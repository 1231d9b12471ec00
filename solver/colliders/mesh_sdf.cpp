// MeshSdf construction (per-triangle band rasterisation) and trilinear sampling.
#include "colliders/mesh_sdf.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace sph {
namespace {

/// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, sec. 5.1.5).
Vec3 closestOnTriangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const float d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const float d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

/// Which grid nodes lie inside a closed mesh, by winding number along each grid line in x (the node
/// lines at y_j, z_k): a triangle whose yz-projection holds the line adds +1 past its crossing where
/// its normal faces -x (the line enters the solid there) and -1 where it faces +x. A node is inside
/// where the count is not zero. Unlike the nearest triangle's facing this holds for any union of
/// closed parts, including overlapping ones (the teacup's handle is half buried in its wall, where
/// the facing of the buried surface read as outside), for solids deeper than the band, and for
/// inside-out meshes. The line is offset from the nodes by a tiny, generic amount so that it never
/// passes exactly through an edge or vertex shared by triangles (each crossing is counted once).
std::vector<uint8_t> insideByWinding(const IndexedMesh& inMesh, Vec3 inOrigin, float inCell, int inNx, int inNy,
                                     int inNz) {
  struct Crossing {
    float x;
    int8_t turn;
  };
  std::vector<std::vector<Crossing>> lines(std::size_t(inNy) * inNz);
  const double oy = inOrigin.y + 1.41421356e-4 * inCell, oz = inOrigin.z + 1.73205081e-4 * inCell;
  for (uint32_t t = 0; t < inMesh.triangles(); ++t) {
    const Vec3 a = inMesh.positions[inMesh.indices[3 * t]], b = inMesh.positions[inMesh.indices[3 * t + 1]],
               c = inMesh.positions[inMesh.indices[3 * t + 2]];
    // Twice the signed area of the yz-projection: the normal's x component.
    const double area = (double(b.y) - a.y) * (double(c.z) - a.z) - (double(b.z) - a.z) * (double(c.y) - a.y);
    if (area == 0.0) continue;
    const int j0 = std::max(0, int(std::ceil((std::min({a.y, b.y, c.y}) - oy) / inCell)));
    const int j1 = std::min(inNy - 1, int(std::floor((std::max({a.y, b.y, c.y}) - oy) / inCell)));
    const int k0 = std::max(0, int(std::ceil((std::min({a.z, b.z, c.z}) - oz) / inCell)));
    const int k1 = std::min(inNz - 1, int(std::floor((std::max({a.z, b.z, c.z}) - oz) / inCell)));
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j) {
        const double y = oy + double(j) * inCell, z = oz + double(k) * inCell;
        // Barycentric weights of (y, z) in the projected triangle; all of one sign inside.
        const double wa = ((double(b.y) - y) * (double(c.z) - z) - (double(b.z) - z) * (double(c.y) - y)) / area;
        const double wb = ((double(c.y) - y) * (double(a.z) - z) - (double(c.z) - z) * (double(a.y) - y)) / area;
        const double wc = 1.0 - wa - wb;
        if (wa < 0.0 || wb < 0.0 || wc < 0.0) continue;
        lines[std::size_t(k) * inNy + j].push_back({float(wa * a.x + wb * b.x + wc * c.x), int8_t(area > 0.0 ? -1 : 1)});
      }
  }
  std::vector<uint8_t> inside(std::size_t(inNx) * inNy * inNz, 0);
  for (std::size_t line = 0; line < lines.size(); ++line) {
    std::vector<Crossing>& cs = lines[line];
    if (cs.empty()) continue;
    std::sort(cs.begin(), cs.end(), [](const Crossing& l, const Crossing& r) { return l.x < r.x; });
    // A consistently oriented closed surface is entered as often as it is left. A line whose turns do
    // not add up to 0 crosses a triangle that faces the wrong way (a mesh that is closed but not
    // consistently oriented); the winding count would then run on past the mesh, so such a line counts
    // crossings instead (inside after an odd number), which holds for one part of any orientation.
    int total = 0;
    for (const Crossing& c : cs) total += c.turn;
    int winding = 0, crossed = 0;
    std::size_t next = 0;
    for (int i = 0; i < inNx; ++i) {
      const float x = inOrigin.x + float(i) * inCell;
      for (; next < cs.size() && cs[next].x < x; ++next) winding += cs[next].turn, ++crossed;
      inside[line * inNx + i] = (total == 0 ? winding != 0 : (crossed & 1) != 0) ? 1 : 0;
    }
  }
  return inside;
}

}  // namespace

Result<std::shared_ptr<const MeshSdf>> MeshSdf::build(const IndexedMesh& inMesh, const Params& inParams) {
  if (inMesh.triangles() == 0) return Errors{"mesh collider: the mesh has no triangles"};
  if (!(inParams.cellSize > 0.0f) || !(inParams.band > inParams.cellSize) || !(inParams.band > inParams.normalReach))
    return Errors{"mesh collider: cell size must be > 0 and the band wider than one cell and than the normal's reach"};
  auto sdf = std::make_shared<MeshSdf>();
  Vec3 lo, hi;
  bounds(inMesh, lo, hi);
  const float pad = inParams.band + inParams.cellSize;
  sdf->m_origin = lo - Vec3{pad, pad, pad};
  sdf->m_cell = inParams.cellSize;
  sdf->m_band = inParams.band;
  sdf->m_normalReach = inParams.normalReach;
  const Vec3 ext = hi - lo + Vec3{2 * pad, 2 * pad, 2 * pad};
  const double nodes = std::ceil(ext.x / inParams.cellSize + 1) * std::ceil(ext.y / inParams.cellSize + 1) *
                       std::ceil(ext.z / inParams.cellSize + 1);
  if (nodes > 64e6) {
    return Errors{"mesh collider: a " + std::to_string(long(nodes)) +
                  "-node distance grid is too large (limit 64 M); raise the cell size or scale the mesh down"};
  }
  sdf->m_nx = int(std::ceil(ext.x / inParams.cellSize)) + 1;
  sdf->m_ny = int(std::ceil(ext.y / inParams.cellSize)) + 1;
  sdf->m_nz = int(std::ceil(ext.z / inParams.cellSize)) + 1;
  sdf->m_invCell = 1.0f / inParams.cellSize;
  sdf->m_hi = sdf->m_origin + Vec3{float(sdf->m_nx - 1), float(sdf->m_ny - 1), float(sdf->m_nz - 1)} * inParams.cellSize;
  std::vector<float> dist(std::size_t(sdf->m_nx) * sdf->m_ny * sdf->m_nz, inParams.band);
  const float h = inParams.cellSize;
  // Each triangle writes the exact (unsigned) distance into the nodes of its band box; the nearest wins.
  for (uint32_t t = 0; t < inMesh.triangles(); ++t) {
    const Vec3 a = inMesh.positions[inMesh.indices[3 * t]], b = inMesh.positions[inMesh.indices[3 * t + 1]],
               c = inMesh.positions[inMesh.indices[3 * t + 2]];
    const Vec3 tlo{std::min({a.x, b.x, c.x}) - inParams.band, std::min({a.y, b.y, c.y}) - inParams.band,
                   std::min({a.z, b.z, c.z}) - inParams.band};
    const Vec3 thi{std::max({a.x, b.x, c.x}) + inParams.band, std::max({a.y, b.y, c.y}) + inParams.band,
                   std::max({a.z, b.z, c.z}) + inParams.band};
    const int i0 = std::max(0, int((tlo.x - sdf->m_origin.x) / h)), i1 = std::min(sdf->m_nx - 1, int((thi.x - sdf->m_origin.x) / h) + 1);
    const int j0 = std::max(0, int((tlo.y - sdf->m_origin.y) / h)), j1 = std::min(sdf->m_ny - 1, int((thi.y - sdf->m_origin.y) / h) + 1);
    const int k0 = std::max(0, int((tlo.z - sdf->m_origin.z) / h)), k1 = std::min(sdf->m_nz - 1, int((thi.z - sdf->m_origin.z) / h) + 1);
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const Vec3 p = sdf->m_origin + Vec3{float(i), float(j), float(k)} * h;
          float& d = dist[(std::size_t(k) * sdf->m_ny + j) * sdf->m_nx + i];
          d = std::min(d, length(p - closestOnTriangle(p, a, b, c)));
        }
  }
  if (inParams.shell) {
    for (float& d : dist) d = d - 0.5f * inParams.thickness;
  } else {
    // Outside a closed part no buried surface is nearer than the union's own (the segment to a buried
    // point crosses the union's boundary first), so the unsigned distance is exact there; inside, it may
    // be to a buried surface, shorter than the true depth but of the right sign.
    const std::vector<uint8_t> inside = insideByWinding(inMesh, sdf->m_origin, h, sdf->m_nx, sdf->m_ny, sdf->m_nz);
    for (std::size_t i = 0; i < dist.size(); ++i)
      if (inside[i]) dist[i] = -dist[i];
  }
  // The normal field: the distance's gradient at each node by central differences over two cells
  // (one-sided at the grid's border), blended where it is sampled.
  {
    const int nx = sdf->m_nx, ny = sdf->m_ny, nz = sdf->m_nz;
    auto at = [&](int i, int j, int k) { return dist[(std::size_t(k) * ny + j) * nx + i]; };
    sdf->m_n.resize(dist.size());
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          sdf->m_n[(std::size_t(k) * ny + j) * nx + i] = {at(std::min(i + 1, nx - 1), j, k) - at(std::max(i - 1, 0), j, k),
                                                         at(i, std::min(j + 1, ny - 1), k) - at(i, std::max(j - 1, 0), k),
                                                         at(i, j, std::min(k + 1, nz - 1)) - at(i, j, std::max(k - 1, 0))};
  }
  sdf->m_d = std::move(dist);
  sdf->measureBounds();
  sdf->buildBlocks();
  return std::shared_ptr<const MeshSdf>(std::move(sdf));
}

void MeshSdf::measureBounds() {
  // Within a cell the trilinear field's partial derivative along an axis is a blend of the cell's four
  // node differences along it, so |grad d| <= sqrt(3) max |edge difference| / cell there. Only cells with
  // a node outside (d > 0) count: a point where d > 0 lies in such a cell (d is a blend of the nodes), so
  // a path that starts outside cannot fall faster than this before it reaches d = 0. For a closed mesh
  // this is about sqrt 3 (a true distance); a shell's field is one too, less its half thickness.
  float maxStep = 0.0f, border = 0.0f;
  for (int k = 0; k + 1 < m_nz; ++k)
    for (int j = 0; j + 1 < m_ny; ++j)
      for (int i = 0; i + 1 < m_nx; ++i) {
        float c[8], top = -1e30f;
        for (int n = 0; n < 8; ++n) top = std::max(top, c[n] = node(i + (n & 1), j + ((n >> 1) & 1), k + (n >> 2)));
        if (!(top > 0.0f)) continue;
        for (int n = 0; n < 8; ++n)
          for (int axis = 1; axis <= 4; axis <<= 1)
            if (!(n & axis)) maxStep = std::max(maxStep, std::abs(c[n | axis] - c[n]));
      }
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j)
      for (int i = 0; i < m_nx; ++i)
        if (i == 0 || j == 0 || k == 0 || i == m_nx - 1 || j == m_ny - 1 || k == m_nz - 1)
          border = std::max(border, std::abs(m_band - node(i, j, k)));
  m_lipschitz = std::sqrt(3.0f) * maxStep / m_cell;
  m_jump = border;
}

void MeshSdf::buildBlocks() {
  // Cells 0 .. n - 2 per axis, so blocks 0 .. (n - 2) / 2; a block's nodes are 2b .. 2b + 2 (clamped).
  m_bnx = (m_nx - 2) / 2 + 1;
  m_bny = (m_ny - 2) / 2 + 1;
  const int bnz = (m_nz - 2) / 2 + 1;
  m_blockMin.assign(std::size_t(m_bnx) * m_bny * bnz, 1e30f);
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j)
      for (int i = 0; i < m_nx; ++i) {
        // A node belongs to the blocks whose node range holds it: b = i / 2, and b = i / 2 - 1 for even i.
        const float d = node(i, j, k);
        for (int bk = std::max(0, (k - 1) / 2); bk <= std::min(bnz - 1, k / 2); ++bk)
          for (int bj = std::max(0, (j - 1) / 2); bj <= std::min(m_bny - 1, j / 2); ++bj)
            for (int bi = std::max(0, (i - 1) / 2); bi <= std::min(m_bnx - 1, i / 2); ++bi) {
              float& m = m_blockMin[(std::size_t(bk) * m_bny + bj) * m_bnx + bi];
              m = std::min(m, d);
            }
      }
  // Less a hair for the blend's rounding (a few ulps of the nodes), so that no sample falls below it.
  for (float& m : m_blockMin) m -= 1e-5f * m_band;
}

inline MeshSdf::Cell MeshSdf::locate(Vec3 inP) const {
  // Inside the grid the coordinates are positive, so truncation is the floor; a point that rounds onto
  // the last node plane takes the last cell at weight 1.
  const float fx = (inP.x - m_origin.x) * m_invCell, fy = (inP.y - m_origin.y) * m_invCell, fz = (inP.z - m_origin.z) * m_invCell;
  const int i = std::min(int(fx), m_nx - 2), j = std::min(int(fy), m_ny - 2), k = std::min(int(fz), m_nz - 2);
  return {(std::size_t(k) * m_ny + j) * m_nx + i, std::min(fx - float(i), 1.0f), std::min(fy - float(j), 1.0f),
          std::min(fz - float(k), 1.0f), i, j, k};
}

template <class T>
inline T MeshSdf::blend(const T* inNodes, const Cell& inC) const {
  const std::size_t row = std::size_t(m_nx), slab = row * std::size_t(m_ny);
  const T* n = inNodes + inC.base;
  const float u = inC.u, v = inC.v, w = inC.w;
  const T c00 = n[0] * (1 - u) + n[1] * u;
  const T c10 = n[row] * (1 - u) + n[row + 1] * u;
  const T c01 = n[slab] * (1 - u) + n[slab + 1] * u;
  const T c11 = n[slab + row] * (1 - u) + n[slab + row + 1] * u;
  return (c00 * (1 - v) + c10 * v) * (1 - w) + (c01 * (1 - v) + c11 * v) * w;
}

// Outside the grid a point is at least the band away (NaN coordinates land there too and read as "no wall").
inline bool MeshSdf::contains(Vec3 inP) const {
  return inP.x > m_origin.x && inP.y > m_origin.y && inP.z > m_origin.z && inP.x < m_hi.x && inP.y < m_hi.y && inP.z < m_hi.z;
}

float MeshSdf::distanceOnly(Vec3 inP) const { return contains(inP) ? blend(m_d.data(), locate(inP)) : m_band; }

inline std::size_t MeshSdf::blockOf(const Cell& inC) const {
  return (std::size_t(inC.k >> 1) * std::size_t(m_bny) + std::size_t(inC.j >> 1)) * std::size_t(m_bnx) + std::size_t(inC.i >> 1);
}

float MeshSdf::distance(Vec3 inP, Vec3& outN) const {
  if (!contains(inP)) {
    outN = {0, 0, 1};
    return m_band;
  }
  return sample(locate(inP), outN);
}

float MeshSdf::distanceNear(Vec3 inP, float inNear, Vec3& outN) const {
  if (!contains(inP)) {
    outN = {0, 0, 1};
    return m_band;
  }
  const Cell c = locate(inP);
  const float lower = m_blockMin[blockOf(c)];
  if (lower >= inNear) {
    outN = {0, 0, 1};
    return lower;
  }
  return sample(c, outN);
}

inline float MeshSdf::sample(const Cell& c, Vec3& outN) const {
  const float d = blend(m_d.data(), c);
  // Beyond the support radius (normalReach) no caller uses the normal: the wall term ignores d >= h and
  // contacts need d < s / 2. Most particles are there, so the normal is not interpolated.
  if (d > m_normalReach) {
    outN = {0, 0, 1};
    return d;
  }
  // Normal: the nodes' central-difference gradients, blended with the distance's trilinear weights: one
  // blend instead of six more samples (central differences of the interpolated field half a cell apart
  // cost six). It is also smoother, spanning two cells; in a concave corner (the cup's
  // floor ring) it turns from one face's normal to the other's over a wider band. Measured, tea at rest
  // in the cup: its most compressed particle 5.2 % -> 3.2 % over rest density (averaged over 0.5 s;
  // MeshColliderSlow.TeaAtRestInTheCupHasNoCompressedFloorRing), and in the pour from 7.5 s on, particles
  // over 5 %: 16-29 -> 4-9. The nodes' exact gradients (unit vectors from their nearest surface points,
  // which turn within one cell in the corner) were worse than either: twice the resting kinetic energy.
  const Vec3 g = blend(m_n.data(), c);
  const float len = length(g);
  outN = len > 1e-6f ? g * (1.0f / len) : Vec3{0, 0, 1};
  return d;
}

}  // namespace sph
