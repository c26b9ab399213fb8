// Constrained tile synthesis (paper §3.3, Fig. 7; issue #7 acceptance): a
// feature pinned onto an edge strip appears verbatim in every tile with that
// colour on a side (half A on the '+' tiles, half B on the '−' ones), and in
// a random planar Wang tiling every pinned hole is complete and undistorted
// wherever its two tiles meet; the seam ratio stays within 10 % of the
// unconstrained set. Interior features are pinned verbatim in their tile.
// The holes preset at 80² is compressed with 2 × 2 bands (48 coefficients)
// and tiled with w = 40, h = 16 (Planar16, 2 colours) to keep this fast.
#include "engine/btf/directions.h"
#include "engine/btf/synthetic.h"
#include "engine/codec/compressor.h"
#include "engine/codec/fit_backend.h"
#include "engine/codec/shbtf.h"
#include "engine/synth/corner_sampling.h"
#include "engine/synth/seam_metrics.h"
#include "engine/synth/synthesis_constraints.h"
#include "engine/synth/tile_frame.h"
#include "engine/synth/tile_synthesis.h"
#include "engine/synth/tile_synthesis_session.h"
#include "engine/tiling/cell_layout.h"
#include "engine/tiling/wang_tiling.h"
#include "engine/util/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <set>
#include <tuple>
#include <unistd.h>

namespace btf::engine {

namespace {

constexpr int kSize = 80, kBands = 2;

const nlohmann::json& holesSpec() {
  static const nlohmann::json spec = completeSyntheticSpec({{"preset", "holes"}, {"size", kSize}, {"seed", 7}});
  return spec;
}

// The holes preset compressed once for this file.
const RotatedExemplars& holesExemplar() {
  static const std::unique_ptr<RotatedExemplars> exemplars = [] {
    const std::filesystem::path folder =
        std::filesystem::temp_directory_path() / ("btftile-constraints-" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder);
    const SyntheticSource source(SyntheticBtf::fromSpec(holesSpec()), DirectionSet::ubo2003(), DirectionSet::ubo2003());
    CompressOptions options;
    options.lightBands = options.viewBands = kBands;
    options.quiet = true;
    options.heldOutDirections = 0;
    options.evalTexels = 64;
    CpuFitBackend fit;
    compressBtf(source, folder / "holes.shbtf", options, fit);
    const ShBtf shbtf = loadShBtf(folder / "holes.shbtf");
    std::filesystem::remove_all(folder);
    return std::make_unique<RotatedExemplars>(Exemplar::fromShBtf(shbtf), kBands, kBands);
  }();
  return *exemplars;
}

// The holes as features: 4-connected components of the height map below
// −1 texel, bounding box at most maxSide on each axis, away from the border;
// in raster order of their first texel.
std::vector<FeatureMask> segmentHoles(int maxSide) {
  const SurfaceMaps maps = buildSurfaceMaps(holesSpec());
  const int n = maps.size;
  std::vector<int> label(static_cast<std::size_t>(n) * n, -1);
  std::vector<FeatureMask> holes;
  for (int y0 = 0; y0 < n; ++y0)
    for (int x0 = 0; x0 < n; ++x0) {
      const std::size_t i0 = static_cast<std::size_t>(y0) * n + x0;
      if (label[i0] >= 0 || maps.height[i0] >= -1.0f) continue;
      std::vector<std::array<int, 2>> texels;
      std::deque<std::array<int, 2>> queue{{x0, y0}};
      label[i0] = 1;
      while (!queue.empty()) {
        const auto [x, y] = queue.front();
        queue.pop_front();
        texels.push_back({x, y});
        for (const auto& [dx, dy] : {std::array{1, 0}, std::array{-1, 0}, std::array{0, 1}, std::array{0, -1}}) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= n || ny >= n) continue;
          const std::size_t ni = static_cast<std::size_t>(ny) * n + nx;
          if (label[ni] >= 0 || maps.height[ni] >= -1.0f) continue;
          label[ni] = 1;
          queue.push_back({nx, ny});
        }
      }
      int minX = n, minY = n, maxX = -1, maxY = -1;
      for (const auto& [x, y] : texels) {
        minX = std::min(minX, x), maxX = std::max(maxX, x);
        minY = std::min(minY, y), maxY = std::max(maxY, y);
      }
      if (minX == 0 || minY == 0 || maxX == n - 1 || maxY == n - 1) continue;
      FeatureMask f;
      f.name = "hole" + std::to_string(holes.size());
      f.x = minX, f.y = minY, f.width = maxX - minX + 1, f.height = maxY - minY + 1;
      if (f.width > maxSide || f.height > maxSide) continue;
      f.mask.assign(static_cast<std::size_t>(f.width) * f.height, 0);
      for (const auto& [x, y] : texels) f.mask[static_cast<std::size_t>(y - minY) * f.width + (x - minX)] = 1;
      holes.push_back(f);
    }
  return holes;
}

