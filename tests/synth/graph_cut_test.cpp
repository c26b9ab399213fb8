#include "engine/synth/graph_cut.h"

#include "engine/util/error.h"
#include "synth_test_data.h"

#include <gtest/gtest.h>

#include <cmath>

namespace btf::engine {

namespace {

struct Window {
  int width, height, dims;
  std::vector<float> oldValues, newValues, weights;
  std::vector<std::uint8_t> hasOld;
  std::vector<SeamConstraint> constraints;
  std::vector<double> keepOldCost;  // empty: no data term

  Window(int w, int h, int d)
      : width(w), height(h), dims(d), oldValues(static_cast<std::size_t>(w * h * d)),
        newValues(static_cast<std::size_t>(w * h * d)), weights(static_cast<std::size_t>(d), 1.0f),
        hasOld(static_cast<std::size_t>(w * h), 1), constraints(static_cast<std::size_t>(w * h), SeamConstraint::kFree) {}
  SeamInput input() const { return {width, height, dims, oldValues, hasOld, newValues, weights, constraints, keepOldCost}; }
  std::size_t at(int x, int y) const { return static_cast<std::size_t>(y * width + x); }
};

// Σ M(s, t) over differing 4-neighbours, recomputed from the labels.
double cutCost(const Window& w, const SeamCut& cut) {
  double sum = 0;
  for (int y = 0; y < w.height; ++y)
    for (int x = 0; x < w.width; ++x) {
      const std::size_t i = w.at(x, y);
      if (x + 1 < w.width && cut.takesNew[i] != cut.takesNew[i + 1]) sum += cut.difference[i] + cut.difference[i + 1];
      if (y + 1 < w.height && cut.takesNew[i] != cut.takesNew[w.at(x, y + 1)])
        sum += cut.difference[i] + cut.difference[w.at(x, y + 1)];
    }
  return sum;
}

}  // namespace

TEST(GraphCut, FollowsTheColumnsWhereBothImagesAgree) {
  // Every row of the 5×3 window (scalars):
  //   column:    0   1   2   3   4
  //   A (old):   0   0   5   7   0      column 0 must keep A,
  //   B (new):   9   9   5   7   9      column 4 must take B.
  //   |A − B|:   9   9   0   0   9
  // Only the edge between columns 2 and 3 costs 0: labels old old old new new.
  Window w(5, 3, 1);
  const float a[5] = {0, 0, 5, 7, 0}, b[5] = {9, 9, 5, 7, 9};
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) {
      w.oldValues[w.at(x, y)] = a[x];
      w.newValues[w.at(x, y)] = b[x];
    }
  for (int y = 0; y < 3; ++y) {
    w.constraints[w.at(0, y)] = SeamConstraint::kKeepOld;
    w.constraints[w.at(4, y)] = SeamConstraint::kTakeNew;
  }
  const SeamCut cut = cutSeam(w.input());
  EXPECT_DOUBLE_EQ(cut.cost, 0.0);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) {
      EXPECT_EQ(cut.takesNew[w.at(x, y)], x >= 3 ? 1 : 0) << x << "," << y;
      EXPECT_EQ(cut.seamError[w.at(x, y)], 0.0f);
    }
}

TEST(GraphCut, CheapestColumnWinsWithItsCost) {
  // One row, scalars; |A − B| = 4 1 2 3 4 between forced ends:
  //   column:    0   1   2   3   4
  //   |A − B|:   4   1   2   3   4     keep old at 0, take new at 4.
  // Edge costs 5 3 5 7: the cut lies between columns 1 and 2, cost 3.
  Window w(5, 1, 1);
  const float d[5] = {4, 1, 2, 3, 4};
  for (int x = 0; x < 5; ++x) w.newValues[w.at(x, 0)] = d[x];
  w.constraints[0] = SeamConstraint::kKeepOld;
  w.constraints[4] = SeamConstraint::kTakeNew;
  const SeamCut cut = cutSeam(w.input());
  EXPECT_DOUBLE_EQ(cut.cost, 3.0);
  EXPECT_EQ(cut.takesNew, (std::vector<std::uint8_t>{0, 0, 1, 1, 1}));
  EXPECT_EQ(cut.seamError, (std::vector<float>{0, 1, 2, 0, 0}));
}

