// Feature extraction (issue #7 part 1, paper §3.3): flood fill and graph-cut
// segmentation on drawn images with known answers, on a rendering of the
// holes preset (its surface maps give each hole's true extent), and the mask
// edits.
#include "engine/edit/segmentation.h"

#include "engine/util/error.h"
#include "engine/util/resources.h"
#include "edit_test_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace btf::engine {
namespace {

ExemplarImage filled(int w, int h, const Eigen::Vector3f& c) {
  ExemplarImage image{w, h, {}};
  for (int i = 0; i < w * h; ++i) image.rgb.insert(image.rgb.end(), {c[0], c[1], c[2]});
  return image;
}

void set(ExemplarImage& image, int x, int y, const Eigen::Vector3f& c) {
  float* p = image.rgb.data() + (static_cast<std::size_t>(y) * image.width + x) * 3;
  p[0] = c[0], p[1] = c[1], p[2] = c[2];
}

bool inDisc(int x, int y, int cx, int cy, int r) { return (x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r; }

// A disc (centre (cx, cy), radius r) of colour `inside` on `outside`.
ExemplarImage discImage(int w, int h, int cx, int cy, int r, const Eigen::Vector3f& inside,
                        const Eigen::Vector3f& outside) {
  ExemplarImage image = filled(w, h, outside);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (inDisc(x, y, cx, cy, r)) set(image, x, y, inside);
  return image;
}

FeatureMask discFeature(int w, int h, int cx, int cy, int r) {
  std::vector<std::uint8_t> full(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) full[static_cast<std::size_t>(y) * w + x] = inDisc(x, y, cx, cy, r);
  return featureFromFullMask(full, w, h, "disc");
}

TEST(FloodFill, FindsExactlyTheDisc) {
  const ExemplarImage image = discImage(32, 24, 12, 10, 6, {0.2f, 0.1f, 0.05f}, {0.6f, 0.6f, 0.5f});
  const FeatureMask mask = floodFillFeature(image, 12, 10, 0.3, "disc");
  EXPECT_EQ(mask, discFeature(32, 24, 12, 10, 6));
  EXPECT_EQ(mask.x, 6);
  EXPECT_EQ(mask.width, 13);
  // Seeded outside, the fill is the complement.
  EXPECT_EQ(featureArea(floodFillFeature(image, 0, 0, 0.3, "rest")), 32 * 24 - featureArea(mask));
}

TEST(FloodFill, ThresholdZeroTakesOnlyEqualColours) {
  // A horizontal ramp with two equal columns: x = 3 and x = 4 share a colour.
  ExemplarImage image = filled(8, 4, {0, 0, 0});
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) set(image, x, y, Eigen::Vector3f::Constant(0.1f * static_cast<float>(x == 4 ? 3 : x) + 0.1f));
  const FeatureMask mask = floodFillFeature(image, 3, 1, 0.0, "columns");
  EXPECT_EQ(featureArea(mask), 8);
  EXPECT_EQ(mask.x, 3);
  EXPECT_EQ(mask.width, 2);
  EXPECT_EQ(mask.height, 4);
  // A tiny threshold already lets in 1% colour steps, not 30%.
  EXPECT_EQ(featureArea(floodFillFeature(image, 0, 0, 0.01, "first")), 4);
}

TEST(FloodFill, RejectsBadSeedsAndThresholds) {
  const ExemplarImage image = filled(8, 8, {0.5f, 0.5f, 0.5f});
  EXPECT_THROW(floodFillFeature(image, -1, 0, 0.1, "x"), Error);
  EXPECT_THROW(floodFillFeature(image, 0, 8, 0.1, "x"), Error);
  EXPECT_THROW(floodFillFeature(image, 0, 0, -0.1, "x"), Error);
  try {
    floodFillFeature(image, 9, 2, 0.1, "x");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("(9, 2)"), std::string::npos) << e.what();
  }
}

