// Quad cell layouts and their builders (grid, lattice cells, cube). The
// lattice builder matches sides by their 3D lattice edge, the way cells of a
// polycube integer-grid map find their neighbours across chart boundaries.
#include "engine/tiling/cell_layout.h"

#include "engine/tiling/canonical_arrangement.h"
#include "engine/util/error.h"

#include <algorithm>
#include <cstddef>
#include <map>
#include <tuple>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

// Directed lattice segment of side k of a lattice cell, counter-clockwise.
std::array<Eigen::Vector3i, 2> sideSegment(const LatticeCell& cell, int side) {
  const Eigen::Vector3i c0 = cell.origin;
  const Eigen::Vector3i c1 = cell.origin + cell.u;
  const Eigen::Vector3i c2 = cell.origin + cell.u + cell.v;
  const Eigen::Vector3i c3 = cell.origin + cell.v;
  switch (side) {
    case kSouth: return {c0, c1};
    case kEast: return {c1, c2};
    case kNorth: return {c2, c3};
    default: return {c3, c0};
  }
}

bool isUnitAxis(const Eigen::Vector3i& a) { return a.cwiseAbs().sum() == 1 && a.cwiseAbs().maxCoeff() == 1; }

}  // namespace

const CellSideLink& CellLayout::link(int cell, int side) const {
  BTF_CHECK(cell >= 0 && cell < cellCount() && side >= 0 && side < kTileSides);
  return cells[idx(cell)][idx(side)];
}

bool CellLayout::isClosed() const {
  return std::none_of(edges.begin(), edges.end(), [](const LatticeEdge& e) { return e.isBoundary(); });
}

int CellLayout::neighbourRotation(int cell, int side) const {
  const CellSideLink& l = link(cell, side);
  BTF_CHECK(l.neighbour.cell >= 0);
  return wrapQuarterTurns(side + 2 - l.neighbour.side);
}

CellLayout layoutFromLinks(const std::vector<std::array<CellSideRef, 4>>& neighbours) {
  const int count = static_cast<int>(neighbours.size());
  CellLayout layout;
  layout.cells.resize(neighbours.size());
  for (int c = 0; c < count; ++c) {
    for (int s = 0; s < kTileSides; ++s) {
      const CellSideRef n = neighbours[idx(c)][idx(s)];
      if (n.cell < 0) continue;
      if (n.cell >= count || n.side < 0 || n.side >= kTileSides)
        fail("cell layout: cell {} side {} links to cell {} side {}, out of range", c, s, n.cell, n.side);
      const CellSideRef back = neighbours[idx(n.cell)][idx(n.side)];
      if (back != CellSideRef{c, s})
        fail("cell layout: cell {} side {} links to cell {} side {}, which does not link back", c, s, n.cell, n.side);
      if (n == CellSideRef{c, s}) fail("cell layout: cell {} side {} links to itself", c, s);
    }
  }
  for (int c = 0; c < count; ++c) {
    for (int s = 0; s < kTileSides; ++s) {
      CellSideLink& l = layout.cells[idx(c)][idx(s)];
      if (l.edge >= 0) continue;  // already assigned from the other side
      const CellSideRef n = neighbours[idx(c)][idx(s)];
      l.edge = layout.edgeCount();
      l.neighbour = n.cell >= 0 ? n : CellSideRef{};
      LatticeEdge edge{CellSideRef{c, s}, CellSideRef{}};
      if (n.cell >= 0) {
        CellSideLink& other = layout.cells[idx(n.cell)][idx(n.side)];
        other.edge = l.edge;
        other.neighbour = CellSideRef{c, s};
        edge.second = n;
      }
      layout.edges.push_back(edge);
    }
  }
  return layout;
}

void checkLayout(const CellLayout& layout) {
  std::vector<int> seen(layout.edges.size(), 0);
  for (int c = 0; c < layout.cellCount(); ++c) {
    for (int s = 0; s < kTileSides; ++s) {
      const CellSideLink& l = layout.cells[idx(c)][idx(s)];
      if (l.edge < 0 || l.edge >= layout.edgeCount())
        fail("cell layout: cell {} side {} has edge {}, outside [0, {})", c, s, l.edge, layout.edgeCount());
      ++seen[idx(l.edge)];
      const LatticeEdge& e = layout.edges[idx(l.edge)];
      const CellSideRef self{c, s};
      const CellSideRef other = e.first == self ? e.second : e.first;
      if (e.first != self && e.second != self)
        fail("cell layout: edge {} does not list cell {} side {}", l.edge, c, s);
      if (other != l.neighbour && !(other.cell < 0 && l.neighbour.cell < 0))
        fail("cell layout: cell {} side {}: neighbour disagrees with edge {}", c, s, l.edge);
      if (l.neighbour.cell >= 0) {
        if (l.neighbour.cell >= layout.cellCount() || l.neighbour.side < 0 || l.neighbour.side >= kTileSides)
          fail("cell layout: cell {} side {} has an out-of-range neighbour", c, s);
        const CellSideLink& back = layout.cells[idx(l.neighbour.cell)][idx(l.neighbour.side)];
        if (back.neighbour != self || back.edge != l.edge)
          fail("cell layout: cell {} side {} and its neighbour do not agree", c, s);
      }
    }
  }
  for (int e = 0; e < layout.edgeCount(); ++e) {
    const int expected = layout.edges[idx(e)].isBoundary() ? 1 : 2;
    if (seen[idx(e)] != expected)
      fail("cell layout: edge {} is used by {} cell sides, expected {}", e, seen[idx(e)], expected);
  }
}

