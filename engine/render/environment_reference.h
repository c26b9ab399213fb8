#pragma once
// Monte Carlo reference for environment lighting (issue #5, environment
// accuracy acceptance): per pixel the integral
//
//   L_o = ∫ f(l, v) L(l) V(l) dl  ≈  (1/N) Σ_s f(l_s, v) L(l_s) V(l_s) / p(l_s)
//
// with f reconstructed from the same SH BTF as the renderers (btf_shading.h:
// c(v) of the pixel's texel, f = y(l)·c(v), cosine included, 0 below the tile
// horizon), L the FULL environment map as the piecewise-constant function of
// its pixels (with the light's scale and rotation, scene_data.h) — not its SH
// projection nor its sampled lights — and V an Embree shadow ray
// (shadowOrigin of cpu_renderer.h) when shadows are asked for, else 1.
//
// Sampling: environments such as grace.hdr or the sky's sun put most of the
// energy in a few pixels, which uniform hemisphere samples would miss, so
// directions are drawn by environment importance: pixel q with probability
// P_q ∝ max(luminance_q, 1e-3 · mean luminance) · Ω_q (every pixel has P_q >
// 0: unbiased), then uniformly in solid angle inside the pixel (x + ξ, cos θ
// uniform over the row), p(l) = P_q / Ω_q. The N draws are stratified in the
// CDF (u_s = (s + ξ_s)/N). Deterministic: the jitter of pixel (x, y) comes
// from (seed, x, y) only.
//
// Cost: N BTF evaluations (and up to N shadow rays) per evaluated pixel, so
// a bench evaluates a subset: the pixels with x % stride == 0 and y % stride == 0.
#include "engine/image/image.h"
#include "engine/render/camera.h"
#include "engine/render/scene_data.h"

#include <cstdint>
#include <vector>

namespace btf::engine {

struct EnvironmentReferenceOptions {
  int samplesPerPixel = 4096;
  int pixelStride = 1;         // evaluate every stride-th pixel in x and y
  bool shadows = false;        // macroscale visibility by Embree shadow rays
  std::uint64_t seed = 1;
  bool quiet = true;
};

struct EnvironmentReference {
  Image radiance;                       // linear RGB; 0 where not evaluated
  std::vector<std::uint8_t> evaluated;  // 1: covered pixel on the stride grid
  int samplesPerPixel = 0;
  std::uint64_t shadowRays = 0;
  double seconds = 0;
};

// Reference for the environment of scene light `sceneLight` (an environment
// light; btf::Error otherwise) seen through `camera`.
EnvironmentReference renderEnvironmentReference(const SceneData& data, int sceneLight, const CameraView& camera,
                                                const EnvironmentReferenceOptions& options = {});

// sqrt(Σ |a − r|² / Σ |r|²) over the reference's evaluated pixels, all three
// channels (relative RMSE). Precondition: same size; btf::Error otherwise or
// when no pixel was evaluated.
double relativeRmse(const Image& image, const EnvironmentReference& reference);

}  // namespace btf::engine
