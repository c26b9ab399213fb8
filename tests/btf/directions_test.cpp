#include "engine/btf/directions.h"
#include "engine/util/error.h"
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <numeric>

namespace btf::engine {
namespace {

std::map<double, int> ringCounts(const DirectionSet& set) {
  std::map<double, int> rings;
  for (const auto& d : set.directions()) ++rings[d.thetaDeg];
  return rings;
}

TEST(DirectionSet, Ubo2003Rings) {
  const auto set = DirectionSet::ubo2003();
  ASSERT_EQ(set.size(), 81u);
  EXPECT_EQ(ringCounts(set), (std::map<double, int>{{0, 1}, {15, 6}, {30, 12}, {45, 18}, {60, 20}, {75, 24}}));
  // φ = j·360/n: ring 60° has 20 azimuths 18° apart starting at 0.
  EXPECT_GE(set.find({60, 18}), 0);
  EXPECT_GE(set.find({60, 342}), 0);
  EXPECT_EQ(set.find({60, 9}), -1);
}

TEST(DirectionSet, Ubo2014RingLayout) {
  const auto set = DirectionSet::ubo2014();
  ASSERT_EQ(set.size(), 151u);
  EXPECT_EQ(ringCounts(set), (std::map<double, int>{{0, 1}, {11, 6}, {23.5, 12}, {30, 12}, {37.5, 12}, {45, 18},
                                                    {52.5, 18}, {60, 24}, {67.5, 24}, {75, 24}}));
  // Offsets: ring 11° starts at 15°, ring 52.5° at 7.5°; azimuths in [−180, 180).
  EXPECT_GE(set.find({11, 15}), 0);
  EXPECT_GE(set.find({52.5, 7.5}), 0);
  EXPECT_GE(set.find({52.5, 187.5}), 0);  // stored as −172.5, found by vector distance
  for (const auto& d : set.directions()) {
    EXPECT_GE(d.phiDeg, -180.0);
    EXPECT_LT(d.phiDeg, 180.0);
  }
}

TEST(DirectionSet, SolidAnglesSumToTwoPi) {
  for (const auto& set : {DirectionSet::ubo2003(), DirectionSet::ubo2014(), testing::smallSet()}) {
    const auto areas = set.solidAngles();
    ASSERT_EQ(areas.size(), set.size());
    const double sum = std::accumulate(areas.begin(), areas.end(), 0.0);
    EXPECT_NEAR(sum, 2 * std::numbers::pi, 0.01 * 2 * std::numbers::pi) << set.name();
    for (double a : areas) EXPECT_GT(a, 0) << set.name();
  }
  // Deterministic: two calls agree exactly.
  EXPECT_EQ(DirectionSet::ubo2003().solidAngles(), DirectionSet::ubo2003().solidAngles());
  // The pole of UBO2003 is a cap up to about 7.5°: 2π(1 − cos 7.5°) ≈ 0.054 sr.
  EXPECT_NEAR(DirectionSet::ubo2003().solidAngles()[0], 2 * std::numbers::pi * (1 - std::cos(7.5 * std::numbers::pi / 180)), 0.01);
}

TEST(DirectionSet, VectorsAndFind) {
  const Direction d{90, 90};
  EXPECT_TRUE(d.vector().isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  const auto set = DirectionSet::ubo2003();
  EXPECT_EQ(set.find({0, 123}), 0);  // any φ at the pole
  EXPECT_EQ(set.find({15, 420}), set.find({15, 60}));
}

TEST(DirectionSet, FromFileAndErrors) {
  testing::ScratchDir dir("directions");
  const auto good = dir / "dirs.txt";
  std::ofstream(good) << "# theta phi\n0 0\n\n45 90  # comment\n60, 180\n";
  const auto set = DirectionSet::byName(good.string());
  ASSERT_EQ(set.size(), 3u);
  EXPECT_EQ(set[2], (Direction{60, 180}));

  const auto bad = dir / "bad.txt";
  std::ofstream(bad) << "0 0\n45 oops\n";
  try {
    DirectionSet::fromFile(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt line 2"), std::string::npos) << e.what();
  }
  std::ofstream(bad) << "100 0\n";
  EXPECT_THROW(DirectionSet::fromFile(bad), Error);
  EXPECT_THROW(DirectionSet::byName("ubo1999"), Error);
}

}  // namespace
}  // namespace btf::engine
