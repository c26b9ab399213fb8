// Colour tuning on SH coefficients: one 3×3 linear map per texel applied to
// the RGB triple of every coefficient (the BTF of paper §3.1 is linear in its
// coefficients), then 8-bit requantization per layer as in compression
// (paper §3.1, uniform quantization with per-layer scale and offset).
#include "engine/edit/colour_tuning.h"

#include "engine/codec/quantize.h"
#include "engine/util/error.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace btf::engine {
namespace {

// Rows per work item: a LayerRange each, merged in order (min/max commute, so
// the result does not depend on the thread count anyway).
constexpr int kRowsPerChunk = 8;

void checkKeep(const FeatureMask* keep, int width, int height) {
  if (!keep) return;
  if (keep->width < 0 || keep->height < 0 ||
      keep->mask.size() != static_cast<std::size_t>(keep->width) * static_cast<std::size_t>(keep->height))
    fail("colour tuning: feature '{}' has a {}×{} box but {} mask entries", keep->name, keep->width, keep->height,
         keep->mask.size());
  if (keep->width > 0 && (keep->x < 0 || keep->y < 0 || keep->x + keep->width > width || keep->y + keep->height > height))
    fail("colour tuning: feature '{}' box ({}, {}) {}×{} does not fit the {}×{} exemplar", keep->name, keep->x, keep->y,
         keep->width, keep->height, width, height);
}

bool kept(const FeatureMask* keep, int x, int y) { return keep && keep->contains(x - keep->x, y - keep->y); }

// c' = M c for every coefficient's (r, g, b) triple; `block` = k_l·k_v.
void tuneCoefficients(const Eigen::Matrix3f& m, int block, float* c) {
  for (int j = 0; j < block; ++j) {
    const Eigen::Vector3f v(c[j], c[block + j], c[2 * block + j]);
    const Eigen::Vector3f t = m * v;
    c[j] = t[0], c[block + j] = t[1], c[2 * block + j] = t[2];
  }
}

}  // namespace

void ColourTuning::validate() const {
  if (!std::isfinite(hueDegrees)) fail("colour tuning: hue {} degrees is not finite", hueDegrees);
  if (!std::isfinite(saturation) || saturation < 0) fail("colour tuning: saturation {} must be finite and ≥ 0", saturation);
  if (!std::isfinite(gain) || !(gain > 0)) fail("colour tuning: gain {} must be finite and > 0", gain);
}

Eigen::Matrix3f colourMatrix(const ColourTuning& tuning) {
  tuning.validate();
  if (tuning.isIdentity()) return Eigen::Matrix3f::Identity();
  const double angle = tuning.hueDegrees * std::numbers::pi / 180.0;
  const Eigen::Matrix3d hue = Eigen::AngleAxisd(angle, Eigen::Vector3d::Ones().normalized()).toRotationMatrix();
  // S = 1·wᵀ + s (I − 1·wᵀ): luminance kept, chroma scaled.
  const Eigen::Matrix3d grey = Eigen::Vector3d::Ones() * kLuminanceWeights.cast<double>().transpose();
  const Eigen::Matrix3d saturation = grey + tuning.saturation * (Eigen::Matrix3d::Identity() - grey);
  return (tuning.gain * saturation * hue).cast<float>();
}

