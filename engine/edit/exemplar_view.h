#pragma once
// What the user looks at while segmenting features (paper §3.3, Fig. 7): the
// SH exemplar reconstructed for one (light, view) pair, f(l, v) = y(l)ᵀ C y(v)
// per channel (paper §3.1), as linear RGB floats. No 8-bit step in between, so
// segmentation sees the radiance the BTF holds, not a tone-mapped picture.
#include "engine/image/image.h"

#include <Eigen/Core>

#include <vector>

namespace btf::engine {

class ShBtf;

// Rec. 709 luminance weights of linear RGB (sum 1): Y = kLuminanceWeights · c.
inline const Eigen::Vector3f kLuminanceWeights{0.2126f, 0.7152f, 0.0722f};

// Linear radiance (the BTF value, DESIGN.md: unit irradiance perpendicular to
// l, cosine included), row-major from the top row, 3 floats per texel.
// Texel (x, y) is exemplar texel (x, y) of the UNTURNED exemplar, the frame
// FeatureMask boxes live in.
struct ExemplarImage {
  int width = 0, height = 0;
  std::vector<float> rgb;
  Eigen::Vector3f at(int x, int y) const {
    const float* p = rgb.data() + (static_cast<std::size_t>(y) * width + x) * 3;
    return {p[0], p[1], p[2]};
  }
};

// Reconstruction of every texel for unit `light` and `view` vectors in the tile
// frame (z = normal, x = tile u). A direction at or below the horizon
// (z ≤ 0) gives a black image, as `btftile decode` does. Equals
// ShBtf::evaluate per texel up to float rounding. The SH basis is evaluated
// once; texels run in parallel (OpenMP) and the result does not depend on the
// thread count. Cost: one multiply-add per coefficient byte (128², 5×5 bands:
// 28 ms measured on a loaded 2-core machine), cheap enough per slider move.
ExemplarImage renderExemplar(const ShBtf& shbtf, const Eigen::Vector3d& light, const Eigen::Vector3d& view);

// The same pixels as an engine::Image, for writeImage() (PNG: sRGB-encoded).
Image toImage(const ExemplarImage& image);

}  // namespace btf::engine
