#pragma once
// Synthetic BTFs with exact ground truth at any (light, view) pair.
//
// Model (all lengths in texel units, local frame of DESIGN.md, z up):
//  - A non-periodic height field h: texel (i, j) has its centre at
//    (i + 0.5, j + 0.5); h between centres is bilinear, clamped at the borders
//    (edge extension, no wrap). |h| ≤ kMaxSyntheticHeight; z = 0 is the
//    reference plane the "camera" is rectified to (presets centre h on 0).
//  - Per texel: diffuse albedo ρ_d (RGB), glossy weight k_s, Blinn–Phong
//    exponent e, and the normal of the central-difference gradient of h.
//  - Parallax and masking: texel (x, y) seen from view v shows the first
//    point where the ray (x+0.5, y+0.5, 0) + s·v, s decreasing from above the
//    highest point, meets the height field (marched in ≤ 0.3-texel steps, then
//    bisected). Material and normal there are bilinear in the 4 nearest texel
//    centres (normal renormalised).
//  - Self-shadowing: V(i, j, l) ∈ {0, 1} is marched from texel centre (i, j) at
//    its height toward l; the shadowing S at a hit point is the bilinear
//    interpolation of V over the same 4 texel centres. (So renderRows can
//    cache V per (texel, light) and evaluate() stays exact: it marches the 4
//    neighbours for its light.)
//  - Value (linear RGB, radiance toward v under unit irradiance perpendicular
//    to l, so the cosine is included, per DESIGN.md):
//      f = (ρ_d/π + k_s (e+8)/(8π) max(0, n·ĥ)^e) · max(0, n·l) · S,
//    ĥ = normalize(l + v), n the hit normal; the lobe is cut to 0 where
//    (n·ĥ)^e < 1e-6 (saves the pow for most pairs at high e). On a flat patch this is the BRDF
//    times cos θ_l of the macro normal. f = 0 when l_z ≤ 0 or v_z ≤ 0.
#include "engine/btf/btf_source.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace btf::engine {

inline constexpr float kMaxSyntheticHeight = 4.0f;  // texels
inline constexpr int kMinSyntheticSize = 8;
inline constexpr int kMaxSyntheticSize = 4096;

// Per-texel surface description; index y * size + x.
struct SurfaceMaps {
  int size = 0;
  std::vector<float> height;            // texel units, mean ≈ 0
  std::vector<Eigen::Vector3f> albedo;  // diffuse reflectance, [0, 1]
  std::vector<float> specular;          // glossy weight k_s, [0, 1]
  std::vector<float> exponent;          // Blinn–Phong exponent, ≥ 1
};

// Preset names: wrinkles, holes, reactdiffuse, floortile, specular.
std::vector<std::string> syntheticPresetNames();
// The spec with every default filled in (preset, size, seed and the preset's
// parameters). Throws btf::Error for an unknown preset or key, a wrong type,
// or a value out of range (the message names the key and the allowed range).
nlohmann::json completeSyntheticSpec(const nlohmann::json& spec);
// Builds the maps of a complete spec (synthetic_presets.cpp). Deterministic.
SurfaceMaps buildSurfaceMaps(const nlohmann::json& completeSpec);

// Visibility rows kept between consecutive renderRows calls (row blocks
// overlap in the shadow rows they need). Not thread-safe; one per caller.
class SyntheticRenderCache {
public:
  SyntheticRenderCache() = default;

private:
  friend class SyntheticBtf;
  std::vector<Eigen::Vector3f> lights_;
  int row0_ = 0, row1_ = 0;
  std::vector<float> visibility_;  // [(row - row0) * size + x] * L + l
};

class SyntheticBtf {
public:
  // Throws btf::Error (see completeSyntheticSpec).
  static std::shared_ptr<const SyntheticBtf> fromSpec(const nlohmann::json& spec);

  nlohmann::json spec() const { return spec_; }  // complete: rebuilds the same BTF
  int size() const { return maps_.size; }
  const SurfaceMaps& maps() const { return maps_; }

  // Exact value at texel (x, y) for unit vectors `light`, `view` (local frame).
  // Precondition: 0 ≤ x, y < size().
  Eigen::Vector3f evaluate(int x, int y, const Eigen::Vector3d& light, const Eigen::Vector3d& view) const;

  // Rows [y0, y1) for every (light, view) of the sets, in the readRows layout
  // (see BtfSource); the same values as evaluate(). Parallel (OpenMP) and
  // deterministic. `cache` (optional) reuses shadow rows across calls.
  void renderRows(int y0, int y1, const DirectionSet& lights, const DirectionSet& views, float* out,
                  SyntheticRenderCache* cache = nullptr) const;

  // Where texel (x, y) seen from `view` meets the surface: (x, y) texel
  // coordinates (centres at i + 0.5) and height z. Exposed for tests/tools.
  Eigen::Vector3f viewHit(int x, int y, const Eigen::Vector3d& view) const;
  // Bilinear height at texel coordinates (px, py), clamped at the borders.
  float heightAt(float px, float py) const;
  // 1 if texel centre (i, j) sees the distant light `light`, else 0.
  float visibility(int i, int j, const Eigen::Vector3f& light) const;

private:
  struct Footprint {
    int index[4];
    float weight[4];
  };
  struct Material {
    Eigen::Vector3f albedo;
    float specular, exponent;
    float cosCutoff;  // below this n·ĥ the lobe is < kLobeCutoff of its peak: taken as 0
    Eigen::Vector3f normal;
  };

  SyntheticBtf(nlohmann::json spec, SurfaceMaps maps);
  Eigen::Vector2f traceView(int x, int y, const Eigen::Vector3f& view) const;
  Footprint footprint(float px, float py) const;
  Material material(const Footprint& f) const;
  static Eigen::Vector3f halfVector(const Eigen::Vector3f& l, const Eigen::Vector3f& v);
  static Eigen::Vector3f shade(const Material& m, float shadow, const Eigen::Vector3f& l,
                               const Eigen::Vector3f& h);
  void updateVisibility(int row0, int row1, const std::vector<Eigen::Vector3f>& lights,
                        SyntheticRenderCache& cache) const;

  nlohmann::json spec_;
  SurfaceMaps maps_;
  std::vector<Eigen::Vector3f> normals_;
  float top_ = 0, bottom_ = 0;  // height range, slightly widened
};

// A SyntheticBtf sampled at fixed direction sets, as a BtfSource (so the
// generator writes through the same writers as any input).
class SyntheticSource final : public BtfSource {
public:
  SyntheticSource(std::shared_ptr<const SyntheticBtf> model, DirectionSet lights, DirectionSet views);

  int width() const override { return model_->size(); }
  int height() const override { return model_->size(); }
  const DirectionSet& lights() const override { return lights_; }
  const DirectionSet& views() const override { return views_; }
  // Sequential calls with increasing rows reuse shadow rows (guarded by a mutex).
  void readRows(int y0, int y1, float* out) const override;
  std::string description() const override;
  std::shared_ptr<const SyntheticBtf> synthetic() const override { return model_; }
  nlohmann::json info() const override;

private:
  std::shared_ptr<const SyntheticBtf> model_;
  DirectionSet lights_, views_;
  mutable std::mutex cacheMutex_;
  mutable SyntheticRenderCache cache_;
};

}  // namespace btf::engine