ShBtf applyColourTuning(const ShBtf& shbtf, const ColourTuning& tuning, const FeatureMask* keep) {
  const Eigen::Matrix3f m = colourMatrix(tuning);
  const ShBtfShape& shape = shbtf.shape();
  checkKeep(keep, shape.width, shape.height);
  const int layers = shape.layers();
  const int block = shape.lightCoefficients() * shape.viewCoefficients();
  const auto rowBytes = static_cast<std::size_t>(shape.width) * layers;
  const int chunks = (shape.height + kRowsPerChunk - 1) / kRowsPerChunk;

  // Pass 1: the per-layer range of the tuned values (kept texels keep theirs).
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<std::vector<float>> lo(static_cast<std::size_t>(chunks)), hi(static_cast<std::size_t>(chunks));
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < chunks; ++k) {
    std::vector<float> c(static_cast<std::size_t>(layers));
    std::vector<float>& l = lo[static_cast<std::size_t>(k)];
    std::vector<float>& h = hi[static_cast<std::size_t>(k)];
    l.assign(static_cast<std::size_t>(layers), inf);
    h.assign(static_cast<std::size_t>(layers), -inf);
    for (int y = k * kRowsPerChunk; y < std::min(shape.height, (k + 1) * kRowsPerChunk); ++y)
      for (int x = 0; x < shape.width; ++x) {
        if (kept(keep, x, y)) continue;
        shbtf.texelCoefficients(x, y, c.data());
        tuneCoefficients(m, block, c.data());
        for (std::size_t i = 0; i < c.size(); ++i) l[i] = std::min(l[i], c[i]), h[i] = std::max(h[i], c[i]);
      }
  }
  std::vector<float> tunedMin(static_cast<std::size_t>(layers), inf), tunedMax(static_cast<std::size_t>(layers), -inf);
  for (int k = 0; k < chunks; ++k)
    for (std::size_t i = 0; i < tunedMin.size(); ++i) {
      tunedMin[i] = std::min(tunedMin[i], lo[static_cast<std::size_t>(k)][i]);
      tunedMax[i] = std::max(tunedMax[i], hi[static_cast<std::size_t>(k)][i]);
    }

  // The new quantization. `reuse[i]`: layer i keeps the input's scale/offset
  // (a keep mask is given and the tuned values fit in the input's range).
  const int top = (1 << shape.bits) - 1;
  LayerRange range(layers);
  std::vector<std::uint8_t> reuse(static_cast<std::size_t>(layers), 0);
  {
    std::vector<float> a(static_cast<std::size_t>(layers)), b(static_cast<std::size_t>(layers));
    for (std::size_t i = 0; i < a.size(); ++i) {
      const float oldLo = shbtf.offset()[i], oldHi = shbtf.offset()[i] + shbtf.scale()[i] * static_cast<float>(top);
      const bool anyTuned = tunedMin[i] <= tunedMax[i];
      a[i] = anyTuned ? tunedMin[i] : oldLo;
      b[i] = anyTuned ? tunedMax[i] : oldHi;
      if (keep) {
        reuse[i] = !anyTuned || (tunedMin[i] >= oldLo && tunedMax[i] <= oldHi);
        a[i] = std::min(a[i], oldLo), b[i] = std::max(b[i], oldHi);
      }
    }
    range.update(a);
    range.update(b);
  }
  LayerQuantization q = LayerQuantization::fromRange(range, shape.bits);
  for (std::size_t i = 0; i < reuse.size(); ++i)
    if (reuse[i]) q.scale[i] = shbtf.scale()[i], q.offset[i] = shbtf.offset()[i];

  // Pass 2: tune again (cheaper than holding every float) and quantize.
  std::vector<std::uint8_t> data(shbtf.data().size());
  std::int64_t keptTexels = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : keptTexels)
  for (int y = 0; y < shape.height; ++y) {
    std::vector<float> c(static_cast<std::size_t>(layers));
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(layers));
    for (int x = 0; x < shape.width; ++x) {
      const std::size_t at = static_cast<std::size_t>(y) * rowBytes + static_cast<std::size_t>(x) * layers;
      shbtf.texelCoefficients(x, y, c.data());
      const bool keepTexel = kept(keep, x, y);
      keptTexels += keepTexel;
      if (!keepTexel) tuneCoefficients(m, block, c.data());
      q.quantize(c, bytes);
      for (std::size_t i = 0; i < bytes.size(); ++i)
        data[at + i] = keepTexel && reuse[i] ? shbtf.data()[at + i] : bytes[i];
    }
  }

  nlohmann::json metadata = shbtf.metadata();
  if (!metadata.is_object()) metadata = nlohmann::json::object();
  metadata["colour_tuning"] = {{"hue_degrees", tuning.hueDegrees},
                               {"saturation", tuning.saturation},
                               {"gain", tuning.gain},
                               {"kept_texels", keptTexels}};
  return ShBtf(shape, std::move(q.scale), std::move(q.offset), std::move(data), std::move(metadata));
}

ExemplarImage applyColourTuning(const ExemplarImage& image, const ColourTuning& tuning, const FeatureMask* keep) {
  const Eigen::Matrix3f m = colourMatrix(tuning);
  checkKeep(keep, image.width, image.height);
  ExemplarImage out = image;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      if (kept(keep, x, y)) continue;
      float* p = out.rgb.data() + (static_cast<std::size_t>(y) * image.width + x) * 3;
      const Eigen::Vector3f t = m * Eigen::Vector3f(p[0], p[1], p[2]);
      p[0] = t[0], p[1] = t[1], p[2] = t[2];
    }
  return out;
}

double meanChroma(const ExemplarImage& image) {
  const std::size_t n = image.rgb.size() / 3;
  if (n == 0) return 0;
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d c(image.rgb[3 * i], image.rgb[3 * i + 1], image.rgb[3 * i + 2]);
    sum += (c - Eigen::Vector3d::Constant(c.mean())).norm();
  }
  return sum / static_cast<double>(n);
}

}  // namespace btf::engine
