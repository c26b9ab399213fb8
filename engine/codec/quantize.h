#pragma once
// Uniform quantization per coefficient layer (paper §3.1): each layer gets
//   scale = (max - min) / (2^bits - 1),  offset = min,
// over all texels, and q = round((v - offset) / scale). A constant layer gets
// scale 0 and q = 0 (its value is the offset, exactly).
#include <cstdint>
#include <span>
#include <vector>

namespace btf::engine {

class LayerRange {
public:
  explicit LayerRange(int layers);
  // `texels` runs of `layers` floats.
  void update(std::span<const float> values);
  int layers() const { return static_cast<int>(min_.size()); }
  const std::vector<float>& min() const { return min_; }
  const std::vector<float>& max() const { return max_; }

private:
  std::vector<float> min_, max_;
};

struct LayerQuantization {
  int bits = 8;
  std::vector<float> scale, offset;
  static LayerQuantization fromRange(const LayerRange& range, int bits);
  int layers() const { return static_cast<int>(scale.size()); }
  // values: runs of layers() floats; out: as many bytes.
  void quantize(std::span<const float> values, std::span<std::uint8_t> out) const;
  void dequantize(std::span<const std::uint8_t> q, std::span<float> out) const;
};

}  // namespace btf::engine
