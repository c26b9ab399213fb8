// Interactive graph-cut segmentation of an exemplar rendering (Boykov & Jolly
// 2001, "Interactive graph cuts for optimal boundary & region segmentation of
// objects in N-D images", §2–3), the feature extraction step of paper §3.3.
// The energy Σ_p D_p(L_p) + Σ_{p,q} B_pq [L_p ≠ L_q] is minimised exactly by
// one s-t min cut: the source stands for the feature, the sink for the rest.
//
// The seam cut of engine/synth/graph_cut.h prices edges by coefficient-vector
// differences of two overlapping patches and has one-sided data terms, so it
// cannot express this energy; both solve it with the same max-flow
// (engine/graph/max_flow.h).
#include "engine/edit/segmentation.h"

#include "engine/graph/max_flow.h"
#include "engine/util/error.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>

namespace btf::engine {
namespace {

// −ln of a Gaussian kernel density in linear RGB over a class's seed colours:
// P(c) = (1/N) Σ_s exp(−‖c − c_s‖² / (2h²)) (constant factors dropped: both
// classes share h). Several modes (a surface with highlights and shadows) are
// fine, and the seed count does not bias the vote.
class ColourModel {
public:
  ColourModel(const ExemplarImage& image, std::span<const std::array<int, 2>> seeds, double bandwidth2) {
    // At most kMaxSamples seed colours, evenly strided: cost stays O(texels).
    const std::size_t stride = (seeds.size() + kMaxSamples - 1) / kMaxSamples;
    for (std::size_t i = 0; i < seeds.size(); i += stride)
      samples_.push_back(image.at(seeds[i][0], seeds[i][1]).cast<double>());
    inverse2h2_ = 1 / (2 * bandwidth2);
  }
  double cost(const Eigen::Vector3d& c) const {
    // log-sum-exp around the nearest sample, so far colours stay finite.
    double nearest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& s : samples_) nearest = std::min(nearest, (c - s).squaredNorm());
    double sum = 0;
    for (const Eigen::Vector3d& s : samples_) sum += std::exp(-((c - s).squaredNorm() - nearest) * inverse2h2_);
    return nearest * inverse2h2_ - std::log(sum / static_cast<double>(samples_.size()));
  }

private:
  static constexpr std::size_t kMaxSamples = 256;
  std::vector<Eigen::Vector3d> samples_;
  double inverse2h2_ = 1;
};

void checkSeeds(const ExemplarImage& image, std::span<const std::array<int, 2>> seeds, const char* which) {
  if (seeds.empty()) fail("graph-cut segmentation: no {} seeds (mark at least one texel of each)", which);
  for (const auto& s : seeds)
    if (s[0] < 0 || s[1] < 0 || s[0] >= image.width || s[1] >= image.height)
      fail("graph-cut segmentation: {} seed ({}, {}) lies outside the {}×{} exemplar", which, s[0], s[1],
           image.width, image.height);
}

}  // namespace

FeatureMask graphCutFeature(const ExemplarImage& image, std::span<const std::array<int, 2>> foregroundSeeds,
                            std::span<const std::array<int, 2>> backgroundSeeds, double smoothness,
                            const std::string& name) {
  if (image.width < 1 || image.height < 1 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    fail("graph-cut segmentation: the exemplar image is {}×{} with {} floats, expected 3 per texel", image.width,
         image.height, image.rgb.size());
  checkSeeds(image, foregroundSeeds, "foreground");
  checkSeeds(image, backgroundSeeds, "background");
  if (!std::isfinite(smoothness) || smoothness < 0)
    fail("graph-cut segmentation: smoothness {} must be finite and ≥ 0", smoothness);
  const int w = image.width, h = image.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;

  // 0 = free, 1 = foreground seed, 2 = background seed.
  std::vector<std::uint8_t> seed(n, 0);
  for (const auto& s : foregroundSeeds) seed[static_cast<std::size_t>(s[1]) * w + s[0]] = 1;
  for (const auto& s : backgroundSeeds) {
    std::uint8_t& v = seed[static_cast<std::size_t>(s[1]) * w + s[0]];
    if (v == 1) fail("graph-cut segmentation: texel ({}, {}) is seeded as foreground and background", s[0], s[1]);
    v = 2;
  }

  // σ² of the boundary term: the mean squared 4-neighbour difference.
  auto difference2 = [&](std::size_t a, std::size_t b) {
    double d2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(image.rgb[3 * a + c]) - image.rgb[3 * b + c];
      d2 += d * d;
    }
    return d2;
  };
  double sigma2 = 0;
  std::size_t pairs = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (x + 1 < w) sigma2 += difference2(i, i + 1), ++pairs;
      if (y + 1 < h) sigma2 += difference2(i, i + w), ++pairs;
    }
  sigma2 = pairs > 0 && sigma2 > 0 ? sigma2 / static_cast<double>(pairs) : 1.0;

  // Kernel bandwidth: half of σ², the colour spread of one texel's noise when
  // neighbours differ by noise alone.
  const ColourModel foreground(image, foregroundSeeds, sigma2 / 2);
  const ColourModel background(image, backgroundSeeds, sigma2 / 2);

  // Vertices 0..n-1 are texels, n the source (feature), n+1 the sink.
  MaxFlowGraph<double> g(n);
  const std::size_t source = g.source(), sink = g.sink();
  double total = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      auto link = [&](std::size_t j) {
        const double b = smoothness * std::exp(-difference2(i, j) / (2 * sigma2));
        if (b > 0) g.addEdgePair(i, j, b, b);
        total += b;
      };
      if (x + 1 < w) link(i + 1);
      if (y + 1 < h) link(i + w);
    }
  std::vector<double> costFg(n), costBg(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (seed[i]) continue;
    const Eigen::Vector3d c(image.rgb[3 * i], image.rgb[3 * i + 1], image.rgb[3 * i + 2]);
    const double f = foreground.cost(c), b = background.cost(c);
    costFg[i] = f - std::min(f, b);
    costBg[i] = b - std::min(f, b);
    total += costFg[i] + costBg[i];
  }
  // Larger than any finite cut, still exact in floating point.
  const double infinite = 2 * total + 1;
  for (std::size_t i = 0; i < n; ++i) {
    // Cutting source→i puts i in the background: that costs D_i(background).
    if (seed[i] == 1) g.addEdgePair(source, i, infinite, 0);
    else if (seed[i] == 2) g.addEdgePair(i, sink, infinite, 0);
    else if (costBg[i] > 0) g.addEdgePair(source, i, costBg[i], 0);
    else if (costFg[i] > 0) g.addEdgePair(i, sink, costFg[i], 0);
  }

  g.solve();

  // The source tree (black) is the feature; free (gray) texels could take
  // either label at the same cost and stay background.
  std::vector<std::uint8_t> full(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    full[i] = g.side(i) == FlowSide::kSource ? 1 : 0;
  return featureFromFullMask(full, w, h, name);
}

}  // namespace btf::engine
