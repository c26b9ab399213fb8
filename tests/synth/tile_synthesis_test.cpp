// Four-step Wang BTF tile synthesis and the diamond baseline (paper §3.2):
// every texel has a valid source, tile sides are exactly the stored strip
// halves turned per the canonical arrangement, corners follow the joins,
// results are deterministic and options are validated. Small exemplars
// (24×24, 2×2 bands = 48 coefficients) and w = 16, h = 4 keep it fast.
#include "engine/synth/tile_synthesis.h"

#include "engine/codec/shbtf.h"
#include "engine/synth/corner_sampling.h"
#include "engine/synth/seam_metrics.h"
#include "engine/synth/graph_cut.h"
#include "engine/synth/tile_frame.h"
#include "engine/synth/tile_interior.h"
#include "engine/util/error.h"
#include "synth_test_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <set>
#include <tuple>
#include <string>

namespace btf::engine {

namespace {

constexpr int kBands = 2;
constexpr int kDims = 3 * kBands * kBands * kBands * kBands;

// Smooth-ish random texture: noise blurred over a 3×3 box, so seams cost
// something but good joins exist.
Exemplar smoothExemplar(int size, std::uint64_t seed) {
  const Exemplar noise = noiseExemplar(size, size, kDims, seed);
  std::vector<float> data(static_cast<std::size_t>(size) * size * kDims, 0.0f);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const float* n = noise.texel((x + dx + size) % size, (y + dy + size) % size);
          for (int d = 0; d < kDims; ++d) data[(static_cast<std::size_t>(y) * size + x) * kDims + d] += n[d] / 9.0f;
        }
  return Exemplar::fromData(size, size, kDims, std::move(data));
}

TileSynthesisOptions smallOptions(TileSet set) {
  TileSynthesisOptions o;
  o.set = set;
  o.tileSize = 16;
  o.edgeHeight = 4;
  o.patchSize = 8;
  o.searchRank = 8;
  o.cornerCandidates = 8;
  o.refinePatches = 2;
  o.interiorCutCandidates = 2;  // exercised, and the tests stay fast
  o.quiet = true;
  return o;
}

void expectValidSources(const SynthesizedTileSet& set, int width, int height) {
  ASSERT_EQ(static_cast<int>(set.tiles.size()), tileCount(set.set, set.colours));
  for (std::size_t t = 0; t < set.tiles.size(); ++t) {
    ASSERT_EQ(set.tiles[t].texels.size(), static_cast<std::size_t>(set.tileSize) * set.tileSize);
    for (const TexelSource& s : set.tiles[t].texels) {
      ASSERT_LT(s.x, width) << "tile " << t;
      ASSERT_LT(s.y, height) << "tile " << t;
      ASSERT_LT(s.quarterTurns, 4) << "tile " << t;
    }
  }
}

// Every side of every tile must be its colour's strip half, turned per the
// arrangement (tile_frame.h): reading stored-half texel (x, y) of side k back
// through the inverse turn must give one strip texel, the same for every tile
// and side that shows it. Corner squares (stored x < h/2 or ≥ w − h/2) are
// left to the joins, and the inner `overlap` rows to the interior's cut
// (tile_interior.h); everything else on the frame is checked.
void expectFramesAreStripHalves(const SynthesizedTileSet& set, int overlap) {
  const TileGeometry g{set.tileSize, set.edgeHeight};
  const int w = g.tileSize, n = g.half();
  std::vector<std::vector<TexelSource>> strips(static_cast<std::size_t>(set.colours),
                                               std::vector<TexelSource>(static_cast<std::size_t>(w) * g.edgeHeight, kNoSource));
  for (std::size_t id = 0; id < set.tiles.size(); ++id) {
    const TileSignature sig = tileSignature(set.set, static_cast<int>(id), set.colours);
    for (int side = 0; side < kTileSides; ++side) {
      const SideSignature s = sig.sides[static_cast<std::size_t>(side)];
      for (int y = 0; y < n - overlap; ++y)
        for (int x = n; x < w - n; ++x) {
          const auto [tx, ty] = rotatedCoordinates(side, w, w, x, y);
          ASSERT_TRUE(storedTexelOnSide(g, side, tx, ty).inside);
          const StripTexel st = storedHalfTexel(g, s.plus, x, y);
          const TexelSource source =
              turnSource(set.tiles[id].texels[static_cast<std::size_t>(ty) * w + tx], -(st.quarterTurns + side));
          TexelSource& strip = strips[static_cast<std::size_t>(s.colour)][static_cast<std::size_t>(st.t) * w + st.s];
          if (strip == kNoSource) strip = source;
          ASSERT_EQ(source, strip) << "tile " << id << " side " << side << " stored texel (" << x << ", " << y << ")";
        }
    }
  }
  // Both halves of every strip were seen (Planar16 shows '+' and '−' of each
  // colour too): the rows t of the fixed part of each half.
  for (const std::vector<TexelSource>& strip : strips)
    for (int t = overlap; t < g.edgeHeight - overlap; ++t)
      ASSERT_FALSE(strip[static_cast<std::size_t>(t) * w + w / 2] == kNoSource);
}

}  // namespace

