#pragma once
// Wang tiling of a quad cell layout: a colour and a sign per lattice edge,
// and per cell the canonical tile id and rotation that reproduce its four
// side signatures (canonical_arrangement.h). Cohen et al. 2003 for Wang tiles
// on the plane; Fu & Leung 2005 for surfaces, where cells have no common
// orientation and an Eulerian orientation of the cell graph gives every cell
// two '+' and two '−' sides, so the 96-tile set covers every cell.
//
// Colours: edge e gets colour hash(seed, e) mod colours (SplitMix64), uniform
// and deterministic, and independent of the traversal order.
//
// Signs for TileSet::Surface96, the Eulerian orientation. Take the dual
// multigraph: one vertex per cell, one dual edge per lattice edge (a loop when
// both sides belong to the same cell), plus one virtual vertex V that every
// boundary side is joined to. Every cell then has degree exactly 4, and V has
// even degree (4·cells + deg V = 2·dual edges). A graph whose degrees are all
// even splits into closed trails: walk unused dual edges from any vertex until
// stuck, which can only happen back at the start. Orienting each dual edge the
// way its trail walks it gives in-degree = out-degree at every vertex, i.e.
// two '+' (the walk leaves the cell through that side) and two '−' (it enters)
// per cell, boundary cells included; the two sides of an interior edge get
// opposite signs by construction. The order in which a vertex's dual edges
// are tried is shuffled with the seed, and each trail is reversed or not by a
// seeded coin: both keep the balance, and they spread the six sign patterns
// evenly (walking in side order would give a grid almost only two of them).
// Tile rotation is 0: every balanced signature is one of the 96 tiles, so the
// tile frame is the cell frame.
//
// Signs for TileSet::Planar16, the planar orientation rule: choose per cell a
// rotation ρ (quarter turns) so that all tile frames agree across every edge
// (breadth-first from the first cell of each component: ρ_Q = ρ_P − r, r the
// neighbour rotation of cell_layout.h), place the tile with rotation ρ, and
// give tile sides south and west '+', north and east '−'. This needs a layout
// with one global u/v direction per component (plane, cylinder, torus grids;
// not a cube), else btf::Error.
#include "engine/tiling/canonical_arrangement.h"
#include "engine/tiling/cell_layout.h"

#include <array>
#include <cstdint>
#include <vector>

namespace btf::engine {

struct WangTilingOptions {
  TileSet tileSet = TileSet::Surface96;
  int colours = kDefaultWangColours;  // 1..kMaxWangColours
  std::uint64_t seed = 0;
};

// Tile side k lies on cell side (k + rotation) mod 4; rotation in 0..3,
// counter-clockwise seen from outside. Rendering a cell turns the tile lookup
// and the local light/view directions by `rotation` (DESIGN.md).
struct CellTile {
  int tileId = 0;
  int rotation = 0;
  bool operator==(const CellTile&) const = default;
};

struct WangTiling {
  TileSet tileSet = TileSet::Surface96;
  int colours = kDefaultWangColours;
  std::vector<int> edgeColour;                // per lattice edge
  std::vector<TileSignature> cellSignatures;  // per cell, in the cell's side order
  std::vector<CellTile> cellTiles;            // per cell

  // Signature of one cell side in the cell's frame. Precondition: in range.
  const SideSignature& sideSignature(CellSideRef side) const {
    return cellSignatures.at(static_cast<std::size_t>(side.cell)).sides.at(static_cast<std::size_t>(side.side));
  }
};

// Assigns colours, signs and tiles (header). Preconditions: a valid layout
// (checkLayout), 1 <= colours <= kMaxWangColours; for Planar16 a consistently
// orientable layout. Violations throw btf::Error. Same layout + options give
// the same result on every platform.
WangTiling assignWangTiles(const CellLayout& layout, const WangTilingOptions& options = {});

// The signature in the cell frame that a placed tile shows:
// rotateSignature(tileSignature(set, tile.tileId, colours), tile.rotation).
TileSignature placedTileSignature(TileSet set, const CellTile& tile, int colours = kDefaultWangColours);

// Per-cell rotations ρ that make every neighbour rotation between tile frames
// 0 (ρ_Q = ρ_P − r), ρ = 0 for the first cell of each component; empty if the
// layout has no such orientation (e.g. a cube, whose corners turn frames).
std::vector<int> consistentCellRotations(const CellLayout& layout);

}  // namespace btf::engine
