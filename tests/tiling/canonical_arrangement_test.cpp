// The canonical arrangement: ids are a bijection, Planar16 is the prefix of
// Surface96, and — modelled exactly with integer affine maps — every pair of
// tile sides that may meet receives the two halves of one strip, lined up.
#include "engine/tiling/canonical_arrangement.h"

#include "engine/sh/basis.h"
#include "engine/sh/rotation.h"
#include "engine/util/error.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <vector>

namespace btf::engine {
namespace {

TileSignature sig(SideSignature s, SideSignature e, SideSignature n, SideSignature w) { return {{s, e, n, w}}; }

TEST(CanonicalArrangement, CountsForTwoColours) {
  EXPECT_EQ(tileCount(TileSet::Planar16), 16);
  EXPECT_EQ(tileCount(TileSet::Surface96), 96);
  EXPECT_EQ(tileCount(TileSet::Surface96, 3), 6 * 81);
  EXPECT_THROW(tileCount(TileSet::Surface96, 0), Error);
  EXPECT_THROW(tileCount(TileSet::Planar16, kMaxWangColours + 1), Error);
}

TEST(CanonicalArrangement, IdsAreABijectionAndPlanarIsAPrefix) {
  for (int colours : {1, 2, 3}) {
    std::set<std::pair<std::array<int, 4>, int>> seen;
    for (int id = 0; id < tileCount(TileSet::Surface96, colours); ++id) {
      const TileSignature s = tileSignature(TileSet::Surface96, id, colours);
      ASSERT_TRUE(isSurfaceSignature(s, colours)) << id;
      ASSERT_EQ(canonicalTileId(TileSet::Surface96, s, colours), id);
      int mask = 0;
      std::array<int, 4> c{};
      for (int k = 0; k < 4; ++k) {
        c[static_cast<std::size_t>(k)] = s.sides[static_cast<std::size_t>(k)].colour;
        mask |= s.sides[static_cast<std::size_t>(k)].plus ? 1 << k : 0;
      }
      EXPECT_TRUE(seen.insert({c, mask}).second) << "duplicate signature at id " << id;
      // Planar16 ids are exactly the prefix, with the same signatures.
      const bool planar = id < tileCount(TileSet::Planar16, colours);
      EXPECT_EQ(isPlanarSignature(s, colours), planar) << id;
      if (planar) {
        EXPECT_EQ(tileSignature(TileSet::Planar16, id, colours), s);
        EXPECT_EQ(canonicalTileId(TileSet::Planar16, s, colours), id);
      } else {
        EXPECT_THROW(canonicalTileId(TileSet::Planar16, s, colours), Error);
      }
    }
    // Every signature with two '+' sides: C(4,2) sign patterns × C⁴ colourings.
    EXPECT_EQ(static_cast<int>(seen.size()), 6 * colours * colours * colours * colours);
  }
}

TEST(CanonicalArrangement, ExactIds) {
  //   N: 0−          id = pattern·16 + Σ colour_k·2^k
  // W: 1+  E: 1−     planar pattern 0; colours S=0 E=1 N=0 W=1 → 2 + 8 = 10
  //   S: 0+
  EXPECT_EQ(canonicalTileId(TileSet::Planar16, sig({0, true}, {1, false}, {0, false}, {1, true})), 10);
  // '+' on E, W (pattern 5), all colour 1 → 5·16 + 15.
  EXPECT_EQ(canonicalTileId(TileSet::Surface96, sig({1, false}, {1, true}, {1, false}, {1, true})), 95);
  // '+' on S, E (pattern 1), all colour 0.
  EXPECT_EQ(canonicalTileId(TileSet::Surface96, sig({0, true}, {0, true}, {0, false}, {0, false})), 16);
  // Three '+' sides, a colour out of range: not tiles.
  EXPECT_THROW(canonicalTileId(TileSet::Surface96, sig({0, true}, {0, true}, {0, true}, {0, false})), Error);
  EXPECT_THROW(canonicalTileId(TileSet::Surface96, sig({2, true}, {0, true}, {0, false}, {0, false})), Error);
  EXPECT_THROW(tileSignature(TileSet::Surface96, 96), Error);
  EXPECT_THROW(tileSignature(TileSet::Planar16, 16), Error);
  EXPECT_THROW(stripRotationQuarterTurns(4), Error);
}

TEST(CanonicalArrangement, RotationIsAGroupActionAndPatternsAreTurnsOfPlanar) {
  for (int id = 0; id < 96; ++id) {
    const TileSignature s = tileSignature(TileSet::Surface96, id);
    EXPECT_EQ(rotateSignature(s, 4), s);
    EXPECT_EQ(rotateSignature(rotateSignature(s, 1), -1), s);
    EXPECT_EQ(rotateSignature(rotateSignature(s, 1), 2), rotateSignature(s, 3));
    // Patterns 0..3 are the planar pattern turned by 0..3 quarter turns.
    if (id < 64) {
      const TileSignature back = rotateSignature(s, -(id / 16));
      EXPECT_TRUE(isPlanarSignature(back)) << id;
    }
  }
  // Placing tile side 0 with rotation 1 puts it on the cell's east side.
  const TileSignature s = sig({1, true}, {0, false}, {0, false}, {0, true});
  EXPECT_EQ(rotateSignature(s, 1).sides[kEast], (SideSignature{1, true}));
}

// --- exact model of strip halves on tile sides ------------------------------
//
// Integer affine maps of the plane p ↦ M p + t. Tile size w = 8, strip height
// h = 4 (halves of 2), coordinates of texel corners, so every map is exact.
struct Affine {
  Eigen::Matrix2i m = Eigen::Matrix2i::Identity();
  Eigen::Vector2i t = Eigen::Vector2i::Zero();
  Affine operator*(const Affine& b) const { return {m * b.m, m * b.t + t}; }
  Eigen::Vector2i operator()(const Eigen::Vector2i& p) const { return m * p + t; }
  bool operator==(const Affine& b) const { return m == b.m && t == b.t; }
};

constexpr int kW = 8;
constexpr int kH = 4;
const Eigen::Vector2i kCentre(kW / 2, kW / 2);

Eigen::Matrix2i quarterTurns(int q) {
  Eigen::Matrix2i r1;
  r1 << 0, -1, 1, 0;  // x towards y, as shRotationZQuarterTurns
  Eigen::Matrix2i r = Eigen::Matrix2i::Identity();
  for (int k = 0; k < wrapQuarterTurns(q); ++k) r = r1 * r;
  return r;
}

// Rotation by q quarter turns about the tile (or cell) centre.
Affine aboutCentre(int q) { return {quarterTurns(q), kCentre - quarterTurns(q) * kCentre}; }

// Strip frame → frame of the stored half a side of this sign receives (header:
// A(x, y) = strip(x, y + h/2), B(x, y) = strip(w − x, h/2 − y)).
Affine stripToStoredHalf(bool plus) {
  if (plus) return {Eigen::Matrix2i::Identity(), Eigen::Vector2i(0, -kH / 2)};
  return {-Eigen::Matrix2i::Identity(), Eigen::Vector2i(kW, kH / 2)};
}

Eigen::Vector2i outward(int side) {
  constexpr std::array<std::array<int, 2>, 4> kOut{{{0, -1}, {1, 0}, {0, 1}, {-1, 0}}};
  return {kOut[static_cast<std::size_t>(side)][0], kOut[static_cast<std::size_t>(side)][1]};
}

// Where strip coordinates land in the frame of the cell whose tile (placed
// with rotation `tileRotation`) has this side signature on tile side `tileSide`.
Affine stripToCell(int tileSide, bool plus, int tileRotation) {
  return aboutCentre(tileRotation) * aboutCentre(stripRotationQuarterTurns(tileSide)) * stripToStoredHalf(plus);
}

bool insideSquare(const Eigen::Vector2i& p, const Eigen::Vector2i& lo) {
  return p.x() > lo.x() && p.x() < lo.x() + kW && p.y() > lo.y() && p.y() < lo.y() + kW;
}

// Cell P with tile a (rotation ra) meets, across its side s, cell Q with tile b
// (rotation rb) across Q's side t: Q's frame is P's turned by r = s + 2 − t
// (cell_layout.h), Q's square lies beyond P's side s. Over every tile of the
// 96 set, every side, every placement and every way the cells may be joined:
// all sides that may meet (same colour, opposite signs) get the two halves of
// the same strip with one common strip frame, and each half lies in its own
// cell; no side is left without a partner.
TEST(CanonicalArrangement, EveryMeetingPairGetsBothHalvesOfOneStripLinedUp) {
  const int count = tileCount(TileSet::Surface96);
  std::vector<TileSignature> signatures;
  for (int id = 0; id < count; ++id) signatures.push_back(tileSignature(TileSet::Surface96, id));
  long checked = 0;
  for (int a = 0; a < count; ++a) {
    const TileSignature sa = tileSignature(TileSet::Surface96, a);
    for (int i = 0; i < 4; ++i) {
      const SideSignature side = sa.sides[static_cast<std::size_t>(i)];
      for (int ra = 0; ra < 4; ++ra) {
        const int s = wrapQuarterTurns(i + ra);
        for (int t = 0; t < 4; ++t) {
          const int r = wrapQuarterTurns(s + 2 - t);
          const Affine qToP{quarterTurns(r), kCentre + kW * outward(s) - quarterTurns(r) * kCentre};
          const Eigen::Vector2i qLo = kW * outward(s);
          for (int rb = 0; rb < 4; ++rb) {
            const int j = wrapQuarterTurns(t - rb);
            int partners = 0;
            const Affine viaP = stripToCell(i, side.plus, ra);
            const std::array<Affine, 2> viaQBySign{qToP * stripToCell(j, false, rb), qToP * stripToCell(j, true, rb)};
            for (int b = 0; b < count; ++b) {
              const SideSignature other = signatures[static_cast<std::size_t>(b)].sides[static_cast<std::size_t>(j)];
              const Affine& viaQ = viaQBySign[other.plus ? 1 : 0];
              if (!sidesMayMeet(side, other)) {
                // Same sign would overlay one half twice: the maps disagree.
                if (side.colour == other.colour) {
                  ASSERT_FALSE(viaP == viaQ);
                }
                continue;
              }
              ++partners;
              ASSERT_TRUE(viaP == viaQ) << "tile " << a << " side " << i << " vs tile " << b << " side " << j;
              // Half A (strip t > h/2) inside the '+' cell, half B inside the '−' cell.
              const Eigen::Vector2i inA = viaP(Eigen::Vector2i(kW / 2, 3 * kH / 4));
              const Eigen::Vector2i inB = viaP(Eigen::Vector2i(kW / 2, kH / 4));
              const Eigen::Vector2i pLo = Eigen::Vector2i::Zero();
              ASSERT_TRUE(insideSquare(side.plus ? inA : inB, pLo));
              ASSERT_TRUE(insideSquare(side.plus ? inB : inA, qLo));
              ++checked;
            }
            ASSERT_EQ(partners, count / 4) << "tile " << a << " side " << i;  // 24 tiles show each side signature
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 96L * 4 * 4 * 4 * 4 * 24);
}

// In the SH domain the strip placement is shRotationZQuarterTurns(bands, k)
// on light and view bands: exact, composing to the identity after 4 turns,
// and half B (stored turned by 2) on a north side (turned by 2) comes back to
// the strip's own orientation.
TEST(CanonicalArrangement, ShStripRotationComposesToIdentity) {
  for (int bands : {1, 3, kMaxShBands}) {
    const int k = bands * bands;
    const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(k, k);
    const Eigen::MatrixXd d1 = shRotationZQuarterTurns(bands, stripRotationQuarterTurns(kEast));
    Eigen::MatrixXd power = identity;
    for (int side = 0; side < 4; ++side) {
      EXPECT_TRUE(shRotationZQuarterTurns(bands, stripRotationQuarterTurns(side)) == power) << side;
      power = d1 * power;
    }
    EXPECT_TRUE(power == identity);
    EXPECT_TRUE(shRotationZQuarterTurns(bands, storedHalfQuarterTurns(false)) *
                    shRotationZQuarterTurns(bands, stripRotationQuarterTurns(kNorth)) ==
                identity);

    // A double-projected texel C (k_l × k_v) turned in light and view,
    // C ← D C Dᵀ, four times gives back the same bytes.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::MatrixXd texel(k, k);
    for (int r = 0; r < k; ++r)
      for (int c = 0; c < k; ++c) texel(r, c) = u(rng);
    Eigen::MatrixXd turned = texel;
    for (int q = 0; q < 4; ++q) {
      turned = (d1 * turned * d1.transpose()).eval();
      if (q < 3 && bands > 1) {
        EXPECT_FALSE(turned == texel);
      }
    }
    EXPECT_TRUE(turned == texel);
  }
}

}  // namespace
}  // namespace btf::engine