TEST(TileSynthesis, OptionsAreValidated) {
  auto expectRejected = [](auto change) {
    TileSynthesisOptions o;
    change(o);
    EXPECT_THROW(o.validate(), Error);
  };
  EXPECT_NO_THROW(TileSynthesisOptions{}.validate());
  expectRejected([](TileSynthesisOptions& o) { o.edgeHeight = 15; });   // odd
  expectRejected([](TileSynthesisOptions& o) { o.edgeHeight = 64; });   // not < w
  expectRejected([](TileSynthesisOptions& o) { o.edgeHeight = 0; });
  expectRejected([](TileSynthesisOptions& o) { o.tileSize = 2; });
  expectRejected([](TileSynthesisOptions& o) { o.colours = 0; });
  expectRejected([](TileSynthesisOptions& o) { o.method = "wavelets"; });
  expectRejected([](TileSynthesisOptions& o) { o.searchRank = -1; });
  expectRejected([](TileSynthesisOptions& o) { o.maxTexelError = -1; });
  expectRejected([](TileSynthesisOptions& o) { o.patchTurns = 3; });
  expectRejected([](TileSynthesisOptions& o) { o.patchSize = 1; });
  // An exemplar smaller than the patch is refused before any work.
  const RotatedExemplars tiny(smoothExemplar(6, 1), kBands, kBands);
  EXPECT_THROW(synthesizeTiles(tiny, smallOptions(TileSet::Planar16)), Error);
}

TEST(TileSynthesis, Planar16HasValidSourcesFramesAndIsDeterministic) {
  const RotatedExemplars ex(smoothExemplar(24, 3), kBands, kBands);
  const TileSynthesisOptions o = smallOptions(TileSet::Planar16);
  const SynthesizedTileSet a = synthesizeTiles(ex, o);
  expectValidSources(a, 24, 24);
  ASSERT_EQ(o.resolvedFrameOverlap(), 1);  // automatic: h/2 − 1
  expectFramesAreStripHalves(a, 1);
  // Overlap 0 (the paper's fixed frame): the whole half is the strip's.
  TileSynthesisOptions fixed = o;
  fixed.frameOverlap = 0;
  expectFramesAreStripHalves(synthesizeTiles(ex, fixed), 0);
  EXPECT_EQ(a.method, "four-step");
  EXPECT_EQ(a.lightBands, kBands);
  const SynthesizedTileSet b = synthesizeTiles(ex, o);
  for (std::size_t t = 0; t < a.tiles.size(); ++t) {
    ASSERT_EQ(a.tiles[t].texels, b.tiles[t].texels) << "tile " << t;
    EXPECT_EQ(a.tiles[t].meanSeamError, b.tiles[t].meanSeamError);
  }
  // Planar sides: S and N carry strips unturned, E and W turned by 3 (half A
  // on side 3, half B turned 2 + 1): the strips come from the unturned exemplar.
  // The outermost row (fixed at any overlap) is checked.
  for (const SynthesizedTile& tile : a.tiles) {
    EXPECT_EQ(tile.texels[static_cast<std::size_t>(0) * 16 + 8].quarterTurns, 0);   // south, (8, 0)
    EXPECT_EQ(tile.texels[static_cast<std::size_t>(15) * 16 + 8].quarterTurns, 0);  // north
    EXPECT_EQ(tile.texels[static_cast<std::size_t>(8) * 16 + 0].quarterTurns, 3);   // west
    EXPECT_EQ(tile.texels[static_cast<std::size_t>(8) * 16 + 15].quarterTurns, 3);  // east
  }
  // A different seed gives a different set.
  TileSynthesisOptions other = o;
  other.seed = 2;
  EXPECT_NE(synthesizeTiles(ex, other).tiles[0].texels, a.tiles[0].texels);
}

