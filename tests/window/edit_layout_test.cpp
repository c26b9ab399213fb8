// What `btftile edit` draws where (apps/btftile/edit_layout.h): window points
// and exemplar / tile coordinates round-trip (y up on screen), drops within
// h/2 of a side hit that side's edge and elsewhere the interior, the tiles sit
// in the Planar16 grid by canonical id, and a composed frame shows the
// exemplar's texels and the edge colours where the layout says. No window.
#include "apps/btftile/edit_layout.h"
#include "engine/util/error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace btf::app {
namespace {

EditLayout planar(int panel = 300) {
  return EditLayout(1100, 600, 64, 64, engine::TileSet::Planar16, 2, 32, 16, panel);
}

TEST(EditLayout, ExemplarPointsRoundTripWithYUp) {
  const EditLayout layout = planar();
  EXPECT_GE(layout.scale(), 1.0);
  EXPECT_EQ(layout.scale(), std::floor(layout.scale()));  // whole pixels per texel (scale ≥ 2)
  EXPECT_GE(layout.scale(), 2.0);
  for (const auto& [ex, ey] : {std::pair{0.5, 0.5}, std::pair{10.25, 50.75}, std::pair{63.5, 63.5}}) {
    const auto w = layout.exemplarToWindow(ex, ey);
    double x = 0, y = 0;
    ASSERT_TRUE(layout.exemplarPoint(w[0], w[1], x, y));
    EXPECT_NEAR(x, ex, 1e-9);
    EXPECT_NEAR(y, ey, 1e-9);
  }
  // Row 0 of the exemplar is drawn at the bottom.
  EXPECT_GT(layout.exemplarToWindow(0.5, 0.5)[1], layout.exemplarToWindow(0.5, 63.5)[1]);
  double x = 0, y = 0;
  EXPECT_FALSE(layout.exemplarPoint(layout.panelRect().x + 5, 5, x, y));
}

TEST(EditLayout, TilesFollowTheGridAndStayLeftOfThePanel) {
  const EditLayout layout = planar();
  for (int t = 0; t < 16; ++t) {
    const EditRect r = layout.tileRect(t);
    EXPECT_LE(r.x + r.width, layout.panelRect().x) << t;
    EXPECT_LE(r.y + r.height, layout.windowHeight()) << t;
    EXPECT_NEAR(r.x, layout.tileRect(t % 4).x, 1e-9) << t;       // column = id mod 4
    EXPECT_NEAR(r.y, layout.tileRect(4 * (t / 4)).y, 1e-9) << t;  // row = id / 4
    EXPECT_GE(r.x, layout.exemplarRect().x + layout.exemplarRect().width);
  }
  EXPECT_THROW(layout.tileRect(16), Error);
  EXPECT_THROW(EditLayout(100, 100, 64, 64, engine::TileSet::Planar16, 2, 32, 16, 100), Error);
}

TEST(EditLayout, DropTargetsPickTheNearSideOrTheInterior) {
  const EditLayout layout = planar();
  auto at = [&](int tile, double x, double y) {
    const auto w = layout.tileToWindow(tile, x, y);
    return layout.dropTarget(w[0], w[1]);
  };
  using Kind = DropTarget::Kind;
  const DropTarget south = at(6, 16.5, 2.5);
  EXPECT_EQ(south.kind, Kind::Edge);
  EXPECT_EQ(south.tile, 6);
  EXPECT_EQ(south.side, engine::kSouth);
  EXPECT_NEAR(south.x, 16.5, 1e-9);
  EXPECT_NEAR(south.y, 2.5, 1e-9);
  EXPECT_EQ(at(6, 30.5, 16).side, engine::kEast);
  EXPECT_EQ(at(6, 16, 25).side, engine::kNorth);
  EXPECT_EQ(at(6, 7.5, 16).side, engine::kWest);
  const DropTarget inside = at(6, 16, 16);
  EXPECT_EQ(inside.kind, Kind::Interior);
  EXPECT_EQ(inside.side, -1);
  const auto gap = layout.tileToWindow(0, 32, 16);  // between tiles 0 and 1
  EXPECT_EQ(layout.dropTarget(gap[0] + 1.5, gap[1]).kind, Kind::None);
  EXPECT_EQ(layout.dropTarget(5, 5).kind, Kind::None);  // on the exemplar
}

TEST(EditLayout, ComposedFrameShowsExemplarAndEdgeColours) {
  const EditLayout layout = planar();
  engine::ExemplarImage ex{64, 64, std::vector<float>(64 * 64 * 3, 0.0f)};
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) ex.rgb[(y * 64 + x) * 3] = static_cast<float>(x + 64 * y);  // red = id
  std::vector<std::vector<float>> tiles(16, std::vector<float>(32 * 32 * 3, 0.25f));
  EditScene scene;
  scene.exemplar = &ex;
  scene.tiles = &tiles;
  const engine::Image frame = composeEditFrame(layout, scene);
  ASSERT_EQ(frame.width, 1100);
  ASSERT_EQ(frame.height, 600);
  for (const auto& [tx, ty] : {std::pair{3, 7}, std::pair{60, 2}, std::pair{31, 63}}) {
    const auto w = layout.exemplarToWindow(tx + 0.5, ty + 0.5);
    EXPECT_EQ(frame.at(static_cast<int>(w[0]), static_cast<int>(w[1]))[0], static_cast<float>(tx + 64 * ty));
  }
  // Tile 0's south side (colour 0) in edge colour 0; its centre in the tile's own colour.
  const auto side = layout.tileToWindow(0, 16.5, 0.4);
  const auto colour = edgeColourRgb(engine::tileSignature(engine::TileSet::Planar16, 0).sides[0].colour);
  EXPECT_EQ(frame.at(static_cast<int>(side[0]), static_cast<int>(side[1]))[2], colour[2]);
  const auto centre = layout.tileToWindow(0, 16.5, 16.5);
  EXPECT_EQ(frame.at(static_cast<int>(centre[0]), static_cast<int>(centre[1]))[1], 0.25f);
}

}  // namespace
}  // namespace btf::app
