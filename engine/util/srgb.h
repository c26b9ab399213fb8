#pragma once
// The exact sRGB transfer functions (IEC 61966-2-1), used to decode 8-bit
// inputs to linear and to encode 8-bit outputs. Values are relative, [0, 1].
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace btf::engine {

// sRGB EOTF: encoded value e ∈ [0, 1] -> linear.
inline double srgbToLinear(double e) {
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

// Inverse EOTF: linear ∈ [0, 1] (clamped) -> encoded.
inline double linearToSrgb(double linear) {
  const double v = std::clamp(linear, 0.0, 1.0);
  return v <= 0.0031308 ? v * 12.92 : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

// Linear value of each 8-bit code: srgbToLinear(code / 255).
inline const std::array<float, 256>& srgbDecodeTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = static_cast<float>(srgbToLinear(i / 255.0));
    return t;
  }();
  return table;
}

// Nearest 8-bit code of linear value `linear` (clamped to [0, 1]). Rounds in
// the encoded domain (code k covers encoded values [k−½, k+½)/255), so the
// decoding error is at most half a code step. No pow per sample: code
// boundaries mapped to linear are at least 3e-4 apart, so a 4096-bin table
// gives the code at a bin's start and one comparison finishes the job.
class Srgb8Encoder {
public:
  static const Srgb8Encoder& instance() {
    static const Srgb8Encoder encoder;
    return encoder;
  }
  std::uint8_t operator()(float linear) const {
    if (!(linear > 0)) return 0;  // also NaN
    if (linear >= 1) return 255;
    const int bin = static_cast<int>(linear * kBins);
    int code = start_[bin];
    if (code < 255 && linear >= bounds_[code]) ++code;
    return static_cast<std::uint8_t>(code);
  }

private:
  static constexpr int kBins = 4096;
  Srgb8Encoder() {
    for (int k = 0; k < 255; ++k) bounds_[k] = static_cast<float>(srgbToLinear((k + 0.5) / 255.0));
    for (int b = 0; b < kBins; ++b) {
      const float lo = static_cast<float>(b) / kBins;
      start_[b] = static_cast<std::uint8_t>(std::upper_bound(bounds_.begin(), bounds_.end(), lo) - bounds_.begin());
    }
  }
  std::array<float, 255> bounds_{};
  std::array<std::uint8_t, kBins> start_{};
};

inline std::uint8_t encodeSrgb8(float linear) { return Srgb8Encoder::instance()(linear); }

}  // namespace btf::engine
