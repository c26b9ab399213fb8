// Partial re-synthesis (paper §3.3, issue #7: re-synthesize only what a drag
// and drop affects): moving an edge feature redoes exactly its colour's strip
// and the tiles with that colour on a side, moving an interior feature only
// its tile, and after any sequence of updates the session's tiles equal a
// fresh constrained synthesizeTiles byte for byte. Interior features and
// fixed corner samples are honoured verbatim. Small inputs (a smoothed noise
// exemplar of 24², 48 coefficients; w = 16, h = 4, Planar16) keep it fast.
#include "engine/synth/tile_synthesis_session.h"

#include "engine/synth/corner_sampling.h"
#include "engine/synth/tile_frame.h"
#include "engine/util/error.h"
#include "synth_test_data.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace btf::engine {

namespace {

constexpr int kBands = 2, kDims = 3 * kBands * kBands * kBands * kBands, kSize = 24;

const RotatedExemplars& exemplar() {
  static const RotatedExemplars ex = [] {
    const Exemplar noise = noiseExemplar(kSize, kSize, kDims, 21);
    std::vector<float> data(noise.data().size(), 0.0f);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const float* n = noise.texel((x + dx + kSize) % kSize, (y + dy + kSize) % kSize);
            for (int d = 0; d < kDims; ++d) data[(static_cast<std::size_t>(y) * kSize + x) * kDims + d] += n[d] / 9;
          }
    return RotatedExemplars(Exemplar::fromData(kSize, kSize, kDims, std::move(data)), kBands, kBands);
  }();
  return ex;
}

TileSynthesisOptions smallOptions() {
  TileSynthesisOptions o;
  o.set = TileSet::Planar16;
  o.colours = 2;
  o.tileSize = 16;
  o.edgeHeight = 4;
  o.patchSize = 8;
  o.searchRank = 8;
  o.cornerCandidates = 8;
  o.refinePatches = 2;
  o.interiorCutCandidates = 2;
  o.quiet = true;
  return o;
}

FeatureMask blob() {
  FeatureMask f;
  f.name = "blob";
  f.x = 5, f.y = 9, f.width = 3, f.height = 2;
  f.mask = {1, 1, 0,  //
            0, 1, 1};
  return f;
}

// An edge feature on colour 0 straddling t = h/2 and one inside tile 6.
SynthesisConstraints constraints(int edgeX, int interiorX) {
  SynthesisConstraints c;
  c.features = {blob()};
  c.placements.push_back({0, FeaturePlacement::Target::Edge, 0, 0, edgeX, 1});
  c.placements.push_back({0, FeaturePlacement::Target::Interior, 0, 6, interiorX, 5});
  return c;
}

void expectSameTiles(const SynthesizedTileSet& a, const SynthesizedTileSet& b) {
  ASSERT_EQ(a.tiles.size(), b.tiles.size());
  for (std::size_t t = 0; t < a.tiles.size(); ++t) {
    EXPECT_EQ(a.tiles[t].texels, b.tiles[t].texels) << "tile " << t;
    EXPECT_EQ(a.tiles[t].meanSeamError, b.tiles[t].meanSeamError) << "tile " << t;
  }
}

std::vector<int> tilesWithColour(const TileSynthesisOptions& o, int colour) {
  std::vector<int> ids;
  for (int id = 0; id < tileCount(o.set, o.colours); ++id) {
    const TileSignature s = tileSignature(o.set, id, o.colours);
    for (const SideSignature& side : s.sides)
      if (side.colour == colour) {
        ids.push_back(id);
        break;
      }
  }
  return ids;
}

}  // namespace

