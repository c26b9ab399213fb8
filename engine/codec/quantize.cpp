#include "engine/codec/quantize.h"

#include "engine/util/error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace btf::engine {

LayerRange::LayerRange(int layers)
    : min_(static_cast<std::size_t>(layers), std::numeric_limits<float>::infinity()),
      max_(static_cast<std::size_t>(layers), -std::numeric_limits<float>::infinity()) {}

void LayerRange::update(std::span<const float> values) {
  const std::size_t layers = min_.size();
  BTF_CHECK(values.size() % layers == 0);
  for (std::size_t t = 0; t < values.size(); t += layers) {
    for (std::size_t i = 0; i < layers; ++i) {
      const float v = values[t + i];
      if (!std::isfinite(v)) fail("SH coefficient {} is not finite ({}): the fit diverged", i, v);
      min_[i] = std::min(min_[i], v);
      max_[i] = std::max(max_[i], v);
    }
  }
}

LayerQuantization LayerQuantization::fromRange(const LayerRange& range, int bits) {
  BTF_CHECK(bits >= 1 && bits <= 8);
  LayerQuantization q;
  q.bits = bits;
  const float levels = static_cast<float>((1 << bits) - 1);
  for (int i = 0; i < range.layers(); ++i) {
    const float lo = range.min()[static_cast<std::size_t>(i)];
    const float hi = range.max()[static_cast<std::size_t>(i)];
    const bool empty = !(hi >= lo);  // no texel seen
    q.offset.push_back(empty ? 0.0f : lo);
    q.scale.push_back(empty ? 0.0f : (hi - lo) / levels);
  }
  return q;
}

void LayerQuantization::quantize(std::span<const float> values, std::span<std::uint8_t> out) const {
  const std::size_t layers = scale.size();
  BTF_CHECK(values.size() == out.size() && values.size() % layers == 0);
  const long top = (1L << bits) - 1;
  for (std::size_t t = 0; t < values.size(); t += layers) {
    for (std::size_t i = 0; i < layers; ++i) {
      long level = 0;
      if (scale[i] > 0) level = std::clamp(std::lround((values[t + i] - offset[i]) / scale[i]), 0L, top);
      out[t + i] = static_cast<std::uint8_t>(level);
    }
  }
}

void LayerQuantization::dequantize(std::span<const std::uint8_t> q, std::span<float> out) const {
  const std::size_t layers = scale.size();
  BTF_CHECK(q.size() == out.size() && q.size() % layers == 0);
  for (std::size_t t = 0; t < q.size(); t += layers)
    for (std::size_t i = 0; i < layers; ++i) out[t + i] = offset[i] + scale[i] * q[t + i];
}

}  // namespace btf::engine
