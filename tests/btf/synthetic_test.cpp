#include "engine/btf/raw_btf.h"
#include "engine/btf/synthetic.h"
#include "engine/util/error.h"
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

namespace btf::engine {
namespace {

std::shared_ptr<const SyntheticBtf> make(const std::string& preset, int size, int seed = 1) {
  return SyntheticBtf::fromSpec({{"preset", preset}, {"size", size}, {"seed", seed}});
}

std::vector<float> render(const SyntheticBtf& s, const DirectionSet& lights, const DirectionSet& views) {
  std::vector<float> out(static_cast<std::size_t>(s.size()) * s.size() * 3 * lights.size() * views.size());
  s.renderRows(0, s.size(), lights, views, out.data());
  return out;
}

Eigen::Vector3d dir(double thetaDeg, double phiDeg) { return Direction{thetaDeg, phiDeg}.vector(); }

TEST(Synthetic, SameSpecGivesIdenticalBytes) {
  testing::ScratchDir scratch("synth_det");
  for (const auto& preset : syntheticPresetNames()) {
    const auto a = make(preset, 24, 7), b = make(preset, 24, 7);
    EXPECT_EQ(a->spec(), b->spec());
    const auto set = testing::smallSet();
    const auto ra = render(*a, set, set), rb = render(*b, set, set);
    ASSERT_EQ(ra.size(), rb.size());
    EXPECT_EQ(std::memcmp(ra.data(), rb.data(), ra.size() * sizeof(float)), 0) << preset;
  }
  // Through the writer, and rebuilt from the spec stored in the file.
  const auto model = make("reactdiffuse", 16, 3);
  const SyntheticSource src(model, testing::smallSet(), testing::smallSet());
  writeRawBtf(scratch / "a.btfraw", src, SampleType::U8, nullptr);
  writeRawBtf(scratch / "b.btfraw", SyntheticSource(make("reactdiffuse", 16, 3), testing::smallSet(), testing::smallSet()),
              SampleType::U8, nullptr);
  EXPECT_EQ(testing::readBytes(scratch / "a.btfraw"), testing::readBytes(scratch / "b.btfraw"));
  const auto back = openBtf(scratch / "a.btfraw", 0);
  ASSERT_TRUE(back->synthetic());
  EXPECT_EQ(back->synthetic()->spec(), model->spec());
  EXPECT_EQ(render(*back->synthetic(), testing::smallSet(), testing::smallSet()),
            render(*model, testing::smallSet(), testing::smallSet()));
  // Different seeds differ.
  EXPECT_NE(render(*make("holes", 16, 1), testing::smallSet(), testing::smallSet()),
            render(*make("holes", 16, 2), testing::smallSet(), testing::smallSet()));
}

TEST(Synthetic, RenderRowsEqualsEvaluate) {
  const auto lights = DirectionSet::ubo2003(), views = testing::smallSet();
  std::mt19937 rng(5);
  for (const auto& preset : syntheticPresetNames()) {
    const auto s = make(preset, 20);
    // Two row blocks through one cache, as SyntheticSource reads them.
    const std::size_t perRow = 20 * 3 * lights.size() * views.size();
    std::vector<float> out(perRow * 20);
    SyntheticRenderCache cache;
    s->renderRows(0, 7, lights, views, out.data(), &cache);
    s->renderRows(7, 20, lights, views, out.data() + 7 * perRow, &cache);
    for (int k = 0; k < 1500; ++k) {
      const int x = static_cast<int>(rng() % 20), y = static_cast<int>(rng() % 20);
      const std::size_t v = rng() % views.size(), l = rng() % lights.size();
      const Eigen::Vector3f e = s->evaluate(x, y, lights[l].vector(), views[v].vector());
      for (int c = 0; c < 3; ++c) {
        const float r = out[(((static_cast<std::size_t>(y) * 20 + x) * 3 + c) * views.size() + v) * lights.size() + l];
        ASSERT_NEAR(r, e[c], 1e-5f * std::max(1.0f, std::abs(e[c]))) << preset << " texel " << x << "," << y;
      }
    }
  }
}

TEST(Synthetic, ValuesAreFiniteNonNegativeAndZeroBelowTheHorizon) {
  const DirectionSet withBelow("below", {{0, 0}, {45, 30}, {89, 200}, {95, 0}, {120, 45}});
  for (const auto& preset : syntheticPresetNames()) {
    const auto s = make(preset, 16);
    const auto out = render(*s, withBelow, withBelow);
    bool anyPositive = false;
    for (float v : out) {
      ASSERT_TRUE(std::isfinite(v)) << preset;
      ASSERT_GE(v, 0.0f) << preset;
      anyPositive = anyPositive || v > 0;
    }
    EXPECT_TRUE(anyPositive) << preset;
    // Light or view index 3/4 (θ > 90°) gives exactly 0.
    for (std::size_t t = 0; t < 16 * 16 * 3; ++t)
      for (std::size_t v = 0; v < 5; ++v)
        for (std::size_t l = 0; l < 5; ++l)
          if (v >= 3 || l >= 3) {
            ASSERT_EQ(out[(t * 5 + v) * 5 + l], 0.0f);
          }
    EXPECT_EQ(s->evaluate(3, 4, Eigen::Vector3d(1, 0, -0.1).normalized(), dir(0, 0)), Eigen::Vector3f::Zero());
    EXPECT_EQ(s->evaluate(3, 4, dir(0, 0), Eigen::Vector3d(0, 1, -0.5).normalized()), Eigen::Vector3f::Zero());
  }
}

TEST(Synthetic, HolesShadowAtGrazingLight) {
  const auto s = make("holes", 48);
  auto shadowedFraction = [&](double thetaDeg) {
    const Eigen::Vector3f l = dir(thetaDeg, 30).cast<float>();
    int shadowed = 0;
    for (int j = 0; j < 48; ++j)
      for (int i = 0; i < 48; ++i) shadowed += s->visibility(i, j, l) == 0;
    return shadowed / (48.0 * 48.0);
  };
  EXPECT_EQ(shadowedFraction(0), 0.0);
  const double grazing = shadowedFraction(75);
  EXPECT_GT(grazing, 0.05);
  EXPECT_GT(grazing, shadowedFraction(30));
  // Mean brightness per unit cos θ_l drops at grazing light (seen from above).
  auto meanOverCos = [&](double thetaDeg) {
    double sum = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x) sum += s->evaluate(x, y, dir(thetaDeg, 30), dir(0, 0)).sum();
    return sum / std::cos(thetaDeg * std::numbers::pi / 180);
  };
  EXPECT_LT(meanOverCos(75), 0.9 * meanOverCos(0));
}

TEST(Synthetic, ParallaxMovesFeaturesWithTheView) {
  const auto s = make("floortile", 32);
  double largestShift = 0;
  const double tan60 = std::tan(60 * std::numbers::pi / 180);
  for (int y = 0; y < 32; y += 3)
    for (int x = 0; x < 32; x += 3) {
      const Eigen::Vector3f top = s->viewHit(x, y, dir(0, 0));
      EXPECT_NEAR(top.x(), x + 0.5f, 1e-4f);
      EXPECT_NEAR(top.y(), y + 0.5f, 1e-4f);
      // Seen from θ = 60° along +x, the hit lies on the ray: shift = z·tan θ.
      const Eigen::Vector3f hit = s->viewHit(x, y, dir(60, 0));
      EXPECT_NEAR(hit.y(), y + 0.5f, 1e-4f);
      if (hit.x() > 0.5f && hit.x() < 31.5f) {
        EXPECT_NEAR(hit.x() - (x + 0.5f), hit.z() * tan60, 0.05);
        largestShift = std::max(largestShift, std::abs(hit.x() - (x + 0.5)));
      }
    }
  EXPECT_GT(largestShift, 1.0);  // grout is 1.2 texels below the tiles
  // The image seen from 60° is not the nadir image.
  const auto views = DirectionSet("v", {{0, 0}, {60, 0}});
  const auto out = render(*s, DirectionSet("l", {{0, 0}}), views);
  double diff = 0;
  for (std::size_t t = 0; t < 32 * 32 * 3; ++t) diff += std::abs(out[t * 2] - out[t * 2 + 1]);
  EXPECT_GT(diff / (32 * 32 * 3), 1e-3);
}

TEST(Synthetic, PresetsDiffer) {
  const auto names = syntheticPresetNames();
  ASSERT_GE(names.size(), 5u);
  const auto set = DirectionSet("d", {{0, 0}, {45, 90}, {60, 200}});
  std::vector<std::vector<float>> images;
  for (const auto& n : names) images.push_back(render(*make(n, 16), set, set));
  for (std::size_t a = 0; a < images.size(); ++a)
    for (std::size_t b = a + 1; b < images.size(); ++b) {
      double diff = 0;
      for (std::size_t i = 0; i < images[a].size(); ++i) diff += std::abs(images[a][i] - images[b][i]);
      EXPECT_GT(diff / static_cast<double>(images[a].size()), 1e-3) << names[a] << " vs " << names[b];
    }
}

TEST(Synthetic, SpecErrorsAreClear) {
  auto message = [](const nlohmann::json& spec) {
    try {
      SyntheticBtf::fromSpec(spec);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({{"preset", "marble"}}).find("known: wrinkles"), std::string::npos);
  EXPECT_NE(message({{"preset", "holes"}, {"radiuss", 3}}).find("radius"), std::string::npos);
  EXPECT_NE(message({{"preset", "holes"}, {"size", 5}}).find("[8, 4096]"), std::string::npos);
  EXPECT_NE(message({{"preset", "wrinkles"}, {"height", 9}}).find("height"), std::string::npos);
  EXPECT_NE(message({{"preset", "floortile"}, {"color", {1, 2}}}).find("[r, g, b]"), std::string::npos);
  const auto spec = make("specular", 8)->spec();
  EXPECT_EQ(spec["exponent"], 800.0);  // defaults are filled in
  EXPECT_EQ(SyntheticBtf::fromSpec(spec)->spec(), spec);
}

}  // namespace
}  // namespace btf::engine