// Two regions (a disc of radius 14 in 64²) with independent Gaussian noise of
// σ = 0.1 per channel on colours 0.25 apart: the per-texel classifier
// (smoothness 0) gets 94.5% right, the cut must get ≥ 98% (measured 98.9%).
TEST(GraphCut, SegmentsANoisyTwoRegionImage) {
  const int w = 64, h = 64, cx = 30, cy = 34, r = 14;
  ExemplarImage image = discImage(w, h, cx, cy, r, {0.45f, 0.35f, 0.25f}, {0.3f, 0.4f, 0.5f});
  std::mt19937_64 rng(21);
  std::normal_distribution<float> noise(0, 0.1f);
  for (float& v : image.rgb) v += noise(rng);
  std::vector<std::array<int, 2>> fg, bg;
  for (int d = -6; d <= 6; ++d) fg.push_back({cx + d, cy}), fg.push_back({cx, cy + d});  // a cross stroke
  for (int x = 2; x < w - 2; x += 3) bg.push_back({x, 3}), bg.push_back({x, h - 4});    // two lines
  const FeatureMask mask = graphCutFeature(image, fg, bg, 2.0, "disc");
  int correct = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) correct += mask.contains(x - mask.x, y - mask.y) == inDisc(x, y, cx, cy, r);
  const double accuracy = static_cast<double>(correct) / (w * h);
  const FeatureMask perTexel = graphCutFeature(image, fg, bg, 0.0, "disc");
  int correctPerTexel = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      correctPerTexel += perTexel.contains(x - perTexel.x, y - perTexel.y) == inDisc(x, y, cx, cy, r);
  std::printf("graph cut accuracy %.4f (smoothness 2), %.4f (0: per-texel)\n", accuracy,
              static_cast<double>(correctPerTexel) / (w * h));
  EXPECT_GE(accuracy, 0.98);
  for (const auto& s : fg) EXPECT_TRUE(mask.contains(s[0] - mask.x, s[1] - mask.y));
  for (const auto& s : bg) EXPECT_FALSE(mask.contains(s[0] - mask.x, s[1] - mask.y));
}

TEST(GraphCut, RejectsBadSeeds) {
  const ExemplarImage image = filled(8, 8, {0.5f, 0.5f, 0.5f});
  const std::vector<std::array<int, 2>> a{{1, 1}}, b{{5, 5}}, out{{8, 0}}, none;
  EXPECT_THROW(graphCutFeature(image, none, b, 1, "x"), Error);
  EXPECT_THROW(graphCutFeature(image, a, none, 1, "x"), Error);
  EXPECT_THROW(graphCutFeature(image, out, b, 1, "x"), Error);
  EXPECT_THROW(graphCutFeature(image, a, a, 1, "x"), Error);
  EXPECT_THROW(graphCutFeature(image, a, b, -1, "x"), Error);
}

// The holes of the preset: 4-connected components of the texels at least half
// way down (height below −depth/2 relative to the surface, whose mean height
// is ≈ 0 up to the holes' share), as full exemplar masks; `inside` = the
// component does not touch the exemplar border.
struct TrueHole {
  std::vector<std::uint8_t> mask;
  bool inside = false;
};
std::vector<TrueHole> trueHoles() {
  const SurfaceMaps maps = buildSurfaceMaps(testing::holesSpec());
  const int n = maps.size;
  const float top = *std::max_element(maps.height.begin(), maps.height.end());
  const float depth = testing::holesSpec()["height"].get<float>();
  std::vector<std::uint8_t> deep(maps.height.size());
  for (std::size_t i = 0; i < deep.size(); ++i) deep[i] = maps.height[i] < top - depth / 2;
  FeatureMask all = featureFromFullMask(deep, n, n, "holes");
  std::vector<TrueHole> holes;
  std::vector<std::uint8_t> left = deep;
  while (featureArea(all) > 0) {
    const FeatureMask biggest = largestComponent(all);
    const std::vector<std::uint8_t> one = fullMask(biggest, n, n);
    for (std::size_t i = 0; i < left.size(); ++i) left[i] = left[i] && !one[i];
    all = featureFromFullMask(left, n, n, "holes");
    const bool border = biggest.x == 0 || biggest.y == 0 || biggest.x + biggest.width == n || biggest.y + biggest.height == n;
    holes.push_back({one, !border});
  }
  return holes;
}

