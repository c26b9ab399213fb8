// Colour tuning on SH coefficients (issue #7 part 3): the 3×3 map's
// properties, and that tuning the coefficients equals tuning every
// reconstructed colour (the BTF of paper §3.1 is linear in its coefficients)
// within the 8-bit requantization bound, with kept features untouched.
#include "engine/edit/colour_tuning.h"

#include "engine/edit/segmentation.h"
#include "engine/sh/basis.h"
#include "engine/util/error.h"
#include "edit_test_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace btf::engine {
namespace {

constexpr float kMatrixTolerance = 1e-6f;

Eigen::Vector3d randomDirection(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double theta = std::acos(0.1 + 0.9 * u(rng)), phi = 2 * std::numbers::pi * u(rng);  // above the horizon
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// The requantization bound of one reconstructed channel: every coefficient is
// off by at most half its layer's new step, so |f' − M f| ≤ ½ Σ_j |y_l y_v|_j
// scale'_j (plus float rounding).
double requantizationBound(const ShBtf& tuned, int channel, const Eigen::VectorXd& yl, const Eigen::VectorXd& yv) {
  const int kv = static_cast<int>(yv.size()), block = static_cast<int>(yl.size()) * kv;
  double bound = 0;
  for (int jl = 0; jl < yl.size(); ++jl)
    for (int jv = 0; jv < kv; ++jv)
      bound += 0.5 * std::abs(yl[jl] * yv[jv]) * tuned.scale()[static_cast<std::size_t>(channel * block + jl * kv + jv)];
  return bound + 1e-5;
}

TEST(ColourMatrix, IdentityAtDefaults) {
  EXPECT_TRUE(colourMatrix({}).isApprox(Eigen::Matrix3f::Identity(), 0));
  EXPECT_TRUE(colourMatrix({360, 1, 1}).isIdentity(1e-5f));
}

TEST(ColourMatrix, GreyStaysGreyUnderAnyHue) {
  for (double hue : {-170.0, -30.0, 17.0, 90.0, 120.0, 250.0}) {
    const Eigen::Vector3f grey = colourMatrix({hue, 1, 1}) * Eigen::Vector3f::Constant(0.4f);
    EXPECT_NEAR((grey - Eigen::Vector3f::Constant(0.4f)).norm(), 0, kMatrixTolerance) << hue;
    // Saturation and gain keep grey on the grey axis too.
    const Eigen::Vector3f g2 = colourMatrix({hue, 0.3, 2}) * Eigen::Vector3f::Constant(0.4f);
    EXPECT_NEAR((g2 - Eigen::Vector3f::Constant(0.8f)).norm(), 0, kMatrixTolerance) << hue;
  }
}

TEST(ColourMatrix, Hue120MapsRedToGreen) {
  const Eigen::Matrix3f m = colourMatrix({120, 1, 1});
  EXPECT_NEAR((m * Eigen::Vector3f(1, 0, 0) - Eigen::Vector3f(0, 1, 0)).norm(), 0, kMatrixTolerance);
  EXPECT_NEAR((m * Eigen::Vector3f(0, 1, 0) - Eigen::Vector3f(0, 0, 1)).norm(), 0, kMatrixTolerance);
  // A hue turn keeps the distance from the grey axis.
  const Eigen::Vector3f c(0.7f, 0.2f, 0.1f);
  const Eigen::Vector3f t = colourMatrix({37, 1, 1}) * c;
  EXPECT_NEAR((t - Eigen::Vector3f::Constant(t.mean())).norm(), (c - Eigen::Vector3f::Constant(c.mean())).norm(), 1e-6);
}

TEST(ColourMatrix, SaturationScalesChromaAndKeepsLuminance) {
  const Eigen::Vector3f c(0.7f, 0.2f, 0.1f);
  const float y = kLuminanceWeights.dot(c);
  const Eigen::Vector3f grey = colourMatrix({0, 0, 1}) * c;
  EXPECT_NEAR((grey - Eigen::Vector3f::Constant(y)).norm(), 0, kMatrixTolerance);
  const Eigen::Vector3f vivid = colourMatrix({0, 1.5, 1}) * c;
  EXPECT_NEAR(kLuminanceWeights.dot(vivid), y, kMatrixTolerance);
  EXPECT_NEAR((vivid - Eigen::Vector3f::Constant(y)).norm(), 1.5f * (c - Eigen::Vector3f::Constant(y)).norm(), 1e-5f);
  EXPECT_NEAR((colourMatrix({0, 1, 2.5}) * c - 2.5f * c).norm(), 0, kMatrixTolerance);
}

TEST(ColourMatrix, RejectsBadTunings) {
  EXPECT_THROW(colourMatrix({0, -0.1, 1}), Error);
  EXPECT_THROW(colourMatrix({0, 1, 0}), Error);
  EXPECT_THROW(colourMatrix({NAN, 1, 1}), Error);
}

// Tolerance: the requantization bound above, per channel, per (l, v).
TEST(ApplyColourTuning, TunedReconstructionIsTheMatrixTimesTheOriginal) {
  const ShBtf original = testing::randomShBtf(12, 10, 3, 7);
  const ColourTuning tuning{75, 0.6, 1.3};
  const ShBtf tuned = applyColourTuning(original, tuning);
  const Eigen::Matrix3f m = colourMatrix(tuning);
  ASSERT_EQ(tuned.shape().width, 12);
  EXPECT_EQ(tuned.metadata()["colour_tuning"]["hue_degrees"], 75.0);
  std::mt19937_64 rng(3);
  double worstRatio = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const Eigen::Vector3d l = randomDirection(rng), v = randomDirection(rng);
    const Eigen::VectorXd yl = evalSh(3, l), yv = evalSh(3, v);
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 12; ++x) {
        const Eigen::Vector3f expected = m * original.evaluate(x, y, l, v);
        const Eigen::Vector3f got = tuned.evaluate(x, y, l, v);
        for (int c = 0; c < 3; ++c) {
          const double bound = requantizationBound(tuned, c, yl, yv);
          ASSERT_LE(std::abs(got[c] - expected[c]), bound) << x << "," << y << " channel " << c;
          worstRatio = std::max(worstRatio, std::abs(got[c] - expected[c]) / bound);
        }
      }
  }
  std::printf("worst error / requantization bound: %.3f\n", worstRatio);
  // Deterministic: same input, same bytes.
  EXPECT_EQ(applyColourTuning(original, tuning).data(), tuned.data());
}

