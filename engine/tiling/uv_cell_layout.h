#pragma once
// Cell layout of a triangle mesh whose UVs already form an integer-grid map
// (DESIGN.md, "Surface parameterization and tiling": also accepted as input,
// as are the plane and torus of procedural.h with analytic integer UVs).
//
// A cell is a maximal set of triangles, connected across edges that are not
// UV seams, whose UVs lie in one unit square [i, i+1] × [j, j+1]; its frame is
// the UV frame (u = +i, v = +j). Two cells are neighbours where a mesh edge on
// a lattice line joins them, inside a chart or across a seam. Across a seam
// the UV charts differ by a quarter-turn rotation plus an integer translation
// (the integer-grid map condition); the rotation found from the edge's UV
// vectors must equal the layout's neighbour rotation (cell_layout.h), which
// is checked.
#include "engine/mesh/triangle_mesh.h"
#include "engine/tiling/cell_layout.h"

#include <Eigen/Core>

#include <vector>

namespace btf::engine {

struct UvCellLayout {
  CellLayout layout;
  std::vector<Eigen::Vector2i> cellUv;  // per cell: (i, j), the UV of its south-west corner
  std::vector<int> triangleCell;        // per triangle: its cell
};

// Preconditions (else btf::Error naming the triangle or edge): the mesh has
// UVs and is manifold; every triangle is counter-clockwise in UV (positive UV
// area: the map preserves orientation, so cell sides are counter-clockwise
// seen from outside and tiles are not mirrored); every triangle lies in one
// unit UV square (to within `tolerance`, in UV units); cell boundaries run
// along triangle edges; seams are on lattice lines with quarter-turn
// transitions. Cell ids follow the order of each cell's first triangle.
UvCellLayout layoutFromUvMesh(const TriangleMesh& mesh, double tolerance = 1e-6);

}  // namespace btf::engine
