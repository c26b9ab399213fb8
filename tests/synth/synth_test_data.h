#pragma once
// Small deterministic inputs shared by the synth tests.
#include "engine/synth/exemplar.h"
#include "engine/synth/patch_search.h"

#include <vector>

namespace btf::engine {

// Uniform in [0, 1), a pure function of (seed, index).
inline float unitRandom(std::uint64_t seed, std::uint64_t index) {
  return static_cast<float>(mixSeed(seed, index) >> 40) / static_cast<float>(1ULL << 24);
}

// Independent random coefficients per texel: every patch is unique.
inline Exemplar noiseExemplar(int width, int height, int dims, std::uint64_t seed) {
  std::vector<float> data(static_cast<std::size_t>(width) * height * dims);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = unitRandom(seed, i);
  return Exemplar::fromData(width, height, dims, std::move(data));
}

// Texel (x, y) holds motif (x mod px, y mod py): a periodic texture.
inline Exemplar periodicExemplar(int width, int height, int dims, int px, int py, std::uint64_t seed) {
  std::vector<float> data(static_cast<std::size_t>(width) * height * dims);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int d = 0; d < dims; ++d)
        data[(static_cast<std::size_t>(y) * width + x) * dims + d] =
            unitRandom(seed, static_cast<std::uint64_t>(((y % py) * px + x % px) * dims + d));
  return Exemplar::fromData(width, height, dims, std::move(data));
}

}  // namespace btf::engine