// Texels of the flat surface of the holes preset (height within 0.3 texel of
// the top), every 5th in raster order: the background clicks of a user.
std::vector<std::array<int, 2>> surfaceSeeds() {
  const SurfaceMaps maps = buildSurfaceMaps(testing::holesSpec());
  const float top = *std::max_element(maps.height.begin(), maps.height.end());
  std::vector<std::array<int, 2>> seeds;
  int k = 0;
  for (int y = 0; y < maps.size; ++y)
    for (int x = 0; x < maps.size; ++x)
      if (maps.height[static_cast<std::size_t>(y) * maps.size + x] > top - 0.3f && k++ % 5 == 0) seeds.push_back({x, y});
  return seeds;
}

// A seed at the centre of a hole of the holes exemplar (48², 3×3 bands),
// rendered with light and view along the normal, gives a compact mask: flood
// fill (threshold 1: 100% of the seed's luminance) and the graph cut's
// component at the seed each cover ≥ 90% of the hole (texels more than half
// way down, from the surface maps) and at most 1.6× its area (the walls'
// upper half is dark too), and stay inside the hole's box grown by 2 texels.
// Holes whose grown box meets another hole are skipped: the rendering joins
// them through a dark shared wall.
TEST(Segmentation, SeedInAHoleOfTheHolesPresetGivesTheHole) {
  const ExemplarImage image = renderExemplar(testing::holesShBtf(), {0, 0, 1}, {0, 0, 1});
  const auto holes = trueHoles();
  const int n = testing::kHolesSize;
  const auto background = surfaceSeeds();
  int tested = 0;
  for (std::size_t h = 0; h < holes.size(); ++h) {
    if (!holes[h].inside) continue;
    const FeatureMask truth = featureFromFullMask(holes[h].mask, n, n, "hole");
    const int x0 = truth.x - 2, y0 = truth.y - 2, x1 = truth.x + truth.width + 2, y1 = truth.y + truth.height + 2;
    bool isolated = true;
    for (std::size_t o = 0; o < holes.size(); ++o)
      for (int y = std::max(0, y0); y < std::min(n, y1) && o != h; ++y)
        for (int x = std::max(0, x0); x < std::min(n, x1); ++x) isolated &= !holes[o].mask[static_cast<std::size_t>(y) * n + x];
    if (!isolated) continue;
    ++tested;
    const int sx = truth.x + truth.width / 2, sy = truth.y + truth.height / 2;
    ASSERT_TRUE(truth.contains(sx - truth.x, sy - truth.y));
    const std::vector<std::array<int, 2>> foreground{{sx, sy}};
    const FeatureMask flood = floodFillFeature(image, sx, sy, 1.0, "hole");
    const FeatureMask cut = componentAt(graphCutFeature(image, foreground, background, 2.0, "hole"), sx, sy);
    for (const FeatureMask* m : {&flood, &cut}) {
      const std::vector<std::uint8_t> full = fullMask(*m, n, n);
      std::int64_t covered = 0;
      for (std::size_t i = 0; i < full.size(); ++i) covered += full[i] && holes[h].mask[i];
      const double area = static_cast<double>(featureArea(*m)), trueArea = static_cast<double>(featureArea(truth));
      std::printf("hole (%2d, %2d) %s: area %4.0f / true %3.0f = %.2f, covers %.2f\n", sx, sy,
                  m == &flood ? "flood fill" : "graph cut ", area, trueArea, area / trueArea, covered / trueArea);
      EXPECT_GE(covered, 0.9 * trueArea);
      EXPECT_LE(area, 1.6 * trueArea);
      EXPECT_GE(m->x, x0);
      EXPECT_GE(m->y, y0);
      EXPECT_LE(m->x + m->width, x1);
      EXPECT_LE(m->y + m->height, y1);
    }
  }
  EXPECT_GE(tested, 3);
}