// Interiors differ between tiles: with the avoid radius, each tile's first
// interior patch keeps away from those of earlier tiles, so the centre texels
// of the 16 tiles come from more different exemplar places; with it
// off, tiles whose frames share strips may copy the same block.
TEST(TileSynthesis, InteriorsDifferBetweenTiles) {
  const RotatedExemplars ex(smoothExemplar(24, 3), kBands, kBands);
  auto distinctCentres = [&](int radius) {
    TileSynthesisOptions o = smallOptions(TileSet::Planar16);
    // One cut per fill step: the random pick alone, where avoidance matters
    // most (with 2, the least-error cut wins: measured 9 centres either way).
    o.interiorCutCandidates = 1;
    o.interiorAvoidRadius = radius;
    const SynthesizedTileSet s = synthesizeTiles(ex, o);
    std::set<std::tuple<int, int, int>> centres;
    for (const SynthesizedTile& tile : s.tiles) {
      const TexelSource& c = tile.texels[static_cast<std::size_t>(8) * 16 + 8];
      centres.insert({c.x, c.y, c.quarterTurns});
    }
    return static_cast<int>(centres.size());
  };
  const int avoided = distinctCentres(-1), plain = distinctCentres(0);
  std::printf("distinct interior centres of 16 tiles: %d with avoidance, %d without\n", avoided, plain);
  EXPECT_GE(avoided, 10);  // measured 12 (6 without)
  EXPECT_GT(avoided, plain);
  TileSynthesisOptions bad = smallOptions(TileSet::Planar16);
  bad.interiorAvoidRadius = -2;
  EXPECT_THROW(bad.validate(), Error);
}

TEST(TileSynthesis, Surface96FramesFollowTheArrangementWithTurnedPatches) {
  const RotatedExemplars ex(smoothExemplar(24, 5), kBands, kBands);
  TileSynthesisOptions o = smallOptions(TileSet::Surface96);
  o.patchTurns = 2;  // turned patches too (4 works the same, at twice the search cost)
  const SynthesizedTileSet s = synthesizeTiles(ex, o);
  expectValidSources(s, 24, 24);
  expectFramesAreStripHalves(s, o.resolvedFrameOverlap());
  EXPECT_GT(s.times.total(), 0.0);
  // Planar16 ids are a prefix of Surface96: those tiles carry the same signature.
  EXPECT_EQ(tileSignature(TileSet::Surface96, 5), tileSignature(TileSet::Planar16, 5));
}

TEST(TileSynthesis, CornerSamplingLowersJoinCostsAndJoinsHonourConstraints) {
  const RotatedExemplars ex(smoothExemplar(24, 7), kBands, kBands);
  const TileGeometry g{16, 8};
  CornerSamplingOptions none{2, 1, 0, 9};
  CornerSamplingOptions searched{2, 24, 2, 9};
  const CornerSampling initial(ex, g, none), optimised(ex, g, searched);
  EXPECT_LT(optimised.totalCost(), initial.totalCost());
  const int n = g.half();
  for (int ec = 0; ec < 2; ++ec)
    for (int sc = 0; sc < 2; ++sc)
      for (bool ep : {false, true})
        for (bool sp : {false, true}) {
          const CornerJoin& j = optimised.join({ec, ep}, {sc, sp});
          ASSERT_EQ(j.takesStart.size(), static_cast<std::size_t>(n * n));
          for (int k = 1; k < n - 1; ++k) {
            EXPECT_EQ(j.takesStart[static_cast<std::size_t>(k)], 1);                  // row y = 0: start
            EXPECT_EQ(j.takesStart[static_cast<std::size_t>(k) * n], 0);              // column x = 0: end
            EXPECT_EQ(j.takesStart[static_cast<std::size_t>(k) * n + n - 1], 1);      // column x = h/2 − 1: start
            EXPECT_EQ(j.takesStart[static_cast<std::size_t>(n - 1) * n + k], 0);      // row y = h/2 − 1: end
          }
          EXPECT_GE(j.cost, 0.0);
        }
  // Partial strips hold exactly their corner samples.
  const EdgeStrip& strip = optimised.partialStrips()[1];
  EXPECT_EQ(strip.at(0, 0), (TexelSource{static_cast<std::uint16_t>(optimised.left(1).x),
                                         static_cast<std::uint16_t>(optimised.left(1).y), 0}));
  EXPECT_EQ(strip.at(8, 3), kNoSource);
}

