// Cell layouts: grid (plane, cylinder, torus), lattice cells and the cube.
#include "engine/tiling/cell_layout.h"

#include "engine/tiling/canonical_arrangement.h"
#include "engine/util/error.h"

#include <gtest/gtest.h>

namespace btf::engine {
namespace {

int boundarySides(const CellLayout& layout) {
  int count = 0;
  for (int c = 0; c < layout.cellCount(); ++c)
    for (int s = 0; s < 4; ++s) count += layout.isBoundary(c, s) ? 1 : 0;
  return count;
}

//   +---+---+---+
//   | 3 | 4 | 5 |     3 × 2 plane: 6 cells, 17 edges (3·3 horizontal +
//   +---+---+---+     4·2 vertical), 10 of them on the boundary.
//   | 0 | 1 | 2 |
//   +---+---+---+
TEST(CellLayout, PlaneGrid) {
  const CellLayout layout = gridLayout(3, 2);
  checkLayout(layout);
  EXPECT_EQ(layout.cellCount(), 6);
  EXPECT_EQ(layout.edgeCount(), 17);
  EXPECT_EQ(boundarySides(layout), 10);
  EXPECT_FALSE(layout.isClosed());
  EXPECT_EQ(layout.link(1, kEast).neighbour, (CellSideRef{2, kWest}));
  EXPECT_EQ(layout.link(1, kNorth).neighbour, (CellSideRef{4, kSouth}));
  EXPECT_TRUE(layout.isBoundary(1, kSouth));
  EXPECT_EQ(layout.link(1, kEast).edge, layout.link(2, kWest).edge);
  EXPECT_EQ(layout.neighbourRotation(1, kEast), 0);
}

TEST(CellLayout, CylinderAndTorus) {
  const CellLayout cylinder = gridLayout(3, 2, true, false);
  checkLayout(cylinder);
  EXPECT_EQ(cylinder.edgeCount(), 3 * 3 + 3 * 2);
  EXPECT_EQ(boundarySides(cylinder), 6);
  EXPECT_EQ(cylinder.link(2, kEast).neighbour, (CellSideRef{0, kWest}));

  const CellLayout torus = gridLayout(3, 2, true, true);
  checkLayout(torus);
  EXPECT_TRUE(torus.isClosed());
  EXPECT_EQ(torus.edgeCount(), 2 * 6);
  EXPECT_EQ(torus.link(4, kNorth).neighbour, (CellSideRef{1, kSouth}));

  // One cell wide: the cell meets itself (east side = west side's edge).
  const CellLayout ring = gridLayout(1, 1, true, true);
  checkLayout(ring);
  EXPECT_EQ(ring.edgeCount(), 2);
  EXPECT_EQ(ring.link(0, kEast).neighbour, (CellSideRef{0, kWest}));
  EXPECT_THROW(gridLayout(0, 3), Error);
}

TEST(CellLayout, CubeIsClosedWithTurningFrames) {
  for (int n : {1, 2, 3}) {
    const CellLayout cube = cubeLayout(n);
    checkLayout(cube);
    EXPECT_EQ(cube.cellCount(), 6 * n * n);
    EXPECT_EQ(cube.edgeCount(), 12 * n * n);  // 4 sides per cell, 2 cells per edge
    EXPECT_TRUE(cube.isClosed());
  }
  // n = 1. Top face +Z (cell 4, u = +x, v = +y) and face +X (cell 0, u = +y,
  // v = +z) share the edge x = 1, z = 1. Unfolded into the top plane, the +X
  // face's u = +y is the top's v: its frame is turned by one quarter turn.
  //
  //        +-----+
  //        |  +Z |  east side (s = 1)
  //        | u→x |=====  meets +X's north side (t = 2): r = 1 + 2 − 2 = 1
  //        +-----+
  const CellLayout cube = cubeLayout(1);
  EXPECT_EQ(cube.link(4, kEast).neighbour, (CellSideRef{0, kNorth}));
  EXPECT_EQ(cube.neighbourRotation(4, kEast), 1);
  EXPECT_EQ(cube.neighbourRotation(0, kNorth), 3);
  // Inside a face of a larger cube frames agree.
  const CellLayout cube3 = cubeLayout(3);
  EXPECT_EQ(cube3.link(4 * 9 + 4, kEast).neighbour, (CellSideRef{4 * 9 + 5, kWest}));
  EXPECT_EQ(cube3.neighbourRotation(4 * 9 + 4, kEast), 0);
}

TEST(CellLayout, LatticeCellsAgreeWithGrid) {
  // A 2 × 2 patch of the z = 0 plane as lattice cells is the 2 × 2 grid.
  std::vector<LatticeCell> cells;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      cells.push_back({Eigen::Vector3i(i, j, 0), Eigen::Vector3i::UnitX(), Eigen::Vector3i::UnitY()});
  const CellLayout fromLattice = layoutFromLatticeCells(cells);
  const CellLayout grid = gridLayout(2, 2);
  ASSERT_EQ(fromLattice.cellCount(), grid.cellCount());
  for (int c = 0; c < 4; ++c)
    for (int s = 0; s < 4; ++s) EXPECT_EQ(fromLattice.link(c, s).neighbour, grid.link(c, s).neighbour) << c << s;

  // Flipping one cell's orientation (u ↔ v) is rejected, as is a bad axis.
  std::vector<LatticeCell> flipped = cells;
  std::swap(flipped[1].u, flipped[1].v);
  EXPECT_THROW(layoutFromLatticeCells(flipped), Error);
  std::vector<LatticeCell> bad = cells;
  bad[0].v = Eigen::Vector3i(1, 1, 0);
  EXPECT_THROW(layoutFromLatticeCells(bad), Error);
  // Three cells on one lattice edge: non-manifold.
  std::vector<LatticeCell> fin = {{Eigen::Vector3i(0, 0, 0), Eigen::Vector3i::UnitX(), Eigen::Vector3i::UnitY()},
                                  {Eigen::Vector3i(1, 0, 0), Eigen::Vector3i::UnitX(), Eigen::Vector3i::UnitY()},
                                  {Eigen::Vector3i(1, 0, 0), Eigen::Vector3i::UnitZ(), Eigen::Vector3i::UnitY()}};
  EXPECT_THROW(layoutFromLatticeCells(fin), Error);
}

TEST(CellLayout, LinksMustBeSymmetric) {
  std::vector<std::array<CellSideRef, 4>> links(2);
  links[0][kEast] = {1, kWest};  // cell 1 does not link back
  EXPECT_THROW(layoutFromLinks(links), Error);
  links[1][kWest] = {0, kEast};
  EXPECT_NO_THROW(checkLayout(layoutFromLinks(links)));
}

}  // namespace
}  // namespace btf::engine