TileSynthesisOptions holesOptions() {
  TileSynthesisOptions o;
  o.set = TileSet::Planar16;
  o.colours = 2;
  o.tileSize = 40;
  o.edgeHeight = 16;
  o.patchSize = 32;
  o.searchRank = 8;
  o.cornerCandidates = 16;
  o.refinePatches = 2;
  o.interiorCutCandidates = 4;
  o.edgeCutCandidates = 4;
  o.seed = 3;
  o.quiet = true;
  return o;
}

// Tile texel showing strip texel (s, t) on tile side `side` of sign `plus`,
// or nothing when that half does not hold row t (tile_frame.h geometry).
std::optional<std::array<int, 2>> tileTexelOfStripTexel(const TileGeometry& g, int side, bool plus, int s, int t) {
  const int w = g.tileSize, n = g.half();
  if (plus != (t >= n)) return std::nullopt;
  const int sx = plus ? s : w - 1 - s, sy = plus ? t - n : n - 1 - t;
  return rotatedCoordinates(stripRotationQuarterTurns(side), w, w, sx, sy);
}

// The source the tile must show for feature texel (bx, by) on that side.
TexelSource expectedEdgeSource(const FeatureMask& f, int bx, int by, int side, bool plus) {
  const TexelSource pinned{static_cast<std::uint16_t>(f.x + bx), static_cast<std::uint16_t>(f.y + by), 0};
  return turnSource(pinned, storedHalfQuarterTurns(plus) + stripRotationQuarterTurns(side));
}

// Every tile with a constrained colour on a side shows its half of each
// edge feature verbatim; returns the number of texels checked.
long expectEdgeFeaturesPinned(const SynthesizedTileSet& set, const SynthesisConstraints& c) {
  const TileGeometry g{set.tileSize, set.edgeHeight};
  long checked = 0;
  for (std::size_t id = 0; id < set.tiles.size(); ++id) {
    const TileSignature sig = tileSignature(set.set, static_cast<int>(id), set.colours);
    for (int side = 0; side < kTileSides; ++side)
      for (const FeaturePlacement& p : c.placements) {
        const SideSignature s = sig.sides[static_cast<std::size_t>(side)];
        if (p.target != FeaturePlacement::Target::Edge || p.colour != s.colour) continue;
        const FeatureMask& f = c.features[static_cast<std::size_t>(p.feature)];
        for (int by = 0; by < f.height; ++by)
          for (int bx = 0; bx < f.width; ++bx) {
            if (!f.contains(bx, by)) continue;
            const auto texel = tileTexelOfStripTexel(g, side, s.plus, p.x + bx, p.y + by);
            if (!texel) continue;
            const TexelSource got = set.tiles[id].texels[static_cast<std::size_t>((*texel)[1]) * g.tileSize + (*texel)[0]];
            EXPECT_EQ(got, expectedEdgeSource(f, bx, by, side, s.plus)) << "tile " << id << " side " << side;
            ++checked;
          }
      }
  }
  return checked;
}

}  // namespace