TEST(TileSynthesis, DiamondBaselineKeepsEdgesAndIsDeterministic) {
  const RotatedExemplars ex(smoothExemplar(24, 11), kBands, kBands);
  TileSynthesisOptions o = smallOptions(TileSet::Surface96);
  o.method = "diamond";
  const SynthesizedTileSet a = synthesizeTiles(ex, o);
  expectValidSources(a, 24, 24);
  EXPECT_EQ(a.method, "diamond");
  const SynthesizedTileSet b = synthesizeTiles(ex, o);
  for (std::size_t t = 0; t < a.tiles.size(); ++t) ASSERT_EQ(a.tiles[t].texels, b.tiles[t].texels);
  // Tiles with the same signature on a side show the same diamond half there
  // (edge texels away from the corners), turned by the side difference.
  const int w = 16;
  for (std::size_t t = 0; t < a.tiles.size(); ++t) {
    const TileSignature sig = tileSignature(TileSet::Surface96, static_cast<int>(t));
    for (std::size_t u = 0; u < a.tiles.size(); ++u) {
      const TileSignature other = tileSignature(TileSet::Surface96, static_cast<int>(u));
      if (!(sig.sides[kSouth] == other.sides[kNorth])) continue;
      // South edge texel (8, 0) of t and north edge texel (7, 15) of u are the
      // same stored texel (8, 0); u's is turned by 2 more.
      const TexelSource s = a.tiles[t].texels[8];
      const TexelSource n = a.tiles[u].texels[static_cast<std::size_t>(w - 1) * w + 7];
      ASSERT_EQ(turnSource(s, 2), n) << t << " " << u;
    }
  }
}

// The interior's cut prices empty texels by the old content continued into
// them (graph_cut.h kExtendOld), else seams hug the empty region. One row,
// one coefficient: texel 0 fixed, 3 empty.
//   old  0    0    3    -        Kwatra: |A−B| = 9 0.2 2.5 0, the edge 2|3
//   new  9    0.2  0.5  1        costs 2.5 + 0 < 1|2 (0.2 + 2.5): keep 0..2,
// leaving the visible pair (3, 1). Extended, 2|3 costs 2.5 + |3 − 1| = 4.5,
// so the cut moves to 1|2 and the visible pair is (0, 0.5).
TEST(TileSynthesis, InteriorCutsPriceEmptyTexelsByTheOldContent) {
  const std::vector<float> oldValues = {0, 0, 3, 0}, newValues = {9, 0.2f, 0.5f, 1}, weights = {1};
  const std::vector<std::uint8_t> hasOld = {1, 1, 1, 0};
  const std::vector<SeamConstraint> constraints = {SeamConstraint::kKeepOld, SeamConstraint::kFree,
                                                   SeamConstraint::kFree, SeamConstraint::kFree};
  const SeamInput in{4, 1, 1, oldValues, hasOld, newValues, weights, constraints, {}};
  const SeamCut kwatra = cutSeam(in);
  EXPECT_EQ(kwatra.takesNew, (std::vector<std::uint8_t>{0, 0, 0, 1}));
  EXPECT_NEAR(kwatra.cost, 2.5, 1e-6);
  const SeamCut extended = cutSeam(in, EmptyTexelCost::kExtendOld);
  EXPECT_EQ(extended.takesNew, (std::vector<std::uint8_t>{0, 0, 1, 1}));
  EXPECT_NEAR(extended.cost, 2.7, 1e-6);
  // An empty texel on the cut carries the extended share |A(s) − B(t)|.
  const std::vector<float> o2 = {3, 0}, n2 = {3, 1};
  const std::vector<std::uint8_t> h2 = {1, 0};
  const std::vector<SeamConstraint> c2 = {SeamConstraint::kKeepOld, SeamConstraint::kFree};
  const SeamCut edge = cutSeam({2, 1, 1, o2, h2, n2, weights, c2, {}}, EmptyTexelCost::kExtendOld);
  EXPECT_NEAR(edge.cost, 2.0, 1e-6);
  EXPECT_NEAR(edge.seamError[1], 2.0f, 1e-6);
  EXPECT_EQ(cutSeam({2, 1, 1, o2, h2, n2, weights, c2, {}}).cost, 0.0);
}

// The interior's mask: fill inside the frame, replaceable on the inner
// `overlap` rows of the band, fixed outside; overlap must leave one fixed row.
TEST(TileSynthesis, InteriorRegionLeavesTheOuterRowsFixed) {
  const TileGeometry g{16, 8};
  TileFrame frame;
  frame.texels.assign(256, kNoSource);
  frame.onFrame.assign(256, 0);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) frame.onFrame[static_cast<std::size_t>(y * 16 + x)] = std::min({x, y, 15 - x, 15 - y}) < 4;
  const std::vector<std::uint8_t> r = interiorRegion(g, frame, 3);
  EXPECT_EQ(r[0], 0);              // corner, border row 0
  EXPECT_EQ(r[1 * 16 + 8], 2);     // south band, row 1
  EXPECT_EQ(r[3 * 16 + 3], 2);     // inner corner of the band
  EXPECT_EQ(r[8 * 16 + 0], 0);     // west, row 0
  EXPECT_EQ(r[8 * 16 + 8], 1);     // interior
  EXPECT_EQ(std::count(r.begin(), r.end(), std::uint8_t{1}), 64);
  EXPECT_EQ(std::count(r.begin(), r.end(), std::uint8_t{0}), 60);  // the outer ring
  EXPECT_THROW(interiorRegion(g, frame, 4), Error);
  EXPECT_THROW(interiorRegion(g, frame, -1), Error);
  const std::vector<std::uint8_t> paper = interiorRegion(g, frame, 0);
  EXPECT_EQ(std::count(paper.begin(), paper.end(), std::uint8_t{2}), 0);
}

