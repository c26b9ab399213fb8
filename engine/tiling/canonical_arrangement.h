#pragma once
// The canonical Wang tile arrangement: the one place that says which tile id
// has which four side signatures, and how an edge strip half sits on a tile
// side. Tile synthesis, the dressing and the renderer all follow it, which is
// what lets any tile set dress any dressing (DESIGN.md, "Tiles and the
// canonical arrangement"). Wang tiles after Cohen et al. 2003, "Wang Tiles for
// Image and Texture Generation"; signs on an Eulerian orientation after Fu &
// Leung 2005, "Texture Tiling on Arbitrary Topological Surfaces using Wang
// Tiles".
//
// Tile frame and side order (x = tile u axis, y = tile v axis, z = normal,
// as in DESIGN.md "Conventions of the data"); sides counter-clockwise seen
// from +z, starting at south:
//
//                 side 2 = north (+v)
//            (0,w) +----------------+ (w,w)
//                  |                |
//   side 3 = west  |      tile      |  side 1 = east (+u)
//        (−u)      |                |
//                  |  y             |
//                  |  ^             |
//                  |  +--> x        |
//            (0,0) +----------------+ (w,0)
//                 side 0 = south (−v)
//
// Signature of a side: (colour c ∈ [0, colours), sign ∈ {+, −}). An edge
// strip of colour c (w × h texels, DESIGN.md) straddles the lattice edge;
// its two halves of h/2 go to the two cells that share the edge: the '+'
// side gets half A, the '−' side half B. Two cells may meet along an edge
// iff they see the same colour and opposite signs (sidesMayMeet).
//
// Strip frame (s along the edge, t across it) and the two STORED halves:
//
//          t = h   +--------------------------------+
//                  |        half A  (t ≥ h/2)       |   A(x, y) = strip(x, y + h/2)
//          t = h/2 +================================+   <- the lattice edge
//                  |        half B  (t < h/2)       |   B(x, y) = strip(w − x, h/2 − y)
//          t = 0   +--------------------------------+
//                s = 0                            s = w
//
// Both halves are stored in the orientation they have on the SOUTH side of
// the tile that receives them: x along the edge, y = distance into the tile,
// y ∈ [0, h/2). Half A is the strip's upper half as is; half B is the lower
// half turned by 180° (in space, and in the SH domain by
// shRotationZQuarterTurns(bands, 2) on both light and view bands), because
// the tile receiving B looks at the strip from the other side of the edge.
// (Coordinates above are continuous, texel corners at integers.)
//
// Placing a stored half on tile side k rotates it by
// stripRotationQuarterTurns(k) = k quarter turns counter-clockwise about the
// tile centre: in space (texel (x, y) of the half goes to R_k((x, y) − c) + c,
// c = (w/2, w/2)) and in the SH domain with D = shRotationZQuarterTurns(bands,
// k) applied to both light and view bands of every texel (C ← D_l C D_vᵀ).
// This holds for '+' and '−' sides alike; the sign only picks A or B.
// Why the two halves then line up: in the frame of the '+' cell P whose side
// s is the edge, half A maps the strip by R_s; in that frame the '−' cell Q
// is rotated so that its half B (already turned by 2) is turned by s + 2 more,
// giving R_{s+4} = R_s: the same strip, split along its centre line
// (tests/tiling/canonical_arrangement_test.cpp checks every combination).
//
// Tile ids, for a fixed colour count C (default 2):
//
//     id = pattern · C⁴ + Σ_k colour_k · C^k          (k = side 0..3)
//
// where pattern ∈ 0..5 names the two '+' sides:
//
//     pattern   0      1      2      3      4      5
//     '+' on   S,W    S,E    E,N    N,W    S,N    E,W
//
// Patterns 0..3 are pattern 0 turned by 0..3 quarter turns; 4 and 5 are the
// two "opposite" patterns. Surface96 = all 6 patterns (6·2⁴ = 96 = C(4,2)·2⁴
// for C = 2). Planar16 = pattern 0 only (the planar orientation rule: south
// and west '+', north and east '−', so a grid with one global u/v direction
// matches across every edge; 2⁴ = 16 for C = 2). Planar16 ids are therefore
// exactly the ids 0..C⁴−1 of Surface96 with the same signatures: a 96-tile set
// dresses planar and surface layouts alike, and a 16-tile set is its prefix.
//
// Placing a tile in a cell with rotation r (quarter turns, counter-clockwise)
// puts tile side k on cell side (k + r) mod 4 (rotateSignature).
#include <array>
#include <string>

