#pragma once
// Combinatorial structure of a TriangleMesh: edges with their triangles,
// triangle neighbours, vertex→triangle adjacency, ordered boundary loops,
// connected components with Euler characteristic and genus.
//
// Works on any index soup (non-manifold, inconsistently oriented, degenerate
// input included), since validation and repair are built on it. Components are
// connected through edges (two triangles touching only at a vertex belong to
// different components). Per component, χ = V − E + F over the vertices, edges
// and triangles it uses, and the genus of an orientable surface with b
// boundary loops is g = (2 − χ − b) / 2.
#include "engine/mesh/triangle_mesh.h"

#include <span>
#include <vector>

namespace btf::engine {

struct MeshEdge {
  int v0 = -1, v1 = -1;   // v0 < v1
  int triangleCount = 0;  // 1 = boundary, 2 = interior, > 2 = non-manifold
  // The first two triangles (-1 when absent) and the side each uses (side k
  // runs from corner k to corner (k+1) % 3 of that triangle).
  std::array<int, 2> triangles{-1, -1};
  std::array<int, 2> sides{-1, -1};
};

struct ComponentInfo {
  int triangleCount = 0;
  int vertexCount = 0;
  int edgeCount = 0;
  int boundaryLoops = 0;
  int eulerCharacteristic = 0;  // V − E + F
  // (2 − χ − b) / 2, meaningful when `manifold` and `oriented` hold (then the
  // numerator is even); otherwise the rounded-down value, for diagnostics.
  int genus = 0;
  bool closed = false;    // no boundary edges
  bool manifold = true;   // every edge has ≤ 2 triangles
  bool oriented = true;   // every interior edge is used once in each direction
  int firstTriangle = -1;
};

class MeshTopology {
public:
  // Precondition: indices in range (checkMeshIndices). Deterministic: edge,
  // loop and component numbering depend only on the triangle order.
  explicit MeshTopology(const TriangleMesh& mesh);

  int vertexCount() const { return vertexCount_; }
  int triangleCount() const { return static_cast<int>(triangleEdges_.size()); }
  int edgeCount() const { return static_cast<int>(edges_.size()); }

  const std::vector<MeshEdge>& edges() const { return edges_; }
  // Every triangle of edge e (all of them, also beyond two).
  std::span<const int> edgeTriangles(int e) const;
  // Edge id of side k of triangle t.
  int triangleEdge(int t, int k) const { return triangleEdges_[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)]; }
  // The triangle across side k of t; -1 on a boundary or non-manifold edge.
  int neighbour(int t, int k) const { return neighbours_[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)]; }
  // Edge id joining a and b, or -1.
  int findEdge(int a, int b) const;
  // Triangles using vertex v, in increasing order.
  std::span<const int> vertexTriangles(int v) const;

  // Closed vertex loops along boundary edges, each listed once, in the
  // direction of the adjacent triangle's winding (so the surface is on the
  // left of a loop for an outward-oriented mesh). At a vertex where several
  // loops touch, the walk continues through the fan of the arriving triangle.
  const std::vector<std::vector<int>>& boundaryLoops() const { return boundaryLoops_; }
  int boundaryEdgeCount() const { return boundaryEdgeCount_; }

  int componentCount() const { return static_cast<int>(components_.size()); }
  int componentOf(int t) const { return triangleComponent_[static_cast<std::size_t>(t)]; }
  const std::vector<ComponentInfo>& components() const { return components_; }
  // Component of each boundary loop.
  const std::vector<int>& loopComponents() const { return loopComponents_; }

private:
  void buildEdges(const TriangleMesh& mesh);
  void buildVertexTriangles(const TriangleMesh& mesh);
  void buildBoundaryLoops(const TriangleMesh& mesh);
  void buildComponents(const TriangleMesh& mesh);

  int vertexCount_ = 0;
  std::vector<MeshEdge> edges_;
  std::vector<int> edgeTriangleOffsets_, edgeTriangleList_;
  std::vector<std::array<int, 3>> triangleEdges_, neighbours_;
  std::vector<int> vertexTriangleOffsets_, vertexTriangleList_;
  std::vector<std::vector<int>> boundaryLoops_;
  std::vector<int> loopComponents_;
  int boundaryEdgeCount_ = 0;
  std::vector<int> triangleComponent_;
  std::vector<ComponentInfo> components_;
};

// True when side k of triangle t runs from a to b (rather than from b to a).
bool sideRunsForward(const TriangleMesh& mesh, int t, int k, int a, int b);

}  // namespace btf::engine
