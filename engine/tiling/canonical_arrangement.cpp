// The canonical tile arrangement (see the header for the drawing and the id
// formula). Everything here is integer arithmetic on signatures; nothing
// depends on a tile set's texels.
#include "engine/tiling/canonical_arrangement.h"

#include "engine/util/error.h"

#include <cctype>
#include <cstddef>
#include <string>

namespace btf::engine {
namespace {

// The two '+' sides of each sign pattern, in the order of the header table.
// Patterns 0..3 are the planar pattern {S, W} turned by 0..3 quarter turns.
constexpr std::array<std::array<int, 2>, kSignPatternCount> kPlusSides{{
    {kSouth, kWest},
    {kSouth, kEast},
    {kEast, kNorth},
    {kNorth, kWest},
    {kSouth, kNorth},
    {kEast, kWest},
}};

constexpr int kPlanarPattern = 0;

void checkColours(int colours) {
  if (colours < 1 || colours > kMaxWangColours)
    fail("Wang tiles: colour count {} is outside [1, {}]", colours, kMaxWangColours);
}

int power4(int colours) { return colours * colours * colours * colours; }

// Bit k set iff side k is '+'.
int plusMask(const TileSignature& signature) {
  int mask = 0;
  for (int k = 0; k < kTileSides; ++k)
    if (signature.sides[static_cast<std::size_t>(k)].plus) mask |= 1 << k;
  return mask;
}

int patternMask(int pattern) {
  const auto& sides = kPlusSides[static_cast<std::size_t>(pattern)];
  return (1 << sides[0]) | (1 << sides[1]);
}

// The pattern index of a sign mask, or −1 if it has not exactly two '+'.
int patternOfMask(int mask) {
  for (int p = 0; p < kSignPatternCount; ++p)
    if (patternMask(p) == mask) return p;
  return -1;
}

bool coloursInRange(const TileSignature& signature, int colours) {
  for (const SideSignature& side : signature.sides)
    if (side.colour < 0 || side.colour >= colours) return false;
  return true;
}

std::string describe(const TileSignature& signature) {
  std::string text;
  constexpr std::array<const char*, kTileSides> kNames{"S", "E", "N", "W"};
  for (int k = 0; k < kTileSides; ++k) {
    const SideSignature& side = signature.sides[static_cast<std::size_t>(k)];
    text += fmt::format("{}{}={}{}", k == 0 ? "" : " ", kNames[static_cast<std::size_t>(k)], side.colour,
                        side.plus ? '+' : '-');
  }
  return text;
}

}  // namespace

const char* tileSetName(TileSet set) { return set == TileSet::Planar16 ? "Planar16" : "Surface96"; }

TileSet parseTileSet(const std::string& name, const std::string& what) {
  std::string lower = name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "planar16") return TileSet::Planar16;
  if (lower == "surface96") return TileSet::Surface96;
  fail("{}: unknown tile set '{}' (planar16 or surface96)", what, name);
}

int tileCount(TileSet set, int colours) {
  checkColours(colours);
  return (set == TileSet::Planar16 ? 1 : kSignPatternCount) * power4(colours);
}

bool isSurfaceSignature(const TileSignature& signature, int colours) {
  return coloursInRange(signature, colours) && patternOfMask(plusMask(signature)) >= 0;
}

bool isPlanarSignature(const TileSignature& signature, int colours) {
  return coloursInRange(signature, colours) && plusMask(signature) == patternMask(kPlanarPattern);
}

int canonicalTileId(TileSet set, const TileSignature& signature, int colours) {
  checkColours(colours);
  if (!coloursInRange(signature, colours))
    fail("Wang tiles: signature [{}] has a colour outside [0, {})", describe(signature), colours);
  const int pattern = patternOfMask(plusMask(signature));
  if (pattern < 0)
    fail("Wang tiles: signature [{}] does not have exactly two '+' sides (not an Eulerian orientation)",
         describe(signature));
  if (set == TileSet::Planar16 && pattern != kPlanarPattern)
    fail("Wang tiles: signature [{}] is not in the Planar16 set (needs S, W '+' and E, N '-')", describe(signature));
  int colourCode = 0;
  for (int k = kTileSides - 1; k >= 0; --k)
    colourCode = colourCode * colours + signature.sides[static_cast<std::size_t>(k)].colour;
  return pattern * power4(colours) + colourCode;
}

TileSignature tileSignature(TileSet set, int id, int colours) {
  const int count = tileCount(set, colours);
  if (id < 0 || id >= count) fail("Wang tiles: tile id {} is outside the {} set [0, {})", id, tileSetName(set), count);
  const int pattern = id / power4(colours);
  int colourCode = id % power4(colours);
  const int mask = patternMask(pattern);
  TileSignature signature;
  for (int k = 0; k < kTileSides; ++k) {
    SideSignature& side = signature.sides[static_cast<std::size_t>(k)];
    side.colour = colourCode % colours;
    colourCode /= colours;
    side.plus = (mask >> k & 1) != 0;
  }
  return signature;
}

TileSignature rotateSignature(const TileSignature& tile, int quarterTurns) {
  TileSignature cell;
  for (int k = 0; k < kTileSides; ++k)
    cell.sides[static_cast<std::size_t>(wrapQuarterTurns(k + quarterTurns))] = tile.sides[static_cast<std::size_t>(k)];
  return cell;
}

int stripRotationQuarterTurns(int side) {
  if (side < 0 || side >= kTileSides) fail("Wang tiles: tile side {} is outside [0, 4)", side);
  // Stored halves are in their south-side orientation (header), and turning
  // the tile's south side by k quarter turns about the centre gives side k.
  return side;
}

}  // namespace btf::engine
