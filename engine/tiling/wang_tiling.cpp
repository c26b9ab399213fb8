// Wang tile assignment on quad layouts: seeded edge colours, Eulerian (or
// planar) edge signs, canonical tile per cell. Cohen et al. 2003; Fu & Leung
// 2005 §3–4 for the Eulerian orientation on surfaces. The construction is
// explained in the header.
#include "engine/tiling/wang_tiling.h"

#include "engine/util/error.h"

#include <cstddef>
#include <deque>
#include <utility>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

// SplitMix64 finalizer: a well-mixed, platform-independent hash, so colours
// depend only on (seed, edge id), never on a standard library's distributions.
std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Independent streams for colours and trail directions.
constexpr std::uint64_t kColourStream = 0x636f6c6f7572ULL;
constexpr std::uint64_t kTrailStream = 0x747261696c73ULL;
constexpr std::uint64_t kShuffleStream = 0x73687566666cULL;

std::uint64_t streamValue(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return splitMix64(splitMix64(seed ^ stream) + index);
}

// For each lattice edge, which of its two ends (0 = edges[e].first,
// 1 = edges[e].second or the virtual vertex) is '+', by the Eulerian
// orientation of the header.
std::vector<int> eulerianPlusEnds(const CellLayout& layout, std::uint64_t seed) {
  const int cells = layout.cellCount();
  const int virtualVertex = cells;
  struct Incidence {
    int edge;
    int end;  // this vertex is end `end` of the dual edge
  };
  std::vector<std::vector<Incidence>> incident(idx(cells + 1));
  auto endVertex = [&](int e, int end) {
    const LatticeEdge& edge = layout.edges[idx(e)];
    if (end == 0) return edge.first.cell;
    return edge.isBoundary() ? virtualVertex : edge.second.cell;
  };
  for (int e = 0; e < layout.edgeCount(); ++e) {
    incident[idx(endVertex(e, 0))].push_back({e, 0});
    incident[idx(endVertex(e, 1))].push_back({e, 1});
  }
  for (int c = 0; c < cells; ++c) BTF_CHECK(incident[idx(c)].size() == kTileSides);
  // The walk leaves a vertex through its first unused incidence. In side
  // order that makes the same sign patterns win everywhere (a grid gets
  // almost only two of the six), so the order is shuffled per vertex with
  // the seed (Fisher–Yates on the hash stream): any order keeps the balance.
  for (int v = 0; v <= cells; ++v) {
    auto& list = incident[idx(v)];
    for (std::size_t k = list.size(); k > 1; --k) {
      const std::uint64_t draw = streamValue(seed, kShuffleStream, (static_cast<std::uint64_t>(v) << 32) + k);
      std::swap(list[k - 1], list[static_cast<std::size_t>(draw % k)]);
    }
  }
  BTF_CHECK(incident[idx(virtualVertex)].size() % 2 == 0);

  std::vector<int> plusEnd(idx(layout.edgeCount()), -1);
  std::vector<std::size_t> next(idx(cells + 1), 0);  // first possibly unused incidence
  std::uint64_t trailIndex = 0;
  std::vector<int> trail;
  for (int start = 0; start <= cells; ++start) {
    for (;;) {
      trail.clear();
      int current = start;
      for (;;) {
        auto& list = incident[idx(current)];
        std::size_t& k = next[idx(current)];
        while (k < list.size() && plusEnd[idx(list[k].edge)] >= 0) ++k;
        if (k == list.size()) break;
        const Incidence step = list[k];
        plusEnd[idx(step.edge)] = step.end;  // the walk leaves `current` here: '+'
        trail.push_back(step.edge);
        current = endVertex(step.edge, 1 - step.end);
      }
      if (trail.empty()) break;
      // All degrees are even, so a walk can only get stuck where it began.
      BTF_CHECK(current == start);
      if ((streamValue(seed, kTrailStream, trailIndex++) & 1) != 0)
        for (int e : trail) plusEnd[idx(e)] = 1 - plusEnd[idx(e)];
    }
  }
  return plusEnd;
}

}  // namespace

