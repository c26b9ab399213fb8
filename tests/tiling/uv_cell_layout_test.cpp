// Cell layouts from meshes with integer-grid UVs: the procedural plane and
// torus (seams across u = 0 / 1 and v = 0 / 1).
#include "engine/tiling/uv_cell_layout.h"

#include "engine/mesh/procedural.h"
#include "engine/tiling/wang_tiling.h"
#include "engine/util/error.h"

#include <gtest/gtest.h>

namespace btf::engine {
namespace {

constexpr std::array<std::array<int, 2>, 4> kStep{{{0, -1}, {1, 0}, {0, 1}, {-1, 0}}};

// Every neighbour across side s sits one step in direction s (modulo the
// period, if any), and meets us with its opposite side (rotation 0).
void expectGridLike(const UvCellLayout& uv, int periodU, int periodV) {
  const CellLayout& layout = uv.layout;
  for (int c = 0; c < layout.cellCount(); ++c) {
    for (int s = 0; s < 4; ++s) {
      if (layout.isBoundary(c, s)) continue;
      const CellSideRef n = layout.link(c, s).neighbour;
      EXPECT_EQ(n.side, (s + 2) % 4);
      EXPECT_EQ(layout.neighbourRotation(c, s), 0);
      const auto& step = kStep[static_cast<std::size_t>(s)];
      Eigen::Vector2i expected = uv.cellUv[static_cast<std::size_t>(c)] + Eigen::Vector2i(step[0], step[1]);
      if (periodU > 0) expected.x() = (expected.x() % periodU + periodU) % periodU;
      if (periodV > 0) expected.y() = (expected.y() % periodV + periodV) % periodV;
      EXPECT_EQ(uv.cellUv[static_cast<std::size_t>(n.cell)], expected) << "cell " << c << " side " << s;
    }
  }
}

//   +---+---+---+
//   |   |   |   |   makePlane(3, 2, 2): 3 × 2 cells, each 2 × 2 quads
//   +---+---+---+   (8 triangles): 6 cells, 10 boundary sides.
//   |   |   |   |
//   +---+---+---+
TEST(UvCellLayout, SubdividedPlaneIsTheGrid) {
  const UvCellLayout uv = layoutFromUvMesh(makePlane(3, 2, 2));
  checkLayout(uv.layout);
  EXPECT_EQ(uv.layout.cellCount(), 6);
  EXPECT_EQ(uv.layout.edgeCount(), gridLayout(3, 2).edgeCount());
  EXPECT_FALSE(uv.layout.isClosed());
  expectGridLike(uv, 0, 0);
  std::vector<int> trianglesPerCell(6, 0);
  for (int c : uv.triangleCell) ++trianglesPerCell[static_cast<std::size_t>(c)];
  for (int n : trianglesPerCell) EXPECT_EQ(n, 8);
}

TEST(UvCellLayout, TorusWithScaledUvsIsClosed) {
  constexpr int kRing = 8, kTube = 4;
  TriangleMesh torus = makeTorus(kRing, kTube);
  for (Eigen::Vector2d& uv : torus.uvs) uv = Eigen::Vector2d(uv.x() * kRing, uv.y() * kTube);
  const UvCellLayout uv = layoutFromUvMesh(torus);
  checkLayout(uv.layout);
  EXPECT_EQ(uv.layout.cellCount(), kRing * kTube);
  EXPECT_TRUE(uv.layout.isClosed());
  expectGridLike(uv, kRing, kTube);
  const WangTiling tiling = assignWangTiles(uv.layout, {TileSet::Planar16, 2, 4});
  for (int e = 0; e < uv.layout.edgeCount(); ++e) {
    const LatticeEdge& edge = uv.layout.edges[static_cast<std::size_t>(e)];
    EXPECT_TRUE(sidesMayMeet(tiling.sideSignature(edge.first), tiling.sideSignature(edge.second)));
  }
}

TEST(UvCellLayout, RejectsNonGridUvs) {
  TriangleMesh plane = makePlane(2, 2);
  for (Eigen::Vector2d& uv : plane.uvs) uv *= 1.5;  // cell lines cut through triangles
  EXPECT_THROW(layoutFromUvMesh(plane), Error);
  TriangleMesh mirrored = makePlane(2, 2);
  for (Eigen::Vector2d& uv : mirrored.uvs) uv.x() = 2.0 - uv.x();  // orientation-reversing
  EXPECT_THROW(layoutFromUvMesh(mirrored), Error);
  TriangleMesh noUv = makePlane(1, 1);
  noUv.uvTriangles.clear();
  EXPECT_THROW(layoutFromUvMesh(noUv), Error);
}

}  // namespace
}  // namespace btf::engine