TEST(ConstraintsPinning, ThreeHolesAcrossEdgesAreCompleteInAPlanarTiling) {
  const RotatedExemplars& ex = holesExemplar();
  const TileSynthesisOptions o = holesOptions();
  const TileGeometry g{o.tileSize, o.edgeHeight};
  const int w = g.tileSize, n = g.half();
  std::vector<FeatureMask> holes = segmentHoles(11);
  ASSERT_GE(holes.size(), 3u);
  holes.resize(3);
  SynthesisConstraints c;
  c.features = holes;
  // Two holes side by side on colour 0, one on colour 1; each box straddles t = h/2.
  c.placements.push_back({0, FeaturePlacement::Target::Edge, 0, 0, n, n - holes[0].height / 2});
  c.placements.push_back({1, FeaturePlacement::Target::Edge, 0, 0, w - n - holes[1].width, n - holes[1].height / 2 - 1});
  c.placements.push_back({2, FeaturePlacement::Target::Edge, 1, 0, n + 3, n - (holes[2].height + 1) / 2});
  ASSERT_NO_THROW(c.validate(o, kSize, kSize));

  const SynthesizedTileSet plain = synthesizeTiles(ex, o);
  const SynthesizedTileSet pinned = synthesizeTiles(ex, o, c);
  EXPECT_GT(expectEdgeFeaturesPinned(pinned, c), 0);

  // A random planar tiling: on every interior lattice edge of a constrained
  // colour, both tiles show their half, and the plane positions of the mask
  // texels are a rigid (turned) copy of the feature box.
  const int cells = 8;
  const CellLayout layout = gridLayout(cells, cells);
  const WangTiling tiling = assignWangTiles(layout, {TileSet::Planar16, o.colours, 11});
  std::array<std::vector<std::array<int, 2>>, 4> cellOfTile;  // per rotation: tile texel → cell texel
  for (int r = 0; r < 4; ++r) {
    cellOfTile[static_cast<std::size_t>(r)].resize(static_cast<std::size_t>(w) * w);
    for (int cy = 0; cy < w; ++cy)
      for (int cx = 0; cx < w; ++cx) {
        const auto [tx, ty] = tileTexelOfCellTexel(w, r, cx, cy);
        cellOfTile[static_cast<std::size_t>(r)][static_cast<std::size_t>(ty) * w + tx] = {cx, cy};
      }
  }
  int holesSeen = 0;
  for (const LatticeEdge& edge : layout.edges) {
    if (edge.isBoundary()) continue;
    for (const FeaturePlacement& p : c.placements) {
      const SideSignature first = tiling.sideSignature(edge.first);
      if (first.colour != p.colour) continue;
      const FeatureMask& f = c.features[static_cast<std::size_t>(p.feature)];
      std::vector<std::array<int, 2>> plane(f.mask.size(), {-1, -1});
      for (const CellSideRef& ref : {edge.first, edge.second}) {
        const CellTile& placed = tiling.cellTiles[static_cast<std::size_t>(ref.cell)];
        const int side = wrapQuarterTurns(ref.side - placed.rotation);
        const SideSignature s = tileSignature(TileSet::Planar16, placed.tileId, o.colours).sides[static_cast<std::size_t>(side)];
        ASSERT_EQ(s.colour, p.colour);
        for (int by = 0; by < f.height; ++by)
          for (int bx = 0; bx < f.width; ++bx) {
            if (!f.contains(bx, by)) continue;
            const auto texel = tileTexelOfStripTexel(g, side, s.plus, p.x + bx, p.y + by);
            if (!texel) continue;
            const std::size_t ti = static_cast<std::size_t>((*texel)[1]) * w + (*texel)[0];
            const TexelSource got = pinned.tiles[static_cast<std::size_t>(placed.tileId)].texels[ti];
            ASSERT_EQ(got, expectedEdgeSource(f, bx, by, side, s.plus)) << "cell " << ref.cell;
            // All coefficients equal the (turned) exemplar texel's.
            const float* value = sourceValue(ex, got);
            const float* expected = sourceValue(ex, expectedEdgeSource(f, bx, by, side, s.plus));
            ASSERT_TRUE(std::equal(value, value + ex.original().dims(), expected));
            const auto [cx, cy] = cellOfTile[static_cast<std::size_t>(placed.rotation)][ti];
            plane[static_cast<std::size_t>(by) * f.width + bx] = {(ref.cell % cells) * w + cx, (ref.cell / cells) * w + cy};
          }
      }
      // Complete: every mask texel landed in the plane; rigid: box steps map
      // to the same two perpendicular unit steps everywhere.
      std::optional<std::array<int, 2>> du, dv;
      std::set<std::array<int, 2>> distinct;
      for (int by = 0; by < f.height; ++by)
        for (int bx = 0; bx < f.width; ++bx) {
          if (!f.contains(bx, by)) continue;
          const auto P = plane[static_cast<std::size_t>(by) * f.width + bx];
          ASSERT_GE(P[0], 0) << "feature " << p.feature << " texel (" << bx << ", " << by << ") missing";
          distinct.insert(P);
          if (f.contains(bx + 1, by)) {
            const auto Q = plane[static_cast<std::size_t>(by) * f.width + bx + 1];
            const std::array<int, 2> d{Q[0] - P[0], Q[1] - P[1]};
            if (!du) du = d;
            ASSERT_EQ(d, *du);
          }
          if (f.contains(bx, by + 1)) {
            const auto Q = plane[static_cast<std::size_t>(by + 1) * f.width + bx];
            const std::array<int, 2> d{Q[0] - P[0], Q[1] - P[1]};
            if (!dv) dv = d;
            ASSERT_EQ(d, *dv);
          }
        }
      ASSERT_TRUE(du && dv);
      EXPECT_EQ(std::abs((*du)[0]) + std::abs((*du)[1]), 1);
      EXPECT_EQ((*du)[0] * (*dv)[0] + (*du)[1] * (*dv)[1], 0);
      EXPECT_EQ(distinct.size(), static_cast<std::size_t>(std::count(f.mask.begin(), f.mask.end(), 1)));
      ++holesSeen;
    }
  }
  EXPECT_GT(holesSeen, 3 * cells);

  const SeamMetrics plainSeams = measureSeams(plain, ex, 32, 5);
  const SeamMetrics pinnedSeams = measureSeams(pinned, ex, 32, 5);
  std::printf("holes %d² w %d h %d: seam ratio %.4f unconstrained, %.4f with 3 pinned holes (%d hole crossings "
              "checked); edge ratio %.4f / %.4f; synthesis %.2f s / %.2f s\n",
              kSize, w, g.edgeHeight, plainSeams.planar.seamRatio, pinnedSeams.planar.seamRatio, holesSeen,
              plainSeams.planar.edgeRatio, pinnedSeams.planar.edgeRatio, plain.times.total(), pinned.times.total());
  EXPECT_LE(pinnedSeams.planar.seamRatio, 1.10 * plainSeams.planar.seamRatio);
}

