#pragma once
// Colour tuning of a BTF applied directly to its SH coefficients (issue #7,
// after paper §3.3's user control of the tiles' look). A BTF texel is linear in
// its coefficients: f(l, v) = y(l)ᵀ C_ch y(v) per channel ch (paper §3.1), so a
// 3×3 linear map M of the RGB triple of every coefficient (C'_r,g,b = M ·
// (C_r, C_g, C_b) entry by entry) changes every reconstructed colour by the same
// M, for every light and view: f' = M f. The tuning is therefore exact up to
// the 8-bit requantization, and needs no resampling of the BTF.
#include "engine/codec/shbtf.h"
#include "engine/edit/exemplar_view.h"
#include "engine/synth/feature_mask.h"

#include <Eigen/Core>

namespace btf::engine {

struct ColourTuning {
  double hueDegrees = 0;  // rotation about the grey axis, degrees (120 maps red to green)
  double saturation = 1;  // chroma scale about the luminance, ≥ 0 (0 = grey)
  double gain = 1;        // overall linear scale, > 0
  bool operator==(const ColourTuning&) const = default;
  bool isIdentity() const { return hueDegrees == 0 && saturation == 1 && gain == 1; }
  // Throws btf::Error naming the field when a value is out of range or not finite.
  void validate() const;
};

// M = gain · S · H in linear RGB:
//   H: rotation by hueDegrees about the grey axis (1, 1, 1)/√3 (Rodrigues), so
//      grey stays grey and 120° permutes R → G → B exactly;
//   S: c ↦ Y(c)·1 + saturation·(c − Y(c)·1), Y = kLuminanceWeights · c
//      (exemplar_view.h): the chroma scaled about the luminance, which S
//      keeps exactly.
// The identity for the default tuning.
Eigen::Matrix3f colourMatrix(const ColourTuning& tuning);

// Every texel outside `keep` (nullptr: every texel) gets M applied to the RGB
// triple of each of its SH coefficients; texels inside `keep` (a feature of
// this exemplar: box in its texels) keep their coefficients. The result is
// requantized to the input's bits with fresh per-layer ranges:
//  - without `keep`: the range of the tuned values, as compression does;
//  - with `keep`: the union of the input's layer range and the tuned values'
//    range, so a layer whose tuned values fit in the old range keeps its
//    scale/offset and the kept texels keep their exact bytes; elsewhere kept
//    texels move by at most half a new quantization step.
// Metadata gains "colour_tuning" {hue_degrees, saturation, gain, kept_texels}
// (replacing the entry of an earlier tuning).
// Throws btf::Error when the tuning is invalid or `keep`'s box does not fit.
ShBtf applyColourTuning(const ShBtf& shbtf, const ColourTuning& tuning, const FeatureMask* keep = nullptr);

// The preview of the same tuning on a rendering of the exemplar: M applied to
// every pixel outside `keep`. Equals renderExemplar(applyColourTuning(...))
// up to the requantization (the BTF is linear in its coefficients), at the
// cost of 9 multiply-adds per pixel: what a GUI slider should call.
ExemplarImage applyColourTuning(const ExemplarImage& image, const ColourTuning& tuning,
                                const FeatureMask* keep = nullptr);

// Mean over texels of the distance of the colour from the grey axis,
// ‖c − mean(c_r, c_g, c_b)·1‖₂ (linear RGB), for before/after summaries.
double meanChroma(const ExemplarImage& image);

}  // namespace btf::engine
