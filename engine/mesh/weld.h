#pragma once
// Vertex welding and compaction.
//
// Welding merges positions, never UVs or normals into positions: a TriangleMesh
// keeps attributes on their own index triples (triangle_mesh.h), so a UV seam
// stays a seam after its two sides share one position. Exactly equal UV values
// are merged too, which only removes duplicates and keeps "seam = the two
// triangles of an edge disagree on UV indices" true.
#include "engine/mesh/triangle_mesh.h"

namespace btf::engine {

// Merges positions closer than relativeTolerance × bounding-box diagonal into
// the lowest-index one (deterministic; not transitive beyond one tolerance).
// relativeTolerance = 0 merges bit-identical positions only. Triangles that
// collapse are kept (repairMesh drops them); unreferenced vertices are left in
// place. Returns how many positions were merged away.
int weldVertices(TriangleMesh& mesh, double relativeTolerance);

// Removes positions, UVs and normals no triangle references, renumbering the
// rest in their original order. Returns how many positions were removed.
int removeUnreferencedVertices(TriangleMesh& mesh);

}  // namespace btf::engine
