#pragma once
// Mesh validation: what later stages (parameterization, tiling) need from
// their input, and a report precise enough to find each problem.
//
// Checked: non-manifold edges (> 2 triangles), non-manifold vertices (the
// triangles around the vertex form more than one edge-connected fan),
// degenerate triangles (a repeated index, or twice the area ≤
// areaTolerance × diagonal²), duplicate triangles (same three vertices), and
// inconsistently oriented neighbours (an interior edge run the same way by
// both triangles).
#include "engine/mesh/topology.h"
#include "engine/mesh/triangle_mesh.h"

#include <string>
#include <string_view>
#include <vector>

namespace btf::engine {

struct ValidationOptions {
  // Relative to the squared bounding-box diagonal: 1e-14 flags triangles whose
  // area is at the level of double rounding of the coordinates, not small but
  // honest slivers.
  double areaTolerance = 1e-14;
};

struct NonManifoldEdge {
  int v0 = -1, v1 = -1;
  std::vector<int> triangles;
};
struct NonManifoldVertex {
  int vertex = -1;
  int fans = 0;
};
struct DegenerateTriangle {
  int triangle = -1;
  bool repeatedIndex = false;
  double doubleArea = 0.0;  // file units squared
};
struct DuplicateTriangle {
  int triangle = -1;
  int duplicateOf = -1;  // the earlier triangle with the same vertex set
};
struct InconsistentEdge {
  int v0 = -1, v1 = -1;
  int triangle0 = -1, triangle1 = -1;
};

struct ValidationReport {
  std::vector<NonManifoldEdge> nonManifoldEdges;
  std::vector<NonManifoldVertex> nonManifoldVertices;
  std::vector<DegenerateTriangle> degenerateTriangles;
  std::vector<DuplicateTriangle> duplicateTriangles;
  std::vector<InconsistentEdge> inconsistentEdges;
  int boundaryEdges = 0;
  int boundaryLoops = 0;
  int components = 0;

  // No non-manifold edge or vertex, degenerate or duplicate triangle, or
  // orientation conflict. Boundaries are allowed.
  bool ok() const;
  // One line per problem kind, with up to maxPerKind examples giving indices
  // and positions (file units); "ok" when there is nothing to report.
  std::string summary(const TriangleMesh& mesh, std::size_t maxPerKind = 5) const;
};

ValidationReport validateMesh(const TriangleMesh& mesh, const ValidationOptions& options = {});
ValidationReport validateMesh(const TriangleMesh& mesh, const MeshTopology& topology,
                              const ValidationOptions& options = {});

// Throws btf::Error "<name>: not a valid manifold mesh: ..." listing the first
// few problems of each kind unless validateMesh(mesh).ok().
void requireManifold(const TriangleMesh& mesh, std::string_view name, const ValidationOptions& options = {});

}  // namespace btf::engine
