#pragma once
// Safe mesh repair: only changes that cannot alter the intended surface.
//
// In order: weld coincident positions; drop degenerate triangles (repeated
// index or zero area, validation.h tolerances); drop duplicate triangles
// (same vertex set, the first is kept); make the orientation consistent by
// propagating across manifold edges from the first triangle of each
// component; then orient each closed component outward (positive enclosed
// volume) and each open one to agree with the majority of its input triangles;
// finally drop unreferenced vertices. Non-manifold edges and vertices are not
// touched (no safe fix exists) and are counted in the report.
#include "engine/mesh/triangle_mesh.h"

#include <string>

namespace btf::engine {

struct RepairOptions {
  double weldTolerance = 1e-6;   // relative to the bounding-box diagonal; < 0 skips welding
  double areaTolerance = 1e-14;  // relative to diagonal², as ValidationOptions
  bool fixOrientation = true;
};

struct RepairReport {
  int weldedVertices = 0;
  int degenerateRemoved = 0;
  int duplicatesRemoved = 0;
  int trianglesFlipped = 0;       // net, relative to the input winding
  int nonOrientableComponents = 0;  // propagation met a conflict (Möbius-like)
  int unreferencedRemoved = 0;
  int nonManifoldEdgesLeft = 0;
  int nonManifoldVerticesLeft = 0;

  bool changedAnything() const {
    return weldedVertices + degenerateRemoved + duplicatesRemoved + trianglesFlipped + unreferencedRemoved > 0;
  }
  // "welded 3 vertices, removed 1 degenerate triangle, ..." or "nothing to repair".
  std::string describe() const;
};

RepairReport repairMesh(TriangleMesh& mesh, const RepairOptions& options = {});

}  // namespace btf::engine