CellLayout gridLayout(int nu, int nv, bool periodicU, bool periodicV) {
  if (nu < 1 || nv < 1) fail("grid layout: size {} x {} must be at least 1 x 1", nu, nv);
  std::vector<std::array<CellSideRef, 4>> neighbours(idx(nu * nv));
  // Neighbour cell in direction (di, dj), or −1 past an open boundary.
  auto cellAt = [&](int i, int j) {
    if (periodicU) i = (i % nu + nu) % nu;
    if (periodicV) j = (j % nv + nv) % nv;
    return i < 0 || i >= nu || j < 0 || j >= nv ? -1 : j * nu + i;
  };
  constexpr std::array<std::array<int, 2>, kTileSides> kStep{{{0, -1}, {1, 0}, {0, 1}, {-1, 0}}};
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      for (int s = 0; s < kTileSides; ++s) {
        const int n = cellAt(i + kStep[idx(s)][0], j + kStep[idx(s)][1]);
        // Facing side: south meets north, east meets west (all rotations 0).
        neighbours[idx(j * nu + i)][idx(s)] = n < 0 ? CellSideRef{} : CellSideRef{n, (s + 2) % kTileSides};
      }
    }
  }
  return layoutFromLinks(neighbours);
}

CellLayout layoutFromLatticeCells(const std::vector<LatticeCell>& cells) {
  // Key: the doubled midpoint of a unit lattice segment identifies it.
  using Key = std::tuple<int, int, int>;
  std::map<Key, std::vector<CellSideRef>> sidesOfEdge;
  const int count = static_cast<int>(cells.size());
  for (int c = 0; c < count; ++c) {
    const LatticeCell& cell = cells[idx(c)];
    if (!isUnitAxis(cell.u) || !isUnitAxis(cell.v) || cell.u.cwiseAbs() == cell.v.cwiseAbs())
      fail("lattice cells: cell {} has axes u = ({}, {}, {}), v = ({}, {}, {}); need two different unit axes", c,
           cell.u.x(), cell.u.y(), cell.u.z(), cell.v.x(), cell.v.y(), cell.v.z());
    for (int s = 0; s < kTileSides; ++s) {
      const auto seg = sideSegment(cell, s);
      const Eigen::Vector3i mid2 = seg[0] + seg[1];
      sidesOfEdge[Key{mid2.x(), mid2.y(), mid2.z()}].push_back(CellSideRef{c, s});
    }
  }
  std::vector<std::array<CellSideRef, 4>> neighbours(cells.size());
  for (const auto& [key, sides] : sidesOfEdge) {
    if (sides.size() > 2)
      fail("lattice cells: the lattice edge at doubled midpoint ({}, {}, {}) is shared by {} cells (non-manifold)",
           std::get<0>(key), std::get<1>(key), std::get<2>(key), sides.size());
    if (sides.size() != 2) continue;
    const auto a = sideSegment(cells[idx(sides[0].cell)], sides[0].side);
    const auto b = sideSegment(cells[idx(sides[1].cell)], sides[1].side);
    // Consistently oriented neighbours walk their shared edge in opposite directions.
    if (a[0] != b[1])
      fail("lattice cells: cells {} and {} share a lattice edge with inconsistent orientation", sides[0].cell,
           sides[1].cell);
    neighbours[idx(sides[0].cell)][idx(sides[0].side)] = sides[1];
    neighbours[idx(sides[1].cell)][idx(sides[1].side)] = sides[0];
  }
  return layoutFromLinks(neighbours);
}

std::vector<LatticeCell> cubeLatticeCells(int n) {
  if (n < 1) fail("cube layout: {} cells per face side must be at least 1", n);
  const Eigen::Vector3i x = Eigen::Vector3i::UnitX();
  const Eigen::Vector3i y = Eigen::Vector3i::UnitY();
  const Eigen::Vector3i z = Eigen::Vector3i::UnitZ();
  const Eigen::Vector3i zero = Eigen::Vector3i::Zero();
  // (origin, u, v) per face, u × v outward.
  const std::array<LatticeCell, 6> faces{{
      {n * x, y, z},  // +X
      {zero, z, y},   // −X
      {n * y, z, x},  // +Y
      {zero, x, z},   // −Y
      {n * z, x, y},  // +Z
      {zero, y, x},   // −Z
  }};
  std::vector<LatticeCell> cells;
  cells.reserve(idx(6 * n * n));
  for (const LatticeCell& face : faces)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) cells.push_back({face.origin + i * face.u + j * face.v, face.u, face.v});
  return cells;
}

CellLayout cubeLayout(int n) { return layoutFromLatticeCells(cubeLatticeCells(n)); }

}  // namespace btf::engine