// Run by hand: test_edit --gtest_also_run_disabled_tests --gtest_filter='*Timing*'
// Prints the time of a graph cut and a flood fill on a 128² noisy disc image
// with strokes of 48 foreground and 256 background seeds.
TEST(GraphCut, DISABLED_Timing) {
  const int n = 128;
  ExemplarImage image = discImage(n, n, 60, 64, 30, {0.45f, 0.35f, 0.25f}, {0.3f, 0.4f, 0.5f});
  std::mt19937_64 rng(4);
  std::normal_distribution<float> noise(0, 0.1f);
  for (float& v : image.rgb) v += noise(rng);
  std::vector<std::array<int, 2>> fg, bg;
  for (int d = -12; d < 12; ++d) fg.push_back({60 + d, 64}), fg.push_back({60, 64 + d});
  for (int x = 0; x < n; x += 1) bg.push_back({x, 2}), bg.push_back({x, n - 3});
  const Stopwatch clock;
  const FeatureMask cut = graphCutFeature(image, fg, bg, 2.0, "disc");
  const double cutSeconds = clock.seconds();
  const FeatureMask flood = floodFillFeature(image, 60, 64, 1.0, "disc");
  std::printf("128x128: graph cut %.1f ms (%lld texels), flood fill %.1f ms\n", 1e3 * cutSeconds,
              static_cast<long long>(featureArea(cut)), 1e3 * (clock.seconds() - cutSeconds));
}

TEST(MaskEdits, PaintDilateErodeAndLargestComponent) {
  const int w = 20, h = 16;
  FeatureMask f = paintFeature(testing::named("f"), 5, 5, 2, true, w, h);
  EXPECT_EQ(featureArea(f), 13);  // the radius-2 disc
  EXPECT_EQ(f.x, 3);
  f = paintFeature(f, 15, 12, 0, true, w, h);  // a second, one-texel component
  EXPECT_EQ(featureArea(f), 14);
  EXPECT_EQ(f.width, 13);
  EXPECT_EQ(largestComponent(f), paintFeature(testing::named("f"), 5, 5, 2, true, w, h));
  // Painting at the corner is clipped to the exemplar.
  const FeatureMask corner = paintFeature(testing::named("c"), 0, 0, 3, true, w, h);
  EXPECT_EQ(corner.x, 0);
  EXPECT_EQ(featureArea(corner), 11);
  // Removing the whole disc empties the feature: the 0×0 box.
  const FeatureMask empty = paintFeature(paintFeature(testing::named("e"), 5, 5, 2, true, w, h), 5, 5, 3, false, w, h);
  EXPECT_EQ(featureArea(empty), 0);
  EXPECT_EQ(empty.width, 0);
  // Dilation of one texel gives the 4-neighbour cross; erosion undoes it.
  const FeatureMask dot = paintFeature(testing::named("d"), 7, 7, 0, true, w, h);
  const FeatureMask cross = dilateFeature(dot, w, h);
  EXPECT_EQ(featureArea(cross), 5);
  EXPECT_EQ(erodeFeature(cross), dot);
  EXPECT_EQ(featureArea(erodeFeature(dot)), 0);
  // The quarter disc's rows hold 4, 3, 3, 1 texels; it grows by one texel at
  // the end of rows 0–2, two under row 3's gap and one below: right and down only.
  EXPECT_EQ(featureArea(dilateFeature(corner, w, h)), 11 + 6);
  EXPECT_THROW(paintFeature(testing::named("f"), 1, 1, -1, true, w, h), Error);
}

TEST(MaskEdits, FullMaskRoundTrip) {
  const FeatureMask disc = discFeature(24, 20, 9, 11, 5);
  EXPECT_EQ(featureFromFullMask(fullMask(disc, 24, 20), 24, 20, "disc"), disc);
  EXPECT_THROW(fullMask(disc, 12, 20), Error);  // the box does not fit
}

}  // namespace
}  // namespace btf::engine
