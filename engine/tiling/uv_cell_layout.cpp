// Cells of an integer-grid map given as mesh UVs: group triangles into unit
// UV squares, then link cells across the mesh edges on lattice lines.
#include "engine/tiling/uv_cell_layout.h"

#include "engine/mesh/topology.h"
#include "engine/tiling/canonical_arrangement.h"
#include "engine/util/error.h"

#include <cmath>
#include <cstddef>
#include <numeric>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

Eigen::Vector2d cornerUv(const TriangleMesh& mesh, int t, int corner) {
  return mesh.uvs[idx(mesh.uvTriangles[idx(t)][idx(corner)])];
}

// UV in triangle t of its corner at position index `vertex`.
Eigen::Vector2d uvOfVertex(const TriangleMesh& mesh, int t, int vertex) {
  for (int k = 0; k < 3; ++k)
    if (mesh.triangles[idx(t)][idx(k)] == vertex) return cornerUv(mesh, t, k);
  BTF_CHECK(false);
  return Eigen::Vector2d::Zero();
}

int findRoot(std::vector<int>& parent, int a) {
  while (parent[idx(a)] != a) a = parent[idx(a)] = parent[idx(parent[idx(a)])];
  return a;
}

// The side of cell square (i, j) that the UV segment p–q lies on, or −1.
int sideOfSegment(const Eigen::Vector2i& cell, const Eigen::Vector2d& p, const Eigen::Vector2d& q, double tol) {
  auto on = [&](int axis, int value) {
    return std::abs(p[axis] - value) <= tol && std::abs(q[axis] - value) <= tol;
  };
  if (on(1, cell.y())) return kSouth;
  if (on(0, cell.x() + 1)) return kEast;
  if (on(1, cell.y() + 1)) return kNorth;
  if (on(0, cell.x())) return kWest;
  return -1;
}

Eigen::Vector2d turn(const Eigen::Vector2d& d, int quarterTurns) {
  Eigen::Vector2d r = d;
  for (int k = 0; k < wrapQuarterTurns(quarterTurns); ++k) r = Eigen::Vector2d(-r.y(), r.x());
  return r;
}

}  // namespace

