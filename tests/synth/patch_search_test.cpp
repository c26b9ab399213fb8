#include "engine/synth/patch_search.h"

#include "engine/util/error.h"
#include "synth_test_data.h"

#include <gtest/gtest.h>

#include <set>

namespace btf::engine {

namespace {

// Canvas of the exemplar's dims with random content on a random half of texels.
Canvas randomCanvas(int width, int height, int dims, std::uint64_t seed) {
  Canvas c(width, height, dims);
  std::vector<float> v(static_cast<std::size_t>(dims));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::uint64_t t = static_cast<std::uint64_t>(y * width + x);
      if (unitRandom(seed + 1, t) < 0.5f) continue;
      for (int d = 0; d < dims; ++d) v[static_cast<std::size_t>(d)] = unitRandom(seed, t * dims + d);
      c.set(x, y, v.data());
    }
  return c;
}

}  // namespace

TEST(PatchSearch, TinyExactMap) {
  // Exemplar, one scalar per texel:   [0] [1] [5]
  // Canvas 1×1 holding 1, window 1×1: errors (0−1)², (1−1)², (5−1)² = 1, 0, 16.
  const Exemplar e = Exemplar::fromData(3, 1, 1, {0, 1, 5});
  Canvas c(1, 1, 1);
  const float one = 1;
  c.set(0, 0, &one);
  const PatchSearchResult r = searchPatches(SearchSpace(e, 0), c, {0, 0, 1, 1}, 3);
  ASSERT_EQ(r.map.width, 3);
  ASSERT_EQ(r.map.height, 1);
  EXPECT_EQ(r.map.overlap, 1);
  EXPECT_EQ(r.map.error, (std::vector<double>{1, 0, 16}));
  ASSERT_EQ(r.best.size(), 3u);
  EXPECT_EQ(r.best[0].x, 1);
  EXPECT_EQ(r.best[1].x, 0);
  EXPECT_EQ(r.best[2].x, 2);
}

TEST(PatchSearch, ErrorMapEqualsNaiveLoop) {
  Exemplar e = noiseExemplar(13, 11, 5, 21);
  e.setWeights({1, 0.5f, 2, 0, 1.5f});
  const Canvas c = randomCanvas(9, 8, 5, 22);
  const PatchWindow window{2, 1, 6, 5};
  const PatchSearchResult r = searchPatches(SearchSpace(e, 0), c, window, 4);
  ASSERT_EQ(r.map.width, 13 - 6 + 1);
  ASSERT_EQ(r.map.height, 11 - 5 + 1);
  for (int oy = 0; oy < r.map.height; ++oy)
    for (int ox = 0; ox < r.map.width; ++ox) {
      double naive = 0;
      for (int j = 0; j < window.height; ++j)
        for (int i = 0; i < window.width; ++i) {
          if (!c.filled(window.x + i, window.y + j)) continue;
          for (int d = 0; d < 5; ++d) {
            const double diff = e.texel(ox + i, oy + j)[d] - c.texel(window.x + i, window.y + j)[d];
            naive += e.weights()[static_cast<std::size_t>(d)] * diff * diff;
          }
        }
      EXPECT_NEAR(r.map.at(ox, oy), naive, 1e-5 * (1 + naive)) << ox << "," << oy;
    }
  // Best candidates are the map's smallest entries in order.
  for (std::size_t k = 1; k < r.best.size(); ++k) EXPECT_LE(r.best[k - 1].error, r.best[k].error);
  for (double v : r.map.error) EXPECT_GE(v, r.best.front().error);
}

TEST(PatchSearch, TiesBreakByIndex) {
  // A constant exemplar: every offset has the same error; order = raster order.
  const Exemplar e = Exemplar::fromData(4, 3, 1, std::vector<float>(12, 2.0f));
  Canvas c(2, 2, 1);
  const float v = 1;
  c.set(1, 1, &v);
  const PatchSearchResult r = searchPatches(SearchSpace(e, 0), c, {0, 0, 2, 2}, 4);
  ASSERT_EQ(r.best.size(), 4u);
  EXPECT_EQ(r.best[0].x, 0);
  EXPECT_EQ(r.best[1].x, 1);
  EXPECT_EQ(r.best[2].x, 2);
  EXPECT_EQ(r.best[3].x, 0);
  EXPECT_EQ(r.best[3].y, 1);
}