// Acceptance measurement on a real SH-BTF, run by hand:
//   BTFTILE_SYNTH_SHBTF=x.shbtf test_synth --gtest_also_run_disabled_tests --gtest_filter='*SeamRatios*'
// Prints a table (set, method, edge ratio, seam ratio, seconds); asserts nothing about time.
TEST(TileSynthesis, DISABLED_SeamRatios) {
  const char* path = std::getenv("BTFTILE_SYNTH_SHBTF");
  ASSERT_NE(path, nullptr) << "set BTFTILE_SYNTH_SHBTF";
  const char* setName = std::getenv("BTFTILE_SYNTH_SET");
  const bool surface = setName && std::string(setName) == "surface96";
  const ShBtf shbtf = loadShBtf(path);
  const RotatedExemplars ex(Exemplar::fromShBtf(shbtf), shbtf.shape().lightBands, shbtf.shape().viewBands);
  std::printf("%-10s %-10s %10s %10s %10s %8s %8s %8s %8s\n", "set", "method", "edgeRatio", "seamRatio", "worstEdge",
              "corners", "edges", "interior", "total");
  // Optional overrides of the defaults, for parameter studies.
  auto intFromEnv = [](const char* name, int fallback) {
    const char* v = std::getenv(name);
    return v ? std::atoi(v) : fallback;
  };
  const char* only = std::getenv("BTFTILE_SYNTH_METHOD");
  for (const char* method : {"four-step", "diamond"}) {
    if (only && std::string(only) != method) continue;
    TileSynthesisOptions o;
    o.set = surface ? TileSet::Surface96 : TileSet::Planar16;
    o.method = method;
    o.quiet = true;
    o.patchSize = intFromEnv("BTFTILE_SYNTH_PATCH", o.patchSize);
    o.refinePatches = intFromEnv("BTFTILE_SYNTH_REFINE", o.refinePatches);
    o.refinePatchSize = intFromEnv("BTFTILE_SYNTH_REFINE_PATCH", o.refinePatchSize);
    o.interiorAvoidRadius = intFromEnv("BTFTILE_SYNTH_AVOID", o.interiorAvoidRadius);
    o.patchTurns = intFromEnv("BTFTILE_SYNTH_TURNS", o.patchTurns);
    o.searchRank = intFromEnv("BTFTILE_SYNTH_RANK", o.searchRank);
    o.frameOverlap = intFromEnv("BTFTILE_SYNTH_OVERLAP", o.frameOverlap);
    o.interiorCutCandidates = intFromEnv("BTFTILE_SYNTH_CUTS", o.interiorCutCandidates);
    o.edgeCutCandidates = intFromEnv("BTFTILE_SYNTH_EDGE_CUTS", o.edgeCutCandidates);
    if (intFromEnv("BTFTILE_SYNTH_KWATRA", 0)) o.emptyTexelCost = EmptyTexelCost::kZero;
    if (const char* t = std::getenv("BTFTILE_SYNTH_TOLERANCE")) o.tolerance = std::atof(t);
    if (const char* t = std::getenv("BTFTILE_SYNTH_TEXEL_ERROR")) o.maxTexelError = std::atof(t);
    const SynthesizedTileSet tiles = synthesizeTiles(ex, o);
    const SeamMetrics m = measureSeams(tiles, ex);
    std::printf("%-10s %-10s %10.3f %10.5f %10.3f %8.2f %8.2f %8.2f %8.2f\n", tileSetName(o.set), method,
                m.planar.edgeRatio, m.planar.seamRatio, m.planar.worstEdgeRatio, tiles.times.corners, tiles.times.edges,
                tiles.times.interiors, tiles.times.total());
    if (m.surface)
      std::printf("%-10s %-10s %10.3f %10.3f %10.3f   (cube)\n", "", method, m.surface->edgeRatio,
                  m.surface->seamRatio, m.surface->worstEdgeRatio);
  }
}

}  // namespace btf::engine