namespace btf::engine {

inline constexpr int kTileSides = 4;
inline constexpr int kSouth = 0;  // −v
inline constexpr int kEast = 1;   // +u
inline constexpr int kNorth = 2;  // +v
inline constexpr int kWest = 3;   // −u

// Colour counts allowed (6·C⁴ must fit comfortably in an int).
inline constexpr int kMaxWangColours = 64;
// The paper's colour count: 2 colours give the 16- and 96-tile sets.
inline constexpr int kDefaultWangColours = 2;
// Number of sign patterns with exactly two '+' sides: C(4,2).
inline constexpr int kSignPatternCount = 6;

struct SideSignature {
  int colour = 0;
  bool plus = true;  // '+' gets strip half A, '−' half B
  bool operator==(const SideSignature&) const = default;
};

// Sides in the order kSouth, kEast, kNorth, kWest of the frame it is seen in
// (the tile's own frame, or a cell's frame after rotateSignature).
struct TileSignature {
  std::array<SideSignature, kTileSides> sides;
  bool operator==(const TileSignature&) const = default;
};

enum class TileSet {
  Planar16,   // planar orientation rule: S, W '+'; N, E '−'; colours free
  Surface96,  // any two '+' and two '−' sides; colours free
};

// Human-readable name ("Planar16", "Surface96") for messages.
const char* tileSetName(TileSet set);
// The set named "planar16" or "surface96", any case (a command's --set, a
// file's header); btf::Error naming `what` (e.g. "--set", a file) otherwise.
TileSet parseTileSet(const std::string& name, const std::string& what);

// Number of tiles: C⁴ for Planar16, 6·C⁴ for Surface96 (16 and 96 for C = 2).
// Precondition: 1 <= colours <= kMaxWangColours, else btf::Error.
int tileCount(TileSet set, int colours = kDefaultWangColours);

// The canonical id of a signature (formula above): a pure function of the
// four side signatures, the same number in every tile set that contains it.
// Throws btf::Error if the signature is not in `set` (a colour outside
// [0, colours), not exactly two '+' sides, or for Planar16 not the planar
// pattern). Planar16 ids are 0..C⁴−1.
int canonicalTileId(TileSet set, const TileSignature& signature, int colours = kDefaultWangColours);

// Inverse of canonicalTileId. Precondition: 0 <= id < tileCount(set, colours),
// else btf::Error.
TileSignature tileSignature(TileSet set, int id, int colours = kDefaultWangColours);

// Whether the signature has exactly two '+' sides and colours in [0, colours).
bool isSurfaceSignature(const TileSignature& signature, int colours = kDefaultWangColours);
// Whether it also follows the planar orientation rule (S, W '+'; E, N '−').
bool isPlanarSignature(const TileSignature& signature, int colours = kDefaultWangColours);

// The signature seen in the cell frame when the tile is placed with rotation
// `quarterTurns` (any integer, counter-clockwise): result.sides[(k + q) mod 4]
// = tile.sides[k].
TileSignature rotateSignature(const TileSignature& tile, int quarterTurns);

// Two sides may share an edge iff same colour and opposite signs.
constexpr bool sidesMayMeet(SideSignature a, SideSignature b) { return a.colour == b.colour && a.plus != b.plus; }

// Quarter turns (counter-clockwise, seen from +z) by which a stored strip half
// is rotated, in space and in the SH domain (shRotationZQuarterTurns on light
// and view bands), to lie on tile side `side`: equal to `side`, for both signs.
// Precondition: 0 <= side < 4, else btf::Error.
int stripRotationQuarterTurns(int side);

// Quarter turns from the strip frame to the frame of the stored half that a
// side of this sign receives: 0 for '+' (half A), 2 for '−' (half B).
constexpr int storedHalfQuarterTurns(bool plus) { return plus ? 0 : 2; }

// (a mod 4) in 0..3 for any integer a.
constexpr int wrapQuarterTurns(int a) { return ((a % 4) + 4) % 4; }

}  // namespace btf::engine