TEST(PatchSearch, SelfMatchHasZeroError) {
  const Exemplar e = noiseExemplar(16, 14, 4, 5);
  Canvas c(10, 10, 4);
  c.paste(e, 7, 5, 2, 3, 6, 6);  // the patch at exemplar (7, 5), window at (2, 3)
  for (int rank : {0, 2, 4}) {
    const PatchSearchResult r = searchPatches(SearchSpace(e, rank), c, {2, 3, 6, 6}, 2);
    EXPECT_EQ(r.best[0].x, 7) << "rank " << rank;
    EXPECT_EQ(r.best[0].y, 5) << "rank " << rank;
    EXPECT_NEAR(r.best[0].error, 0.0, 1e-9) << "rank " << rank;
    EXPECT_GT(r.best[1].error, 1e-3) << "rank " << rank;
  }
}

TEST(PatchSearch, FullRankPcaMatchesFullSearch) {
  Exemplar e = noiseExemplar(14, 12, 6, 31);
  e.setWeights({1, 2, 0.5f, 1, 1, 3});
  const Canvas c = randomCanvas(8, 8, 6, 32);
  const PatchWindow window{1, 2, 5, 5};
  const PatchSearchResult full = searchPatches(SearchSpace(e, 0), c, window, 3);
  // Rank = D: the PCA basis is a rotation, so distances are the weighted SSD.
  const PatchSearchResult rotated = searchPatches(SearchSpace(e, 6), c, window, 3);
  ASSERT_EQ(rotated.map.error.size(), full.map.error.size());
  for (std::size_t i = 0; i < full.map.error.size(); ++i)
    EXPECT_NEAR(rotated.map.error[i], full.map.error[i], 1e-4 * (1 + full.map.error[i]));
  EXPECT_EQ(rotated.best[0].x, full.best[0].x);
  EXPECT_EQ(rotated.best[0].y, full.best[0].y);
  // A truncated basis drops components, so it never overestimates.
  const PatchSearchResult reduced = searchPatches(SearchSpace(e, 3), c, window, 1);
  for (std::size_t i = 0; i < full.map.error.size(); ++i)
    EXPECT_LE(reduced.map.error[i], full.map.error[i] * (1 + 1e-4) + 1e-6);
  EXPECT_THROW(SearchSpace(e, 7), btf::Error);
}

TEST(PatchSearch, ChooseCandidateIsSeededAndNearBest) {
  // Periodic exemplar: many offsets match exactly; the choice spreads over them.
  const Exemplar e = periodicExemplar(20, 20, 3, 4, 5, 9);
  Canvas c(6, 6, 3);
  c.paste(e, 0, 0, 0, 0, 6, 2);  // the top two rows known
  const PatchSearchResult r = searchPatches(SearchSpace(e, 0), c, {0, 0, 6, 6}, 1);
  std::set<std::pair<int, int>> seen;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const Candidate a = chooseCandidate(r, 0.0, seed);
    const Candidate b = chooseCandidate(r, 0.0, seed);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.error, 0.0);
    EXPECT_EQ(a.x % 4, 0);
    EXPECT_EQ(a.y % 5, 0);
    seen.insert({a.x, a.y});
  }
  EXPECT_GT(seen.size(), 3u);
}

TEST(PatchSearch, RejectsBadWindows) {
  const Exemplar e = noiseExemplar(6, 6, 2, 1);
  const Canvas c(8, 8, 2);
  const SearchSpace s(e, 0);
  EXPECT_THROW(searchPatches(s, c, {0, 0, 7, 2}, 1), btf::Error);  // wider than the exemplar
  EXPECT_THROW(searchPatches(s, c, {4, 4, 5, 5}, 1), btf::Error);  // leaves the canvas
  EXPECT_THROW(searchPatches(s, Canvas(8, 8, 3), {0, 0, 2, 2}, 1), btf::Error);
}

}  // namespace btf::engine
