// Wang tiling of grids and cubes: matching edges, Eulerian balance, tiles
// that reproduce the cell signatures, determinism.
#include "engine/tiling/wang_tiling.h"

#include "engine/util/error.h"

#include <gtest/gtest.h>

#include <string>

namespace btf::engine {
namespace {

struct Case {
  std::string name;
  CellLayout layout;
};

std::vector<Case> layouts() {
  std::vector<Case> cases;
  for (int n : {1, 2, 3, 5}) {
    cases.push_back({"plane" + std::to_string(n), gridLayout(n, n + 1)});
    cases.push_back({"cylinder" + std::to_string(n), gridLayout(n, n + 2, true, false)});
    cases.push_back({"torus" + std::to_string(n), gridLayout(n + 1, n, true, true)});
    cases.push_back({"cube" + std::to_string(n), cubeLayout(n)});
  }
  cases.push_back({"plane1x1", gridLayout(1, 1)});
  cases.push_back({"bigtorus", gridLayout(24, 17, true, true)});
  return cases;
}

// Checks every property the arrangement promises for one tiling.
void checkTiling(const CellLayout& layout, const WangTiling& tiling, const std::string& name) {
  SCOPED_TRACE(name);
  ASSERT_EQ(static_cast<int>(tiling.edgeColour.size()), layout.edgeCount());
  ASSERT_EQ(tiling.cellSignatures.size(), layout.cells.size());
  ASSERT_EQ(tiling.cellTiles.size(), layout.cells.size());
  for (int e = 0; e < layout.edgeCount(); ++e) {
    const LatticeEdge& edge = layout.edges[static_cast<std::size_t>(e)];
    const SideSignature a = tiling.sideSignature(edge.first);
    ASSERT_EQ(a.colour, tiling.edgeColour[static_cast<std::size_t>(e)]);
    if (edge.isBoundary()) continue;
    const SideSignature b = tiling.sideSignature(edge.second);
    ASSERT_TRUE(sidesMayMeet(a, b)) << "edge " << e;
  }
  for (int c = 0; c < layout.cellCount(); ++c) {
    const TileSignature& cell = tiling.cellSignatures[static_cast<std::size_t>(c)];
    int plus = 0;
    for (const SideSignature& s : cell.sides) plus += s.plus ? 1 : 0;
    // Boundary cells too: boundary sides join the virtual vertex.
    ASSERT_EQ(plus, 2) << "cell " << c;
    const CellTile tile = tiling.cellTiles[static_cast<std::size_t>(c)];
    ASSERT_GE(tile.tileId, 0);
    ASSERT_LT(tile.tileId, tileCount(TileSet::Surface96, tiling.colours));
    ASSERT_LT(tile.tileId, tileCount(tiling.tileSet, tiling.colours));
    ASSERT_EQ(placedTileSignature(tiling.tileSet, tile, tiling.colours), cell) << "cell " << c;
    // The same id names the same tile in the 96 set.
    ASSERT_EQ(rotateSignature(tileSignature(TileSet::Surface96, tile.tileId, tiling.colours), tile.rotation), cell);
  }
}

TEST(WangTiling, Surface96OnGridsAndCubes) {
  for (const Case& c : layouts()) {
    for (std::uint64_t seed : {0ULL, 1ULL, 12345ULL}) {
      const WangTiling tiling = assignWangTiles(c.layout, {TileSet::Surface96, 2, seed});
      checkTiling(c.layout, tiling, c.name + " seed " + std::to_string(seed));
      for (const CellTile& t : tiling.cellTiles) EXPECT_EQ(t.rotation, 0);
    }
  }
}

TEST(WangTiling, Planar16OnGridsUsesThePlanarRule) {
  for (const Case& c : layouts()) {
    if (c.name.starts_with("cube")) continue;
    const WangTiling tiling = assignWangTiles(c.layout, {TileSet::Planar16, 2, 9});
    checkTiling(c.layout, tiling, c.name);
    for (int cell = 0; cell < c.layout.cellCount(); ++cell) {
      EXPECT_LT(tiling.cellTiles[static_cast<std::size_t>(cell)].tileId, 16);
      EXPECT_EQ(tiling.cellTiles[static_cast<std::size_t>(cell)].rotation, 0);  // grid frames all agree
      EXPECT_TRUE(isPlanarSignature(tiling.cellSignatures[static_cast<std::size_t>(cell)]));
    }
  }
  // A cube has no global u/v: the planar rule cannot apply.
  EXPECT_THROW(assignWangTiles(cubeLayout(2), {TileSet::Planar16, 2, 0}), Error);
}

//   +---------+---------+
//   |    1    |  0 turned by a quarter turn: the lattice-cell frame of cell 1
//   |  u → x  |  u = +y, v = −x (still normal +z). Planar16 gives it tile
//   +---------+  rotation ρ = 1 so that its tile frame matches cell 0's.
//   |    0    |
//   +---------+
TEST(WangTiling, Planar16RotatesTilesIntoAGlobalFrame) {
  const std::vector<LatticeCell> cells = {
      {Eigen::Vector3i(0, 0, 0), Eigen::Vector3i::UnitX(), Eigen::Vector3i::UnitY()},
      {Eigen::Vector3i(1, 1, 0), Eigen::Vector3i::UnitY(), -Eigen::Vector3i::UnitX()},
  };
  const CellLayout layout = layoutFromLatticeCells(cells);
  ASSERT_EQ(layout.link(0, kNorth).neighbour, (CellSideRef{1, kWest}));
  EXPECT_EQ(layout.neighbourRotation(0, kNorth), 1);
  const WangTiling tiling = assignWangTiles(layout, {TileSet::Planar16, 2, 3});
  checkTiling(layout, tiling, "turned pair");
  EXPECT_EQ(tiling.cellTiles[0].rotation, 0);
  EXPECT_EQ(tiling.cellTiles[1].rotation, 3);  // ρ_Q = ρ_P − r = −1
  // Cell 1's west side is the global south: '+'.
  EXPECT_TRUE(tiling.cellSignatures[1].sides[kWest].plus);
  EXPECT_FALSE(tiling.cellSignatures[0].sides[kNorth].plus);
}

TEST(WangTiling, DeterministicAndSeedDependent) {
  const CellLayout cube = cubeLayout(4);
  const WangTiling a = assignWangTiles(cube, {TileSet::Surface96, 2, 42});
  const WangTiling b = assignWangTiles(cube, {TileSet::Surface96, 2, 42});
  const WangTiling c = assignWangTiles(cube, {TileSet::Surface96, 2, 43});
  EXPECT_EQ(a.edgeColour, b.edgeColour);
  EXPECT_EQ(a.cellSignatures, b.cellSignatures);
  EXPECT_EQ(a.cellTiles, b.cellTiles);
  EXPECT_NE(a.edgeColour, c.edgeColour);
  EXPECT_NE(a.cellTiles, c.cellTiles);

}

// Exact answer, pinned so that a change of the hash or of the walk (which
// would silently redress every saved dressing) is noticed.
//
//          e2:1      e6:1        edge ids in order of first appearance
//        +------+------+         (cell 0 sides S, E, N, W, then cell 1);
//   e3:0 |  0   e1:0  1 | e5:1   colours of seed 0 after the colon
//        +------+------+
//          e0:1      e4:1
TEST(WangTiling, ExactAnswerOnTwoCells) {
  const CellLayout layout = gridLayout(2, 1);
  const WangTiling planar = assignWangTiles(layout, {TileSet::Planar16, 2, 0});
  EXPECT_EQ(planar.edgeColour, (std::vector<int>{1, 0, 1, 0, 1, 1, 1}));
  // Colour codes S + 2E + 4N + 8W: cell 0 = 1 + 4 = 5, cell 1 = 1 + 2 + 4 = 7.
  EXPECT_EQ(planar.cellTiles, (std::vector<CellTile>{{5, 0}, {7, 0}}));
  // Same colours; the Eulerian walk gives cell 0 '+' on S, N (pattern 4) and
  // cell 1 '+' on E, W (pattern 5), so e1 is '−' for cell 0, '+' for cell 1.
  const WangTiling surface = assignWangTiles(layout, {TileSet::Surface96, 2, 0});
  EXPECT_EQ(surface.edgeColour, planar.edgeColour);
  EXPECT_EQ(surface.cellTiles, (std::vector<CellTile>{{4 * 16 + 5, 0}, {5 * 16 + 7, 0}}));
}

TEST(WangTiling, ColoursAreRoughlyUniformAndAllTilesAppear) {
  const CellLayout torus = gridLayout(40, 40, true, true);
  for (int colours : {2, 3}) {
    const WangTiling tiling = assignWangTiles(torus, {TileSet::Surface96, colours, 5});
    std::vector<int> histogram(static_cast<std::size_t>(colours), 0);
    for (int c : tiling.edgeColour) ++histogram[static_cast<std::size_t>(c)];
    const double expected = static_cast<double>(torus.edgeCount()) / colours;
    for (int h : histogram) EXPECT_NEAR(h, expected, 0.1 * expected);
    checkTiling(torus, tiling, "colours " + std::to_string(colours));
  }
  // On a large cube every one of the 96 tiles is used.
  const WangTiling tiling = assignWangTiles(cubeLayout(12), {TileSet::Surface96, 2, 1});
  std::vector<int> used(96, 0);
  for (const CellTile& t : tiling.cellTiles) ++used[static_cast<std::size_t>(t.tileId)];
  for (int id = 0; id < 96; ++id) EXPECT_GT(used[static_cast<std::size_t>(id)], 0) << id;
}

TEST(WangTiling, RejectsBadOptions) {
  EXPECT_THROW(assignWangTiles(gridLayout(2, 2), {TileSet::Surface96, 0, 0}), Error);
  CellLayout broken = gridLayout(2, 2);
  broken.cells[0][kEast].edge = 99;
  EXPECT_THROW(assignWangTiles(broken, {}), Error);
}

}  // namespace
}  // namespace btf::engine