UvCellLayout layoutFromUvMesh(const TriangleMesh& mesh, double tolerance) {
  if (!mesh.hasUvs()) fail("UV cell layout: the mesh has no UVs");
  checkMeshIndices(mesh, "UV cell layout");
  const int triangles = mesh.triangleCount();
  const MeshTopology topology(mesh);

  // Unit square of each triangle, from its UV centroid.
  std::vector<Eigen::Vector2i> square(idx(triangles));
  for (int t = 0; t < triangles; ++t) {
    const Eigen::Vector2d centroid = (cornerUv(mesh, t, 0) + cornerUv(mesh, t, 1) + cornerUv(mesh, t, 2)) / 3.0;
    const Eigen::Vector2i cell(static_cast<int>(std::floor(centroid.x())), static_cast<int>(std::floor(centroid.y())));
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d uv = cornerUv(mesh, t, k);
      if (uv.x() < cell.x() - tolerance || uv.x() > cell.x() + 1 + tolerance || uv.y() < cell.y() - tolerance ||
          uv.y() > cell.y() + 1 + tolerance)
        fail("UV cell layout: triangle {} crosses a lattice line (UV ({}, {}) outside cell ({}, {})); the UVs are "
             "not an integer-grid map with cell lines along edges",
             t, uv.x(), uv.y(), cell.x(), cell.y());
    }
    // Sides are counter-clockwise in UV, so UV orientation must agree with
    // the winding (outward normal) or the tiles would be mirrored.
    const Eigen::Vector2d e1 = cornerUv(mesh, t, 1) - cornerUv(mesh, t, 0);
    const Eigen::Vector2d e2 = cornerUv(mesh, t, 2) - cornerUv(mesh, t, 0);
    if (e1.x() * e2.y() - e1.y() * e2.x() <= 0.0)
      fail("UV cell layout: triangle {} is flipped or degenerate in UV (the map must be orientation-preserving)", t);
    square[idx(t)] = cell;
  }

  // Cells: triangles of one square joined across edges that are no seams.
  std::vector<int> parent(idx(triangles));
  std::iota(parent.begin(), parent.end(), 0);
  const std::vector<MeshEdge>& edges = topology.edges();
  for (int e = 0; e < topology.edgeCount(); ++e) {
    const MeshEdge& edge = edges[idx(e)];
    if (edge.triangleCount > 2) fail("UV cell layout: mesh edge {}–{} is non-manifold", edge.v0, edge.v1);
    if (edge.triangleCount != 2) continue;
    const int t0 = edge.triangles[0], t1 = edge.triangles[1];
    auto differs = [&](int vertex) {
      return (uvOfVertex(mesh, t0, vertex) - uvOfVertex(mesh, t1, vertex)).cwiseAbs().maxCoeff() > tolerance;
    };
    const bool seam = differs(edge.v0) || differs(edge.v1);
    if (!seam && square[idx(t0)] == square[idx(t1)]) parent[idx(findRoot(parent, t0))] = findRoot(parent, t1);
  }
  UvCellLayout result;
  result.triangleCell.assign(idx(triangles), -1);
  std::vector<int> cellOfRoot(idx(triangles), -1);
  for (int t = 0; t < triangles; ++t) {
    const int root = findRoot(parent, t);
    if (cellOfRoot[idx(root)] < 0) {
      cellOfRoot[idx(root)] = static_cast<int>(result.cellUv.size());
      result.cellUv.push_back(square[idx(t)]);
    }
    result.triangleCell[idx(t)] = cellOfRoot[idx(root)];
  }

  // Links across mesh edges between cells. Every mesh edge on one cell side
  // must agree on the neighbour; a side must not be partly boundary.
  const int cells = static_cast<int>(result.cellUv.size());
  std::vector<std::array<CellSideRef, 4>> neighbours(idx(cells));
  std::vector<std::array<bool, 4>> boundary(idx(cells), {false, false, false, false});
  for (int e = 0; e < topology.edgeCount(); ++e) {
    const MeshEdge& edge = edges[idx(e)];
    const int t0 = edge.triangles[0];
    const int c0 = result.triangleCell[idx(t0)];
    const Eigen::Vector2d p0 = uvOfVertex(mesh, t0, edge.v0), q0 = uvOfVertex(mesh, t0, edge.v1);
    const int s0 = sideOfSegment(result.cellUv[idx(c0)], p0, q0, tolerance);
    if (edge.triangleCount == 1) {
      if (s0 < 0) fail("UV cell layout: boundary edge {}–{} is not on a lattice line", edge.v0, edge.v1);
      boundary[idx(c0)][idx(s0)] = true;
      continue;
    }
    const int t1 = edge.triangles[1];
    const int c1 = result.triangleCell[idx(t1)];
    if (c0 == c1) continue;
    const Eigen::Vector2d p1 = uvOfVertex(mesh, t1, edge.v0), q1 = uvOfVertex(mesh, t1, edge.v1);
    const int s1 = sideOfSegment(result.cellUv[idx(c1)], p1, q1, tolerance);
    if (s0 < 0 || s1 < 0)
      fail("UV cell layout: mesh edge {}–{} separates cells {} and {} but is not on a lattice line of both", edge.v0,
           edge.v1, c0, c1);
    // Cell c1's frame is c0's turned by r: the edge vector agrees after turning.
    const int r = wrapQuarterTurns(s0 + 2 - s1);
    if ((turn(q1 - p1, r) - (q0 - p0)).cwiseAbs().maxCoeff() > tolerance)
      fail("UV cell layout: the UV transition across mesh edge {}–{} is not the quarter-turn rotation its cell sides "
           "imply (not an integer-grid map, or mirrored charts)",
           edge.v0, edge.v1);
    for (const auto& [a, sa, b, sb] : {std::array<int, 4>{c0, s0, c1, s1}, std::array<int, 4>{c1, s1, c0, s0}}) {
      CellSideRef& link = neighbours[idx(a)][idx(sa)];
      if (link.cell >= 0 && link != CellSideRef{b, sb})
        fail("UV cell layout: side {} of cell {} (UV ({}, {})) meets two different cells", sa, a,
             result.cellUv[idx(a)].x(), result.cellUv[idx(a)].y());
      link = CellSideRef{b, sb};
    }
  }
  for (int c = 0; c < cells; ++c)
    for (int s = 0; s < kTileSides; ++s)
      if (boundary[idx(c)][idx(s)] && neighbours[idx(c)][idx(s)].cell >= 0)
        fail("UV cell layout: side {} of cell {} is partly on the mesh boundary", s, c);
  result.layout = layoutFromLinks(neighbours);
  return result;
}

}  // namespace btf::engine
