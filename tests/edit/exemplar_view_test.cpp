// Exemplar renderings (paper §3.1 reconstruction for segmentation, §3.3):
// renderExemplar's regrouped per-layer sum equals ShBtf::evaluate (the path
// of `btftile decode`) texel by texel, directions below the horizon are
// black, and toImage keeps the pixels.
#include "engine/edit/exemplar_view.h"

#include "engine/util/resources.h"
#include "edit_test_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace btf::engine {
namespace {

// Float accumulation over up to 625 terms against ShBtf::evaluate's double
// sums: relative 1e-5 of the sum of absolute terms, bounded here by 1e-4·(1 + |f|).
TEST(RenderExemplar, MatchesShBtfEvaluate) {
  for (int bands : {1, 3, 5}) {
    const ShBtf shbtf = testing::randomShBtf(9, 7, bands, 40 + static_cast<std::uint64_t>(bands));
    const Eigen::Vector3d light = Eigen::Vector3d(0.4, -0.3, 0.8).normalized();
    const Eigen::Vector3d view = Eigen::Vector3d(-0.1, 0.5, 0.7).normalized();
    const ExemplarImage image = renderExemplar(shbtf, light, view);
    ASSERT_EQ(image.width, 9);
    ASSERT_EQ(image.height, 7);
    ASSERT_EQ(image.rgb.size(), 9u * 7u * 3u);
    for (int y = 0; y < 7; ++y)
      for (int x = 0; x < 9; ++x) {
        const Eigen::Vector3f expected = shbtf.evaluate(x, y, light, view);
        for (int c = 0; c < 3; ++c)
          ASSERT_NEAR(image.at(x, y)[c], expected[c], 1e-4 * (1 + std::abs(expected[c]))) << bands << ": " << x << "," << y;
      }
    // Deterministic: the same bytes on every call.
    EXPECT_EQ(renderExemplar(shbtf, light, view).rgb, image.rgb);
  }
}

TEST(RenderExemplar, BelowTheHorizonIsBlack) {
  const ShBtf shbtf = testing::randomShBtf(4, 4, 2, 1);
  for (const ExemplarImage& image : {renderExemplar(shbtf, {0.3, 0, -0.2}, {0, 0, 1}),
                                     renderExemplar(shbtf, {0, 0, 1}, {1, 0, 0})}) {
    ASSERT_EQ(image.rgb.size(), 48u);
    for (float v : image.rgb) EXPECT_EQ(v, 0.0f);
  }
}

TEST(RenderExemplar, ToImageKeepsThePixels) {
  const ExemplarImage image = renderExemplar(testing::randomShBtf(5, 3, 2, 2), {0, 0, 1}, {0, 0, 1});
  const Image out = toImage(image);
  EXPECT_EQ(out.width, 5);
  EXPECT_EQ(out.height, 3);
  EXPECT_EQ(out.rgb, image.rgb);
}

// Run by hand: test_edit --gtest_also_run_disabled_tests --gtest_filter='*Timing*'
// Prints the time of one 128², 5×5-band rendering (the GUI's per-slider cost).
TEST(RenderExemplar, DISABLED_Timing) {
  const ShBtf shbtf = testing::randomShBtf(128, 128, 5, 9);
  const Stopwatch clock;
  const int runs = 10;
  for (int i = 0; i < runs; ++i) renderExemplar(shbtf, {0, 0.1 * i, 1}, {0, 0, 1});
  std::printf("renderExemplar 128x128, 5x5 bands: %.1f ms per call\n", 1e3 * clock.seconds() / runs);
}

}  // namespace
}  // namespace btf::engine