TEST(ConstraintsSession, UpdatesRedoOnlyWhatChangedAndEqualAFreshSynthesis) {
  const RotatedExemplars& ex = exemplar();
  const TileSynthesisOptions o = smallOptions();
  const int count = tileCount(o.set, o.colours);
  TileSynthesisSession session(ex, o);
  const ResynthesisReport first = session.update(constraints(5, 7));
  EXPECT_EQ(first.strips, (std::vector<int>{0, 1}));
  EXPECT_EQ(static_cast<int>(first.tiles.size()), count);

  // Drag the edge feature one texel: strip 0 and the tiles showing colour 0.
  const ResynthesisReport moved = session.update(constraints(6, 7));
  EXPECT_EQ(moved.strips, (std::vector<int>{0}));
  EXPECT_EQ(moved.tiles, tilesWithColour(o, 0));
  EXPECT_LT(moved.tiles.size(), first.tiles.size());
  std::printf("session: first update %zu strips, %zu tiles, %.3f s; edge feature moved: %zu strip, %zu tiles, "
              "%.3f s\n", first.strips.size(), first.tiles.size(), first.seconds, moved.strips.size(),
              moved.tiles.size(), moved.seconds);

  // Drag the interior feature: tile 6 only.
  const ResynthesisReport inside = session.update(constraints(6, 8));
  EXPECT_TRUE(inside.strips.empty());
  EXPECT_EQ(inside.tiles, (std::vector<int>{6}));
  std::printf("session: interior feature moved: %zu tiles, %.3f s\n", inside.tiles.size(), inside.seconds);
  // Nothing changed: nothing redone.
  const ResynthesisReport same = session.update(constraints(6, 8));
  EXPECT_TRUE(same.strips.empty() && same.tiles.empty());

  const SynthesizedTileSet fresh = synthesizeTiles(ex, o, constraints(6, 8));
  expectSameTiles(session.tiles(), fresh);
  EXPECT_EQ(session.constraints(), constraints(6, 8));

  // The other order of edits ends in the same bytes.
  TileSynthesisSession other(ex, o);
  other.update(constraints(5, 8));
  other.update(constraints(6, 8));
  expectSameTiles(other.tiles(), fresh);

  // Back to no constraints: exactly the unconstrained synthesis.
  // (Unplaced features do not count; TileSynthesis tests cover the overload
  // without constraints, whose path this is.)
  session.update(SynthesisConstraints{});
  SynthesisConstraints unplaced;
  unplaced.features = {blob()};
  expectSameTiles(session.tiles(), synthesizeTiles(ex, o, unplaced));
}

TEST(ConstraintsSession, InteriorFeaturesAndCornerSamplesAreKept) {
  const RotatedExemplars& ex = exemplar();
  const TileSynthesisOptions o = smallOptions();
  SynthesisConstraints c = constraints(5, 7);
  c.corners.push_back({1, {2, 3}, {15, 12}});
  TileSynthesisSession session(ex, o);
  session.update(c);
  const FeatureMask f = blob();
  const int w = o.tileSize;
  for (int by = 0; by < f.height; ++by)
    for (int bx = 0; bx < f.width; ++bx)
      if (f.contains(bx, by)) {
        const TexelSource expected{static_cast<std::uint16_t>(f.x + bx), static_cast<std::uint16_t>(f.y + by), 0};
        EXPECT_EQ(session.tiles().tiles[6].texels[static_cast<std::size_t>(5 + by) * w + 7 + bx], expected);
      }

  // The fixed samples stay where they are given; the others still move.
  const TileGeometry g{o.tileSize, o.edgeHeight};
  const CornerSampling free(ex, g, cornerSamplingOptions(o));
  const CornerSampling fixed(ex, g, cornerSamplingOptions(o), c.corners);
  EXPECT_EQ(fixed.left(1), (CornerSample{2, 3}));
  EXPECT_EQ(fixed.right(1), (CornerSample{15, 12}));
  // The outermost row of a '+' side of colour 1 at its start (the join takes
  // the start there, tile_frame.h) is the left sample's half-A quarter.
  for (int id = 0; id < tileCount(o.set, o.colours); ++id) {
    const TileSignature s = tileSignature(o.set, id, o.colours);
    if (!(s.sides[0] == SideSignature{1, true})) continue;
    const int x = g.half() - 1;  // stored texel (h/2 − 1, 0) of the south side
    EXPECT_EQ(session.tiles().tiles[static_cast<std::size_t>(id)].texels[static_cast<std::size_t>(x)],
              (TexelSource{static_cast<std::uint16_t>(2 + x), static_cast<std::uint16_t>(3 + g.half()), 0}))
        << "tile " << id;
  }
  EXPECT_NE(free.left(1), fixed.left(1));

  // Changing only the corner constraints redoes everything.
  c.corners[0].left = {3, 3};
  const ResynthesisReport all = session.update(c);
  EXPECT_EQ(all.strips.size(), 2u);
  EXPECT_EQ(static_cast<int>(all.tiles.size()), tileCount(o.set, o.colours));
  expectSameTiles(session.tiles(), synthesizeTiles(ex, o, c));

  // Invalid constraints leave the session as it was.
  SynthesisConstraints bad = c;
  bad.placements[0].colour = 5;
  EXPECT_THROW(session.update(bad), Error);
  EXPECT_EQ(session.constraints(), c);
}

TEST(ConstraintsSession, DiamondTakesNoConstraints) {
  TileSynthesisOptions o = smallOptions();
  o.method = "diamond";
  EXPECT_THROW(TileSynthesisSession(exemplar(), o), Error);
  EXPECT_THROW(synthesizeTiles(exemplar(), o, constraints(5, 7)), Error);
}

}  // namespace btf::engine