TEST(ApplyColourTuning, KeptTexelsKeepTheirBytesWhenTheRangesFit) {
  // Gain 0.5 shrinks every value towards 0, and every layer range holds 0:
  // the tuned values fit, so every layer keeps its grid.
  const ShBtf original = testing::randomShBtf(16, 16, 2, 11);
  const FeatureMask disc = paintFeature(testing::named("disc"), 8, 7, 4, true, 16, 16);
  const ShBtf tuned = applyColourTuning(original, {0, 1, 0.5}, &disc);
  EXPECT_EQ(tuned.scale(), original.scale());
  EXPECT_EQ(tuned.offset(), original.offset());
  const auto layers = static_cast<std::size_t>(original.shape().layers());
  int changedOutside = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const std::size_t at = (static_cast<std::size_t>(y) * 16 + x) * layers;
      const bool same = std::equal(original.data().begin() + static_cast<std::ptrdiff_t>(at),
                                   original.data().begin() + static_cast<std::ptrdiff_t>(at + layers),
                                   tuned.data().begin() + static_cast<std::ptrdiff_t>(at));
      if (disc.contains(x - disc.x, y - disc.y)) EXPECT_TRUE(same) << x << "," << y;
      else changedOutside += !same;
    }
  EXPECT_GT(changedOutside, 16 * 16 - featureArea(disc) - 4);
  EXPECT_EQ(tuned.metadata()["colour_tuning"]["kept_texels"], featureArea(disc));
}

// Tolerance: a kept coefficient moves by at most half its layer's new step.
TEST(ApplyColourTuning, KeptTexelsKeepTheirValuesWhenTheRangesGrow) {
  const ShBtf original = testing::randomShBtf(16, 16, 2, 12);
  const FeatureMask disc = paintFeature(testing::named("disc"), 3, 12, 3, true, 16, 16);
  const ShBtf tuned = applyColourTuning(original, {140, 1.8, 1.4}, &disc);
  const auto layers = static_cast<std::size_t>(original.shape().layers());
  std::vector<float> a(layers), b(layers);
  int grown = 0;
  for (std::size_t i = 0; i < layers; ++i) grown += tuned.scale()[i] > original.scale()[i];
  EXPECT_GT(grown, 0);  // the case this test is about
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      if (!disc.contains(x - disc.x, y - disc.y)) continue;
      original.texelCoefficients(x, y, a.data());
      tuned.texelCoefficients(x, y, b.data());
      for (std::size_t i = 0; i < layers; ++i) ASSERT_LE(std::abs(a[i] - b[i]), 0.5f * tuned.scale()[i] + 1e-6f);
    }
}

TEST(ApplyColourTuning, ImagePreviewMatchesTheTunedBtf) {
  const ShBtf original = testing::randomShBtf(8, 8, 2, 13);
  const ColourTuning tuning{-60, 0.4, 1.1};
  const FeatureMask keep = paintFeature(testing::named("keep"), 0, 0, 2, true, 8, 8);
  const Eigen::Vector3d l(0.3, 0.2, 0.93), v(0, -0.4, 0.92);
  const ExemplarImage preview = applyColourTuning(renderExemplar(original, l, v), tuning, &keep);
  const ShBtf tunedBtf = applyColourTuning(original, tuning, &keep);
  const ExemplarImage tuned = renderExemplar(tunedBtf, l, v);
  const Eigen::VectorXd yl = evalSh(2, l.normalized()), yv = evalSh(2, v.normalized());
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      for (int c = 0; c < 3; ++c)
        EXPECT_LE(std::abs(preview.at(x, y)[c] - tuned.at(x, y)[c]), requantizationBound(tunedBtf, c, yl, yv));
}

TEST(ApplyColourTuning, RejectsAKeepMaskOutsideTheExemplar) {
  const ShBtf original = testing::randomShBtf(8, 8, 1, 1);
  FeatureMask off{"off", 6, 6, 4, 4, std::vector<std::uint8_t>(16, 1)};
  EXPECT_THROW(applyColourTuning(original, {10, 1, 1}, &off), Error);
}

TEST(MeanChroma, ZeroForGreyAndScalesWithSaturation) {
  ExemplarImage grey{2, 1, {0.3f, 0.3f, 0.3f, 0.7f, 0.7f, 0.7f}};
  EXPECT_DOUBLE_EQ(meanChroma(grey), 0);
  const ExemplarImage colour{1, 1, {0.6f, 0.3f, 0.1f}};
  const double before = meanChroma(colour);
  EXPECT_GT(before, 0);
  EXPECT_NEAR(meanChroma(applyColourTuning(colour, {0, 0, 1})), 0, 1e-6);
}

}  // namespace
}  // namespace btf::engine
