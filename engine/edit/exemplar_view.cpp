// Exemplar renderings for feature segmentation (paper §3.3): the SH-BTF
// reconstruction of paper §3.1, f = y(l)ᵀ C y(v) per channel, with the basis
// evaluated once per image and folded into per-layer weights of the quantized
// bytes (tested against ShBtf::evaluate, the path `btftile decode` takes).
#include "engine/edit/exemplar_view.h"

#include "engine/codec/shbtf.h"
#include "engine/sh/basis.h"

#include <cstdint>
#include <vector>

namespace btf::engine {
namespace {

// Σ_j w_j q_j in eight partial sums of a fixed order: vectorizable without
// -ffast-math, and the same result on every run and thread count.
float dot(const float* w, const std::uint8_t* q, int n) {
  float partial[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int j = 0;
  for (; j + 8 <= n; j += 8)
    for (int k = 0; k < 8; ++k) partial[k] += w[j + k] * static_cast<float>(q[j + k]);
  float sum = 0;
  for (; j < n; ++j) sum += w[j] * static_cast<float>(q[j]);
  for (float p : partial) sum += p;
  return sum;
}

}  // namespace

ExemplarImage renderExemplar(const ShBtf& shbtf, const Eigen::Vector3d& light, const Eigen::Vector3d& view) {
  const ShBtfShape& shape = shbtf.shape();
  ExemplarImage image;
  image.width = shape.width;
  image.height = shape.height;
  image.rgb.assign(static_cast<std::size_t>(shape.texels()) * 3, 0.0f);
  if (light.z() <= 0 || view.z() <= 0) return image;  // below the horizon: black
  const Eigen::VectorXd yl = evalSh(shape.lightBands, light.normalized());
  const Eigen::VectorXd yv = evalSh(shape.viewBands, view.normalized());
  // f_ch = Σ_j y_l[j_l] y_v[j_v] (offset_j + scale_j q_j) over the layers j of
  // channel ch: the same sum as reconstructChannel() on dequantized values,
  // regrouped into one weight per layer and a constant per channel, so a texel
  // costs one multiply-add per byte.
  const int kl = shape.lightCoefficients(), kv = shape.viewCoefficients(), block = kl * kv;
  std::vector<float> weight(static_cast<std::size_t>(shape.layers()));
  double constant[3] = {0, 0, 0};
  for (int ch = 0; ch < 3; ++ch)
    for (int jl = 0; jl < kl; ++jl)
      for (int jv = 0; jv < kv; ++jv) {
        const auto j = static_cast<std::size_t>(ch * block + jl * kv + jv);
        const double y = yl[jl] * yv[jv];
        weight[j] = static_cast<float>(y * shbtf.scale()[j]);
        constant[ch] += y * shbtf.offset()[j];
      }
  const std::uint8_t* data = shbtf.data().data();
  const auto layers = static_cast<std::size_t>(shape.layers());
#pragma omp parallel for schedule(static)
  for (int y = 0; y < shape.height; ++y)
    for (int x = 0; x < shape.width; ++x) {
      const std::size_t texel = static_cast<std::size_t>(y) * shape.width + x;
      const std::uint8_t* q = data + texel * layers;
      for (int ch = 0; ch < 3; ++ch) {
        const std::uint8_t* qc = q + static_cast<std::size_t>(ch) * block;
        const float* w = weight.data() + static_cast<std::size_t>(ch) * block;
        image.rgb[texel * 3 + static_cast<std::size_t>(ch)] = static_cast<float>(constant[ch] + dot(w, qc, block));
      }
    }
  return image;
}

Image toImage(const ExemplarImage& image) {
  Image out(image.width, image.height);
  out.rgb = image.rgb;
  return out;
}

}  // namespace btf::engine