// Measurement for the report (run with --gtest_also_run_disabled_tests): one
// drag of a hole along an edge of a 3-colour Planar16 set (81 tiles) and one
// drag inside a tile, with the count of re-synthesized strips and tiles and
// the seconds of each update.
TEST(ConstraintsPinning, DISABLED_ResynthesisAfterOneDrag) {
  TileSynthesisOptions o = holesOptions();
  o.colours = 3;
  const int n = o.edgeHeight / 2;
  std::vector<FeatureMask> holes = segmentHoles(11);
  ASSERT_GE(holes.size(), 2u);
  SynthesisConstraints c;
  c.features = {holes[0], holes[1]};
  c.placements.push_back({0, FeaturePlacement::Target::Edge, 2, 0, n, n - holes[0].height / 2});
  c.placements.push_back({1, FeaturePlacement::Target::Interior, 0, 40, n + 2, n + 2});
  TileSynthesisSession session(holesExemplar(), o);
  const ResynthesisReport all = session.update(c);
  std::printf("first update: %zu strips, %zu tiles, %.2f s\n", all.strips.size(), all.tiles.size(), all.seconds);
  c.placements[0].x += 5;
  const ResynthesisReport edge = session.update(c);
  std::printf("edge hole dragged: %zu strips, %zu tiles, %.2f s\n", edge.strips.size(), edge.tiles.size(),
              edge.seconds);
  c.placements[1].x += 3;
  const ResynthesisReport inside = session.update(c);
  std::printf("interior hole dragged: %zu strips, %zu tiles, %.2f s\n", inside.strips.size(), inside.tiles.size(),
              inside.seconds);
  EXPECT_EQ(edge.strips, (std::vector<int>{2}));
  EXPECT_EQ(inside.tiles, (std::vector<int>{40}));
}

// Measurement for the report: the constrained path's per-tile diversity rule
// alone (corner constraints equal to the automatic samples, so the strips are
// the unconstrained ones) against the unconstrained rule, by seam ratio and
// by how many distinct sources the tiles' centre texels have.
TEST(ConstraintsPinning, DISABLED_DiversityRuleSeams) {
  const RotatedExemplars& ex = holesExemplar();
  const TileSynthesisOptions o = holesOptions();
  const CornerSampling corners(ex, {o.tileSize, o.edgeHeight}, cornerSamplingOptions(o));
  SynthesisConstraints c;
  for (int colour = 0; colour < o.colours; ++colour) c.corners.push_back({colour, corners.left(colour), corners.right(colour)});
  const SynthesizedTileSet plain = synthesizeTiles(ex, o), local = synthesizeTiles(ex, o, c);
  auto centres = [&](const SynthesizedTileSet& set) {
    std::set<std::tuple<int, int, int>> distinct;
    for (const SynthesizedTile& t : set.tiles) {
      const TexelSource s = t.texels[static_cast<std::size_t>(o.tileSize / 2) * o.tileSize + o.tileSize / 2];
      distinct.insert({s.x, s.y, s.quarterTurns});
    }
    return distinct.size();
  };
  const SeamMetrics a = measureSeams(plain, ex, 32, 5), b = measureSeams(local, ex, 32, 5);
  std::printf("diversity rule: seam ratio %.4f (earlier tiles) vs %.4f (seeded, per tile); edge ratio %.4f vs %.4f; "
              "distinct centre sources %zu vs %zu of %zu tiles\n",
              a.planar.seamRatio, b.planar.seamRatio, a.planar.edgeRatio, b.planar.edgeRatio, centres(plain),
              centres(local), plain.tiles.size());
}

}  // namespace btf::engine
