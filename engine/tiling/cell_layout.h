#pragma once
// An abstract quad cell layout: what Wang tiling needs to know about a
// surface, independent of any geometry (DESIGN.md, "Surface parameterization
// and tiling"). Cells are unit lattice squares of an integer-grid map; each
// has its own frame (u, v) and four sides in the canonical order of
// canonical_arrangement.h (0 = south/−v, 1 = east/+u, 2 = north/+v,
// 3 = west/−u, counter-clockwise seen from outside). Each side refers to an
// undirected lattice edge, shared by at most two cell sides; a side with no
// neighbour lies on the boundary of an open surface.
//
// Neighbour frames. Cell P's side s and cell Q's side t share an edge. Unfold
// Q into P's plane across that edge: Q's frame is then P's frame turned by
//
//     r = (s + 2 − t) mod 4   quarter turns counter-clockwise
//
// (neighbourRotation). In a consistently oriented grid every r is 0 (east
// meets west, north meets south); across a cube edge or a chart seam r can
// be anything. Example, two cells of a cube meeting at the edge between the
// top face (frame u = +x, v = +y) and the +x face (u = +y, v = +z): the top
// cell's east side (s = 1) meets the side cell's north side (t = 2), so r = 1.
//
// Layouts are assumed orientable and consistently oriented (every cell's
// sides counter-clockwise seen from the same side of the surface): a
// neighbour is related by a rotation, never a reflection. The lattice and UV
// builders check this; layoutFromLinks cannot, since links carry no geometry.
//
// Several sides of one cell may share an edge (a periodic grid one cell wide),
// and two cells may share several edges (a periodic grid two cells wide); the
// tiling code handles both.
#include <Eigen/Core>

#include <array>
#include <vector>

namespace btf::engine {

// One side of one cell.
struct CellSideRef {
  int cell = -1;
  int side = -1;  // 0..3
  bool operator==(const CellSideRef&) const = default;
};

struct CellSideLink {
  int edge = -1;           // lattice edge id, 0..edgeCount−1
  CellSideRef neighbour;   // the other side of the edge; cell = −1 on the boundary
};

// The two cell sides of a lattice edge; second.cell = −1 for a boundary edge.
struct LatticeEdge {
  CellSideRef first;
  CellSideRef second;
  bool isBoundary() const { return second.cell < 0; }
};

struct CellLayout {
  std::vector<std::array<CellSideLink, 4>> cells;
  std::vector<LatticeEdge> edges;

  int cellCount() const { return static_cast<int>(cells.size()); }
  int edgeCount() const { return static_cast<int>(edges.size()); }
  const CellSideLink& link(int cell, int side) const;
  bool isBoundary(int cell, int side) const { return link(cell, side).neighbour.cell < 0; }
  // Whether no side lies on the boundary (a closed surface).
  bool isClosed() const;
  // r = (s + 2 − t) mod 4 of the header. Precondition: not a boundary side.
  int neighbourRotation(int cell, int side) const;
};

// Builds the edges from neighbour links given per cell side (edge ids are
// assigned here, in order of first appearance: cell 0 side 0 first). Throws
// btf::Error if a link is out of range or not symmetric (P.s → Q.t requires
// Q.t → P.s).
CellLayout layoutFromLinks(const std::vector<std::array<CellSideRef, 4>>& neighbours);

// Structural checks (symmetric links, edges consistent with links, ids in
// range); throws btf::Error naming the first bad cell side.
void checkLayout(const CellLayout& layout);

// nu × nv grid, cell (i, j) has id j·nu + i, frame u = +i, v = +j, so every
// neighbour rotation is 0. periodicU joins column nu−1 to column 0 (a
// cylinder), both flags a torus. Precondition: nu, nv >= 1, else btf::Error.
CellLayout gridLayout(int nu, int nv, bool periodicU = false, bool periodicV = false);

// A cell given as a unit square of the 3D integer lattice: corners origin,
// origin + u, origin + u + v, origin + v; u, v are unit axis vectors and
// u × v is the outward normal (this fixes the side order, see header).
struct LatticeCell {
  Eigen::Vector3i origin = Eigen::Vector3i::Zero();
  Eigen::Vector3i u = Eigen::Vector3i::UnitX();
  Eigen::Vector3i v = Eigen::Vector3i::UnitY();
};

// Layout of lattice cells, neighbours found by matching the 3D lattice edges
// of their sides (a cell's identity is its lattice face, DESIGN.md), so no
// search over geometry is needed. Throws btf::Error if u, v are not distinct
// unit axis vectors, or a lattice edge is shared by more than two cells
// (non-manifold), or two cells that share an edge have inconsistent
// orientations (the edge is traversed in the same direction by both).
CellLayout layoutFromLatticeCells(const std::vector<LatticeCell>& cells);

// Closed surface of the cube [0, n]³, n × n cells per face, 6n² cells. Face
// order +X, −X, +Y, −Y, +Z, −Z; cell (i, j) of face f has id f·n² + j·n + i.
// Face frames (u, v): +X (+y, +z), −X (+z, +y), +Y (+z, +x), −Y (+x, +z),
// +Z (+x, +y), −Z (+y, +x). Precondition: n >= 1, else btf::Error.
std::vector<LatticeCell> cubeLatticeCells(int n);
CellLayout cubeLayout(int n);

}  // namespace btf::engine
