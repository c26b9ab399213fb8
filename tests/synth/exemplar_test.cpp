#include "engine/synth/exemplar.h"

#include "engine/codec/shbtf.h"
#include "engine/util/error.h"
#include "synth_test_data.h"

#include <gtest/gtest.h>

#include <cmath>

namespace btf::engine {

TEST(Exemplar, RejectsSizeMismatch) {
  EXPECT_THROW(Exemplar::fromData(2, 2, 3, std::vector<float>(11)), btf::Error);
  Exemplar e = Exemplar::fromData(2, 2, 3, std::vector<float>(12));
  EXPECT_THROW(e.setWeights({1, 1}), btf::Error);
  EXPECT_THROW(e.setWeights({1, -1, 1}), btf::Error);
}

TEST(Exemplar, WeightedDistance) {
  // a = (1, 2, 3), b = (0, 0, 0), w = (1, 0.5, 2): 1 + 0.5·4 + 2·9 = 21.
  Exemplar e = Exemplar::fromData(1, 1, 3, {1, 2, 3});
  e.setWeights({1, 0.5f, 2});
  const float zero[3] = {0, 0, 0};
  EXPECT_DOUBLE_EQ(e.distance(e.texel(0, 0), zero), 21.0);
}

TEST(Exemplar, FromShBtfDequantizesAndWeightsBands) {
  // 2×1 texels, 2 light bands (4 coefficients: band 0, then 3 of band 1),
  // 1 view band: 12 layers. q = layer index for texel 0, 2·layer for texel 1.
  ShBtfShape shape{2, 1, 2, 1, 8};
  const int layers = shape.layers();
  ASSERT_EQ(layers, 12);
  std::vector<float> scale(layers, 0.5f), offset(layers, 1.0f);
  std::vector<std::uint8_t> q(static_cast<std::size_t>(2 * layers));
  for (int l = 0; l < layers; ++l) {
    q[static_cast<std::size_t>(l)] = static_cast<std::uint8_t>(l);
    q[static_cast<std::size_t>(layers + l)] = static_cast<std::uint8_t>(2 * l);
  }
  const ShBtf shbtf(shape, scale, offset, q, nlohmann::json::object());

  const Exemplar uniform = Exemplar::fromShBtf(shbtf);
  EXPECT_EQ(uniform.dims(), 12);
  EXPECT_FLOAT_EQ(uniform.texel(1, 0)[5], 1.0f + 0.5f * 10);
  for (float w : uniform.weights()) EXPECT_EQ(w, 1.0f);

  const Exemplar perBand = Exemplar::fromShBtf(shbtf, WeightScheme::kPerBand);
  for (int c = 0; c < 3; ++c) {
    EXPECT_FLOAT_EQ(perBand.weights()[static_cast<std::size_t>(c * 4)], 1.0f);
    for (int j = 1; j < 4; ++j) EXPECT_FLOAT_EQ(perBand.weights()[static_cast<std::size_t>(c * 4 + j)], 1.0f / 3);
  }
}

TEST(Exemplar, FullRankPcaPreservesWeightedDistances) {
  Exemplar e = noiseExemplar(9, 7, 6, 11);
  e.setWeights({1, 2, 0.5f, 1, 3, 0.25f});
  const PcaSpace p = e.pca(6);
  EXPECT_NEAR(p.explainedVariance, 1.0, 1e-9);
  std::vector<float> a(6), b(6);
  for (int k = 0; k < 10; ++k) {
    const float* ta = e.texel(k % 9, k % 7);
    const float* tb = e.texel((3 * k + 1) % 9, (2 * k + 3) % 7);
    p.project(ta, a.data());
    p.project(tb, b.data());
    const float ones[6] = {1, 1, 1, 1, 1, 1};
    EXPECT_NEAR(weightedSquaredDistance(a.data(), b.data(), ones, 6), e.distance(ta, tb), 1e-4);
  }
}

TEST(Exemplar, RankOneCapturesDataOnALine) {
  // Every texel is t·(1, 2, −1) + (5, 5, 5): one principal direction.
  std::vector<float> data;
  for (int i = 0; i < 16; ++i) {
    const float t = static_cast<float>(i % 5) - 2;
    data.insert(data.end(), {5 + t, 5 + 2 * t, 5 - t});
  }
  const Exemplar e = Exemplar::fromData(4, 4, 3, data);
  const PcaSpace p = e.pca(1);
  EXPECT_NEAR(p.explainedVariance, 1.0, 1e-6);
  const std::vector<float> projected = p.projectAll(e);
  ASSERT_EQ(projected.size(), 16u);
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) {
      const double d = projected[static_cast<std::size_t>(i)] - projected[static_cast<std::size_t>(j)];
      EXPECT_NEAR(d * d, e.distance(e.texel(i % 4, i / 4), e.texel(j % 4, j / 4)), 1e-4);
    }
  EXPECT_THROW(e.pca(0), btf::Error);
  EXPECT_THROW(e.pca(4), btf::Error);
}

TEST(Canvas, PasteMarksFilled) {
  const Exemplar e = noiseExemplar(4, 4, 2, 3);
  Canvas c(5, 5, 2);
  EXPECT_FALSE(c.complete());
  c.paste(e, 1, 1, 2, 3, 3, 2);
  EXPECT_TRUE(c.filled(2, 3));
  EXPECT_TRUE(c.filled(4, 4));
  EXPECT_FALSE(c.filled(1, 3));
  EXPECT_EQ(c.texel(3, 4)[1], e.texel(2, 2)[1]);
  c.clear(3, 4);
  EXPECT_FALSE(c.filled(3, 4));
  EXPECT_EQ(c.texel(3, 4)[1], 0.0f);
}

}  // namespace btf::engine
