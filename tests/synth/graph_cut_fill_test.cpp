#include "engine/synth/graph_cut_fill.h"

#include "engine/util/error.h"
#include "synth_test_data.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>

namespace btf::engine {

namespace {

// A canvas holding the exemplar block at (ex, ey), and a region mask that
// frees everything but a border of `frame` texels:
//   F F F F F F
//   F . . . . F      F: fixed (copied from the exemplar)
//   F . . . . F      .: region to fill (cleared by the fill)
//   F F F F F F
struct FramedCanvas {
  Canvas canvas;
  std::vector<std::uint8_t> region;
};

FramedCanvas framed(const Exemplar& e, int ex, int ey, int width, int height, int frame) {
  FramedCanvas f{Canvas(width, height, e.dims()), std::vector<std::uint8_t>(static_cast<std::size_t>(width * height), 0)};
  f.canvas.paste(e, ex, ey, 0, 0, width, height);
  for (int y = frame; y < height - frame; ++y)
    for (int x = frame; x < width - frame; ++x) f.region[f.canvas.index(x, y)] = 1;
  return f;
}

}  // namespace

TEST(GraphCutFill, PeriodicExemplarFillsSeamlessly) {
  // Motif period 5×3; the frame fixes the phase, so a seamless fill must
  // continue the period exactly: canvas (x, y) == exemplar (x + 3, y + 2).
  const Exemplar e = periodicExemplar(32, 30, 4, 5, 3, 17);
  FramedCanvas f = framed(e, 3, 2, 24, 22, 4);
  FillOptions o;
  o.patchWidth = o.patchHeight = 8;
  o.seed = 5;
  const FillResult r = graphCutFill(e, f.canvas, f.region, o);
  EXPECT_TRUE(r.stats.filled);
  EXPECT_TRUE(r.stats.converged);
  EXPECT_LT(r.stats.maxTexelError, 1e-6);
  EXPECT_GT(r.stats.patchesApplied, 1);
  for (int y = 0; y < 22; ++y)
    for (int x = 0; x < 24; ++x)
      for (int d = 0; d < 4; ++d) ASSERT_EQ(f.canvas.texel(x, y)[d], e.texel(x + 3, y + 2)[d]) << x << "," << y;
}

TEST(GraphCutFill, NoiseFrameRecoversTheHiddenOriginal) {
  // Every patch of a noise exemplar is unique, so the only zero-error fill of
  // a frame cut from it is the original block, found in full and reduced space.
  const Exemplar e = noiseExemplar(28, 26, 6, 23);
  for (int rank : {0, 2}) {
    FramedCanvas f = framed(e, 5, 7, 20, 18, 3);
    FillOptions o;
    o.patchWidth = 8;
    o.patchHeight = 6;
    o.searchRank = rank;
    const FillResult r = graphCutFill(e, f.canvas, f.region, o);
    EXPECT_TRUE(r.stats.converged) << "rank " << rank;
    EXPECT_EQ(r.stats.maxTexelError, 0.0) << "rank " << rank;
    for (int y = 0; y < 18; ++y)
      for (int x = 0; x < 20; ++x)
        ASSERT_EQ(std::memcmp(f.canvas.texel(x, y), e.texel(x + 5, y + 7), 6 * sizeof(float)), 0)
            << x << "," << y << " rank " << rank;
  }
}

TEST(GraphCutFill, DeterministicForASeedAndRefinementOnlyLowersError) {
  // The frame comes from one exemplar, the patches from another: seams cost.
  const Exemplar source = noiseExemplar(24, 24, 3, 41);
  const Exemplar frameSource = periodicExemplar(24, 24, 3, 7, 6, 43);
  auto run = [&](int maxIterations, double texelThreshold) {
    FramedCanvas f = framed(frameSource, 0, 0, 20, 20, 3);
    FillOptions o;
    o.patchWidth = o.patchHeight = 8;
    o.seed = 99;
    o.maxIterations = maxIterations;
    o.maxTexelError = texelThreshold;
    o.maxTotalError = texelThreshold * 400;
    FillResult r = graphCutFill(source, f.canvas, f.region, o);
    return std::pair{std::move(r), std::move(f)};
  };
  const auto [first, canvasA] = run(80, 0);
  const auto [second, canvasB] = run(80, 0);
  EXPECT_TRUE(first.stats.filled);
  EXPECT_EQ(first.stats.iterations, second.stats.iterations);
  EXPECT_EQ(first.stats.patchesApplied, second.stats.patchesApplied);
  EXPECT_EQ(first.texelError, second.texelError);
  ASSERT_EQ(canvasA.canvas.values().size(), canvasB.canvas.values().size());
  EXPECT_EQ(std::memcmp(canvasA.canvas.values().data(), canvasB.canvas.values().data(),
                        canvasA.canvas.values().size() * sizeof(float)),
            0);
  EXPECT_TRUE(canvasA.canvas.complete());

  // Infinite thresholds stop once filled. Refinement starts from that same
  // state (same seeds) and applies a patch only when it lowers the total; on
  // this input it finds such patches.
  const auto [fillOnly, canvasC] = run(80, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(fillOnly.stats.filled);
  EXPECT_LT(first.stats.totalError, fillOnly.stats.totalError);
  EXPECT_GT(first.stats.patchesApplied, fillOnly.stats.patchesApplied);
  EXPECT_GE(first.stats.iterations, fillOnly.stats.iterations);
}

TEST(GraphCutFill, RejectsBadInputs) {
  const Exemplar e = noiseExemplar(10, 10, 2, 1);
  FramedCanvas f = framed(e, 0, 0, 10, 10, 2);
  FillOptions o;
  o.patchWidth = o.patchHeight = 12;  // larger than the exemplar
  EXPECT_THROW(graphCutFill(e, f.canvas, f.region, o), btf::Error);
  o.patchWidth = o.patchHeight = 4;
  f.canvas.clear(0, 0);  // fixed texel without content
  EXPECT_THROW(graphCutFill(e, f.canvas, f.region, o), btf::Error);
}

// Timing of the error map, run by hand:
//   test_synth --gtest_also_run_disabled_tests --gtest_filter='*ErrorMapSpeed*'
// Prints a table; asserts nothing about time.
TEST(GraphCutFill, DISABLED_ErrorMapSpeed) {
  // 128×128 exemplar, D = 1875 (k_l = k_v = 25), 32×32 window: a 448-texel
  // L-shaped overlap (filling) and the full 1024-texel window (refinement).
  const Exemplar e = noiseExemplar(128, 128, 1875, 7);
  Canvas band(32, 32, 1875), whole(32, 32, 1875);
  band.paste(e, 40, 40, 0, 0, 32, 8);
  band.paste(e, 40, 48, 0, 8, 8, 24);
  whole.paste(e, 40, 40, 0, 0, 32, 32);
  std::printf("%-8s %8s %10s %10s\n", "space", "overlap", "setup s", "map s");
  for (int rank : {0, 16}) {
    const auto t0 = std::chrono::steady_clock::now();
    const SearchSpace space(e, rank);
    const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const Canvas* c : {&band, &whole}) {
      const auto t1 = std::chrono::steady_clock::now();
      const PatchSearchResult r = searchPatches(space, *c, {0, 0, 32, 32}, 8);
      const double map = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      std::printf("%-8s %8d %10.3f %10.3f   best (%d, %d)\n", rank ? "rank 16" : "full", r.map.overlap, setup, map,
                  r.best[0].x, r.best[0].y);
    }
  }
}

}  // namespace btf::engine