std::vector<int> consistentCellRotations(const CellLayout& layout) {
  std::vector<int> rho(idx(layout.cellCount()), -1);
  std::deque<int> queue;
  for (int root = 0; root < layout.cellCount(); ++root) {
    if (rho[idx(root)] >= 0) continue;
    rho[idx(root)] = 0;
    queue.push_back(root);
    while (!queue.empty()) {
      const int p = queue.front();
      queue.pop_front();
      for (int s = 0; s < kTileSides; ++s) {
        if (layout.isBoundary(p, s)) continue;
        const int q = layout.link(p, s).neighbour.cell;
        const int expected = wrapQuarterTurns(rho[idx(p)] - layout.neighbourRotation(p, s));
        if (rho[idx(q)] < 0) {
          rho[idx(q)] = expected;
          queue.push_back(q);
        } else if (rho[idx(q)] != expected) {
          return {};
        }
      }
    }
  }
  return rho;
}

TileSignature placedTileSignature(TileSet set, const CellTile& tile, int colours) {
  return rotateSignature(tileSignature(set, tile.tileId, colours), tile.rotation);
}

WangTiling assignWangTiles(const CellLayout& layout, const WangTilingOptions& options) {
  checkLayout(layout);
  tileCount(options.tileSet, options.colours);  // validates the colour count
  WangTiling tiling;
  tiling.tileSet = options.tileSet;
  tiling.colours = options.colours;
  tiling.edgeColour.resize(idx(layout.edgeCount()));
  for (int e = 0; e < layout.edgeCount(); ++e) {
    const std::uint64_t draw = streamValue(options.seed, kColourStream, static_cast<std::uint64_t>(e));
    tiling.edgeColour[idx(e)] = static_cast<int>(draw % static_cast<std::uint64_t>(options.colours));
  }

  tiling.cellSignatures.resize(idx(layout.cellCount()));
  tiling.cellTiles.resize(idx(layout.cellCount()));
  for (int c = 0; c < layout.cellCount(); ++c)
    for (int s = 0; s < kTileSides; ++s)
      tiling.cellSignatures[idx(c)].sides[idx(s)].colour = tiling.edgeColour[idx(layout.link(c, s).edge)];

  if (options.tileSet == TileSet::Surface96) {
    const std::vector<int> plusEnd = eulerianPlusEnds(layout, options.seed);
    for (int e = 0; e < layout.edgeCount(); ++e) {
      const LatticeEdge& edge = layout.edges[idx(e)];
      tiling.cellSignatures[idx(edge.first.cell)].sides[idx(edge.first.side)].plus = plusEnd[idx(e)] == 0;
      if (!edge.isBoundary())
        tiling.cellSignatures[idx(edge.second.cell)].sides[idx(edge.second.side)].plus = plusEnd[idx(e)] == 1;
    }
    for (int c = 0; c < layout.cellCount(); ++c) {
      const int id = canonicalTileId(TileSet::Surface96, tiling.cellSignatures[idx(c)], options.colours);
      tiling.cellTiles[idx(c)] = {id, 0};
    }
    return tiling;
  }

  const std::vector<int> rho = consistentCellRotations(layout);
  if (rho.empty() && layout.cellCount() > 0)
    fail("Wang tiling: the layout has no consistent u/v orientation (cells meet with turning frames, as on a cube), "
         "so the {} planar rule cannot apply; use {}",
         tileSetName(TileSet::Planar16), tileSetName(TileSet::Surface96));
  for (int c = 0; c < layout.cellCount(); ++c) {
    TileSignature& cell = tiling.cellSignatures[idx(c)];
    for (int s = 0; s < kTileSides; ++s) {
      const int tileSide = wrapQuarterTurns(s - rho[idx(c)]);
      cell.sides[idx(s)].plus = tileSide == kSouth || tileSide == kWest;
    }
    const TileSignature tile = rotateSignature(cell, -rho[idx(c)]);
    tiling.cellTiles[idx(c)] = {canonicalTileId(TileSet::Planar16, tile, options.colours), rho[idx(c)]};
  }
  return tiling;
}

}  // namespace btf::engine