TEST(GraphCut, KeepOldCostPullsTexelsToTheNewPatch) {
  // One row, scalars, |A − B| = 1 everywhere; column 0 must keep A.
  //   column:        0   1   2
  //   keep-old cost: -   5   5
  // All old costs 10; a cut after column 1 costs 2 + 5; after column 0, 2.
  Window w(3, 1, 1);
  w.newValues = {1, 1, 1};
  w.constraints[0] = SeamConstraint::kKeepOld;
  w.keepOldCost = {0, 5, 5};
  const SeamCut cut = cutSeam(w.input());
  EXPECT_DOUBLE_EQ(cut.cost, 2.0);
  EXPECT_EQ(cut.takesNew, (std::vector<std::uint8_t>{0, 1, 1}));
  w.keepOldCost = {0, -1, 0};
  EXPECT_THROW(cutSeam(w.input()), btf::Error);
}

TEST(GraphCut, WeightsScaleTheNorm) {
  // One texel pair, 2 coefficients: A − B = (3, 4) at both texels; weights
  // (1, 0) leave |3| per texel, so the only possible cut costs 3 + 3.
  Window w(2, 1, 2);
  w.weights = {1, 0};
  w.newValues = {3, 4, 3, 4};
  w.constraints = {SeamConstraint::kKeepOld, SeamConstraint::kTakeNew};
  const SeamCut cut = cutSeam(w.input());
  EXPECT_NEAR(cut.cost, 6.0, 1e-6);
}

TEST(GraphCut, HardConstraintsAreRespectedOnRandomInputs) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Window w(9, 7, 3);
    for (std::size_t i = 0; i < w.oldValues.size(); ++i) {
      w.oldValues[i] = unitRandom(seed, i);
      w.newValues[i] = unitRandom(seed + 100, i);
    }
    for (std::size_t i = 0; i < w.hasOld.size(); ++i) {
      const float r = unitRandom(seed + 200, i);
      if (r < 0.1f) w.hasOld[i] = 0;
      else if (r < 0.25f) w.constraints[i] = SeamConstraint::kKeepOld;
      else if (r < 0.4f) w.constraints[i] = SeamConstraint::kTakeNew;
    }
    const SeamCut cut = cutSeam(w.input());
    for (std::size_t i = 0; i < w.hasOld.size(); ++i) {
      if (!w.hasOld[i] || w.constraints[i] == SeamConstraint::kTakeNew) {
        EXPECT_EQ(cut.takesNew[i], 1);
      }
      if (w.constraints[i] == SeamConstraint::kKeepOld) {
        EXPECT_EQ(cut.takesNew[i], 0);
      }
    }
    // The max-flow value is the cost of the labels it returns (min-cut duality).
    EXPECT_NEAR(cut.cost, cutCost(w, cut), 1e-4 * (1 + cut.cost)) << "seed " << seed;
  }
}

TEST(GraphCut, UnconstrainedKeepsOldAtNoCost) {
  Window w(4, 4, 2);
  for (std::size_t i = 0; i < w.newValues.size(); ++i) w.newValues[i] = unitRandom(3, i);
  const SeamCut cut = cutSeam(w.input());
  EXPECT_EQ(cut.cost, 0.0);
  for (std::uint8_t label : cut.takesNew) EXPECT_EQ(label, 0);
}

TEST(GraphCut, RejectsKeepOldWithoutOldContent) {
  Window w(2, 2, 1);
  w.hasOld[3] = 0;
  w.constraints[3] = SeamConstraint::kKeepOld;
  EXPECT_THROW(cutSeam(w.input()), btf::Error);
  Window bad(2, 2, 1);
  bad.weights.push_back(1);
  EXPECT_THROW(cutSeam(bad.input()), btf::Error);
}

}  // namespace btf::engine
