// Seam metrics on exact cases: a texture whose every adjacent pair differs by
// the same amount, cut into tiles at multiples of its period, tiles without a
// single seam (both ratios 1); tiles that alternate between two copies of it
// with a constant offset have seams far above the exemplar's own contrast.
#include "engine/synth/btfel_table.h"
#include "engine/synth/seam_metrics.h"
#include "engine/codec/shbtf.h"
#include "engine/synth/tile_frame.h"
#include "engine/synth/tile_synthesis.h"
#include "engine/util/error.h"
#include "synth_test_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

namespace btf::engine {
namespace {

constexpr int kLightBands = 2, kViewBands = 1;
constexpr int kDims = 3 * kLightBands * kLightBands * kViewBands * kViewBands;  // 12
constexpr int kPeriod = 8;
constexpr double kTwoPi = 6.283185307179586;

// Layers 0 and 4 (DC of red and green) walk a circle in x, layers 2 and 6
// (the m = 0 light coefficient: unchanged by z-turns) a circle in y, both with
// period kPeriod: every horizontal and vertical neighbour pair, the wrap
// included, is at distance 2 − 2 cos(2π/kPeriod). The right half of a
// 2·width-wide exemplar adds `offset` to layer 0.
//
//      x:   0   1   2 ... 7 | 0   1 ...        (period 8 in x and y)
//          [ base copy      | base + offset ]
Exemplar circleExemplar(int width, int height, float offset) {
  std::vector<float> data(static_cast<std::size_t>(width) * height * kDims, 0.0f);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      float* t = data.data() + (static_cast<std::size_t>(y) * width + x) * kDims;
      const double ax = kTwoPi * x / kPeriod, ay = kTwoPi * y / kPeriod;
      t[0] = static_cast<float>(std::cos(ax)) + (x >= width / 2 ? offset : 0.0f);
      t[4] = static_cast<float>(std::sin(ax));
      t[2] = static_cast<float>(std::cos(ay));
      t[6] = static_cast<float>(std::sin(ay));
    }
  return Exemplar::fromData(width, height, kDims, std::move(data));
}

const double kPairDistance = 2 - 2 * std::cos(kTwoPi / kPeriod);

TEST(SeamMetrics, PeriodicCropsHaveNoSeams) {
  const RotatedExemplars exemplars(circleExemplar(64, 48, 0), kLightBands, kViewBands);
  const SynthesizedTileSet tiles = cropTileSet(exemplars, TileSet::Planar16, 2, 16, 4, 5, kPeriod);
  const SeamMetrics m = measureSeams(tiles, exemplars);
  EXPECT_NEAR(m.exemplarMean, kPairDistance, 1e-5);
  EXPECT_NEAR(m.exemplarP99, kPairDistance, 1e-5);
  EXPECT_EQ(m.planar.cells, 64 * 64);
  EXPECT_EQ(m.planar.edgePairs, 2LL * 64 * 63 * 16);
  EXPECT_EQ(m.planar.allPairs, 2LL * (64 * 16) * (64 * 16 - 1));  // every pair of the 1024² image
  // Float rounding of the coefficients only: 1e-4 relative.
  EXPECT_NEAR(m.planar.edgeRatio, 1.0, 1e-4);
  EXPECT_NEAR(m.planar.seamRatio, 1.0, 1e-4);
  EXPECT_NEAR(m.planar.worstEdgeRatio, 1.0, 1e-4);
  EXPECT_FALSE(m.surface.has_value());  // a 16-tile set cannot cover a cube
}

TEST(SeamMetrics, ConstantOffsetAtTileEdgesIsALargeRatio) {
  const float offset = 10;
  const RotatedExemplars exemplars(circleExemplar(64, 32, offset), kLightBands, kViewBands);
  SynthesizedTileSet tiles = cropTileSet(exemplars, TileSet::Planar16, 2, 16, 4, 3, kPeriod);
  // Even tiles from the base copy (x < 32), odd tiles from the offset copy.
  for (std::size_t t = 0; t < tiles.tiles.size(); ++t)
    for (TexelSource& s : tiles.tiles[t].texels) s.x = static_cast<std::uint16_t>(s.x % 16 + (t % 2 ? 32 : 0));
  const SeamMetrics m = measureSeams(tiles, exemplars, 32, 9);
  // Inside a tile nothing changed: interior pairs are exemplar pairs.
  EXPECT_NEAR(m.planar.interiorMean, kPairDistance, 1e-4);
  // Roughly half the edges join an even and an odd tile: jump² = 100 ≫ 0.59.
  EXPECT_GT(m.planar.edgeRatio, 10);
  EXPECT_GT(m.planar.worstEdgeRatio, 50);
  // 1/16 of all pairs straddle an edge, ~half of those jump: above 1%.
  EXPECT_GT(m.planar.seamRatio, 10);
}

TEST(SeamMetrics, SurfaceTilingOfA96SetCountsEveryCubeEdge) {
  // Zero-mean noise, so a sign flip of an SH turn does not change expectations.
  std::vector<float> data = noiseExemplar(24, 24, kDims, 4).data();
  for (float& v : data) v -= 0.5f;
  const RotatedExemplars exemplars(Exemplar::fromData(24, 24, kDims, std::move(data)), kLightBands, kViewBands);
  SynthesizedTileSet tiles = cropTileSet(exemplars, TileSet::Surface96, 2, 8, 2, 7);
  for (std::size_t t = 0; t < tiles.tiles.size(); ++t)
    for (TexelSource& s : tiles.tiles[t].texels) s.quarterTurns = static_cast<std::uint8_t>(t % 4);
  const SeamMetrics m = measureSeams(tiles, exemplars, 8, 2);
  ASSERT_TRUE(m.surface.has_value());
  const int cells = 6 * kSeamCubeCells * kSeamCubeCells;
  EXPECT_EQ(m.surface->cells, cells);
  EXPECT_EQ(m.surface->edgePairs, 2LL * cells * 8);  // closed: 2 edges per cell, 8 pairs each
  EXPECT_EQ(m.surface->allPairs, m.surface->edgePairs + cells * 2LL * 8 * 7);
  // Independent noise: across an edge, two unrelated texels, like any
  // exemplar pair in expectation (12 dims of U[−½,½): E = 12 · 2/12 = 2).
  EXPECT_NEAR(m.exemplarMean, 2.0, 0.2);
  EXPECT_NEAR(m.surface->edgeRatio, 1.0, 0.15);
  EXPECT_NEAR(m.planar.edgeRatio, 1.0, 0.15);
  // Deterministic.
  const SeamMetrics again = measureSeams(tiles, exemplars, 8, 2);
  EXPECT_EQ(again.toJson().dump(), m.toJson().dump());
}

// Every tile side carries its colour's "strip" exactly as the canonical
// arrangement places it: the k-th texel (counter-clockwise) of a '+' side of
// colour c is exemplar texel (k, c) turned by the side index, of a '−' side
// texel (w − 1 − k, c) turned by side + 2 (half B). Across every valid edge,
// on the plane and across the cube's turned frames, the two texels of a pair
// are then the same BTF texel seen in one frame: distance exactly 0. Corners
// (on two sides at once) and interiors take exemplar column 0, which holds one
// turn-invariant value (DC only), as does column w − 1.
TEST(SeamMetrics, StripsPlacedByTheArrangementMatchExactlyOnPlaneAndCube) {
  constexpr int w = 8;
  std::vector<float> data = noiseExemplar(w, w, kDims, 6).data();
  for (int y = 0; y < w; ++y)
    for (int x : {0, w - 1})
      for (int d = 0; d < kDims; ++d)
        data[static_cast<std::size_t>((y * w + x) * kDims + d)] = (d % 4 == 0 ? 0.25f * static_cast<float>(d) : 0.0f);
  const RotatedExemplars exemplars(Exemplar::fromData(w, w, kDims, std::move(data)), kLightBands, kViewBands);
  SynthesizedTileSet tiles = cropTileSet(exemplars, TileSet::Surface96, 2, w, 2, 1);
  for (int id = 0; id < 96; ++id) {
    auto& texels = tiles.tiles[static_cast<std::size_t>(id)].texels;
    for (TexelSource& s : texels) s = {0, 0, 0};  // corners and interior
    const TileSignature signature = tileSignature(TileSet::Surface96, id);
    for (int side = 0; side < 4; ++side) {
      const SideSignature sig = signature.sides[static_cast<std::size_t>(side)];
      for (int k = 1; k + 1 < w; ++k) {
        const auto [x, y] = sideTexel(w, side, k);
        texels[static_cast<std::size_t>(y * w + x)] = {static_cast<std::uint16_t>(sig.plus ? k : w - 1 - k),
                                                       static_cast<std::uint16_t>(sig.colour),
                                                       static_cast<std::uint8_t>((side + (sig.plus ? 0 : 2)) % 4)};
      }
    }
  }
  const SeamMetrics m = measureSeams(tiles, exemplars, 16, 3);
  ASSERT_TRUE(m.surface.has_value());
  EXPECT_EQ(m.planar.edgeMean, 0.0);
  EXPECT_EQ(m.surface->edgeMean, 0.0);
  EXPECT_EQ(m.surface->worstEdgeMean, 0.0);
  // Control: the same tiles with no side turned do not match.
  for (auto& tile : tiles.tiles)
    for (TexelSource& s : tile.texels) s.quarterTurns = 0;
  EXPECT_GT(measureSeams(tiles, exemplars, 16, 3).surface->edgeMean, 0.1);
}

TEST(SeamMetrics, SideTexelsWalkCounterClockwiseAndTilesTurn) {
  EXPECT_EQ(sideTexel(4, kSouth, 0), (std::array<int, 2>{0, 0}));
  EXPECT_EQ(sideTexel(4, kEast, 0), (std::array<int, 2>{3, 0}));
  EXPECT_EQ(sideTexel(4, kNorth, 0), (std::array<int, 2>{3, 3}));
  EXPECT_EQ(sideTexel(4, kWest, 0), (std::array<int, 2>{0, 3}));
  // Rotation 1: tile side 0 (south) lies on cell side 1 (east), so the cell's
  // east column shows the tile's bottom row.
  for (int k = 0; k < 4; ++k) {
    const auto [cx, cy] = sideTexel(4, kEast, k);
    EXPECT_EQ(tileTexelOfCellTexel(4, 1, cx, cy), sideTexel(4, kSouth, k));
  }
}

TEST(SeamMetrics, RejectsInconsistentSets) {
  const RotatedExemplars exemplars(noiseExemplar(16, 16, kDims, 1), kLightBands, kViewBands);
  SynthesizedTileSet tiles = cropTileSet(exemplars, TileSet::Planar16, 2, 8, 2, 1);
  EXPECT_THROW(measureSeams(tiles, exemplars, 1), btf::Error);
  SynthesizedTileSet missing = tiles;
  missing.tiles.pop_back();
  EXPECT_THROW(measureSeams(missing, exemplars), btf::Error);
  SynthesizedTileSet outside = tiles;
  outside.tiles[3].texels[5].x = 16;
  EXPECT_THROW(measureSeams(outside, exemplars), btf::Error);
  EXPECT_THROW(cropTileSet(exemplars, TileSet::Planar16, 2, 17, 2, 1), btf::Error);
}


// ---- Diagnosis of what sets the seam ratio, run by hand ----
//   BTFTILE_SYNTH_SHBTF=x.shbtf test_synth --gtest_also_run_disabled_tests --gtest_filter='*SeamDiagnosis*'
// Classifies every adjacent texel pair of the planar 64×64 tiling (the one
// measureSeams uses) by where it lies in its tile and whether its two sources
// are exemplar neighbours ("natural": the pair IS an exemplar pair) or not (a
// cut seam), and prints the share of each class among the pairs above the
// exemplar's p99 and above the tiling's p99.
enum PairClass { kEdgeClass, kCornerClass, kBandClass, kFrameInteriorClass, kInteriorClass, kClassCount };
constexpr const char* kClassNames[kClassCount] = {"tile edge", "corner square", "frame band", "frame|interior",
                                                  "interior"};

struct DiagnosedPair {
  double distance = 0;
  std::int64_t count = 0;
  PairClass cls = kInteriorClass;
  bool natural = false;
};

// Whether source b sits one step (dx, dy) from source a in the same turned exemplar.
bool naturalPair(TexelSource a, TexelSource b, int dx, int dy, int ew, int eh) {
  if (a.quarterTurns != b.quarterTurns) return false;
  const auto pa = rotatedCoordinates(a.quarterTurns, ew, eh, a.x, a.y);
  const auto pb = rotatedCoordinates(b.quarterTurns, ew, eh, b.x, b.y);
  return pb[0] - pa[0] == dx && pb[1] - pa[1] == dy;
}

void diagnose(const SynthesizedTileSet& tiles, const RotatedExemplars& ex, const char* label) {
  const int w = tiles.tileSize, grid = 64;
  const TileGeometry g{w, tiles.edgeHeight};
  const Exemplar& e = ex.original();
  const int ew = e.width(), eh = e.height();
  const CellLayout layout = gridLayout(grid, grid);
  const WangTiling tiling = assignWangTiles(layout, {TileSet::Planar16, tiles.colours, 1});
  std::map<int, std::int64_t> tileCounts;
  std::map<std::array<int, 3>, std::int64_t> edgeCounts;  // tile a, tile b, 0 = b east of a, 1 = b north
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i) {
      const CellTile& c = tiling.cellTiles[static_cast<std::size_t>(j * grid + i)];
      ASSERT_EQ(c.rotation, 0);
      ++tileCounts[c.tileId];
      if (i + 1 < grid) ++edgeCounts[{c.tileId, tiling.cellTiles[static_cast<std::size_t>(j * grid + i + 1)].tileId, 0}];
      if (j + 1 < grid) ++edgeCounts[{c.tileId, tiling.cellTiles[static_cast<std::size_t>((j + 1) * grid + i)].tileId, 1}];
    }
  auto src = [&](int tile, int x, int y) { return tiles.tiles[static_cast<std::size_t>(tile)].texels[static_cast<std::size_t>(y * w + x)]; };
  auto sidesOf = [&](int x, int y) {
    int k = 0;
    for (int side = 0; side < kTileSides; ++side) k += storedTexelOnSide(g, side, x, y).inside ? 1 : 0;
    return k;
  };
  std::vector<DiagnosedPair> pairs;
  auto add = [&](TexelSource a, TexelSource b, int dx, int dy, std::int64_t count, PairClass cls) {
    pairs.push_back({e.distance(sourceValue(ex, a), sourceValue(ex, b)), count, cls, naturalPair(a, b, dx, dy, ew, eh)});
  };
  for (const auto& [tile, count] : tileCounts)
    for (int y = 0; y < w; ++y)
      for (int x = 0; x < w; ++x)
        for (const auto [dx, dy] : {std::array<int, 2>{1, 0}, std::array<int, 2>{0, 1}}) {
          if (x + dx >= w || y + dy >= w) continue;
          const int sa = sidesOf(x, y), sb = sidesOf(x + dx, y + dy);
          const PairClass cls = sa > 0 && sb > 0 ? (sa > 1 || sb > 1 ? kCornerClass : kBandClass)
                                : sa > 0 || sb > 0 ? kFrameInteriorClass : kInteriorClass;
          add(src(tile, x, y), src(tile, x + dx, y + dy), dx, dy, count, cls);
        }
  for (const auto& [key, count] : edgeCounts)
    for (int k = 0; k < w; ++k) {
      if (key[2] == 0) add(src(key[0], w - 1, k), src(key[1], 0, k), 1, 0, count, kEdgeClass);
      else add(src(key[0], k, w - 1), src(key[1], k, 0), 0, 1, count, kEdgeClass);
    }
  std::sort(pairs.begin(), pairs.end(), [](const DiagnosedPair& a, const DiagnosedPair& b) { return a.distance < b.distance; });
  std::int64_t total = 0;
  for (const auto& p : pairs) total += p.count;
  double p99 = 0;
  std::int64_t seen = 0;
  for (const auto& p : pairs) {
    seen += p.count;
    if (seen >= static_cast<std::int64_t>(std::ceil(0.99 * static_cast<double>(total)))) {
      p99 = p.distance;
      break;
    }
  }
  const ExemplarPairStatistics exStats = exemplarPairStatistics(e);
  // p99 of the natural pairs alone: what the tiles' content would score without any seam.
  // (The tiling is measured on the same dequantized coefficients as the
  // exemplar: tiles reference exemplar texels, seam_metrics.cpp.)
  std::int64_t naturalTotal = 0;
  for (const auto& p : pairs)
    if (p.natural) naturalTotal += p.count;
  double naturalP99 = 0;
  seen = 0;
  for (const auto& p : pairs)
    if (p.natural && (seen += p.count) >= static_cast<std::int64_t>(std::ceil(0.99 * static_cast<double>(naturalTotal)))) {
      naturalP99 = p.distance;
      break;
    }
  std::printf("%s: exemplar p99 %.4g mean %.4g | tiling p99 %.4g (ratio %.3f) | natural-only p99 ratio %.3f | natural share %.3f\n",
              label, exStats.p99, exStats.mean, p99, p99 / exStats.p99, naturalP99 / exStats.p99,
              static_cast<double>(naturalTotal) / static_cast<double>(total));
  for (const double threshold : {exStats.p99, p99, 2 * exStats.p99}) {
    std::array<std::array<std::int64_t, 2>, kClassCount> above{};
    std::array<std::array<std::int64_t, 2>, kClassCount> all{};
    std::int64_t aboveTotal = 0;
    for (const auto& p : pairs) {
      all[p.cls][p.natural] += p.count;
      if (p.distance <= threshold) continue;
      above[p.cls][p.natural] += p.count;
      aboveTotal += p.count;
    }
    std::printf("  above %.4g (%.2f%% of pairs):\n", threshold, 100.0 * static_cast<double>(aboveTotal) / static_cast<double>(total));
    for (int c = 0; c < kClassCount; ++c)
      std::printf("    %-15s seam %6.2f%% natural %6.2f%%  | class share of pairs %6.2f%%, seam frac %.3f, P(above|seam) %.4f P(above|nat) %.4f\n",
                  kClassNames[c], 100.0 * static_cast<double>(above[c][0]) / static_cast<double>(std::max<std::int64_t>(1, aboveTotal)),
                  100.0 * static_cast<double>(above[c][1]) / static_cast<double>(std::max<std::int64_t>(1, aboveTotal)),
                  100.0 * static_cast<double>(all[c][0] + all[c][1]) / static_cast<double>(total),
                  static_cast<double>(all[c][0]) / static_cast<double>(std::max<std::int64_t>(1, all[c][0] + all[c][1])),
                  static_cast<double>(above[c][0]) / static_cast<double>(std::max<std::int64_t>(1, all[c][0])),
                  static_cast<double>(above[c][1]) / static_cast<double>(std::max<std::int64_t>(1, all[c][1])));
  }
}

TEST(SeamMetrics, DISABLED_SeamDiagnosis) {
  const char* path = std::getenv("BTFTILE_SYNTH_SHBTF");
  ASSERT_NE(path, nullptr) << "set BTFTILE_SYNTH_SHBTF";
  const ShBtf shbtf = loadShBtf(path);
  const RotatedExemplars ex(Exemplar::fromShBtf(shbtf), shbtf.shape().lightBands, shbtf.shape().viewBands);
  const char* only = std::getenv("BTFTILE_SYNTH_METHOD");
  for (const char* method : {"four-step", "diamond"}) {
    if (only && std::string(only) != method) continue;
    TileSynthesisOptions o;
    o.set = TileSet::Planar16;
    o.method = method;
    o.quiet = true;
    const SynthesizedTileSet tiles = synthesizeTiles(ex, o);
    const SeamMetrics m = measureSeams(tiles, ex);
    std::printf("%s: measureSeams edge %.3f seam %.3f (%.1f s)\n", method, m.planar.edgeRatio, m.planar.seamRatio,
                tiles.times.total());
    diagnose(tiles, ex, method);
  }
}

}  // namespace
}  // namespace btf::engine
