// Rendering of synthetic BTFs: view-ray marching (parallax, masking),
// light marching (self-shadowing) and the Blinn–Phong shading of synthetic.h.
#include "engine/btf/synthetic.h"

#include "engine/util/error.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace btf::engine {
namespace {

// March step: at most this far (texels) along the dominant axis per step.
constexpr float kMarchStep = 0.3f;
constexpr int kBisections = 12;
// Occluders must rise this far above the light ray to count: keeps the
// bilinear surface (curved along diagonals) from shadowing itself.
constexpr float kShadowBias = 0.03f;
constexpr float kLobeCutoff = 1e-6f;
constexpr float kInvPi = static_cast<float>(1.0 / std::numbers::pi);

std::vector<Eigen::Vector3f> floatVectors(const DirectionSet& set) {
  std::vector<Eigen::Vector3f> v;
  v.reserve(set.size());
  for (const auto& d : set.vectors()) v.push_back(d.cast<float>());
  return v;
}

}  // namespace

std::shared_ptr<const SyntheticBtf> SyntheticBtf::fromSpec(const nlohmann::json& spec) {
  nlohmann::json complete = completeSyntheticSpec(spec);
  SurfaceMaps maps = buildSurfaceMaps(complete);
  return std::shared_ptr<const SyntheticBtf>(new SyntheticBtf(std::move(complete), std::move(maps)));
}

SyntheticBtf::SyntheticBtf(nlohmann::json spec, SurfaceMaps maps) : spec_(std::move(spec)), maps_(std::move(maps)) {
  const int n = maps_.size;
  BTF_CHECK(n >= 2 && maps_.height.size() == static_cast<std::size_t>(n) * n);
  const auto& h = maps_.height;
  normals_.resize(h.size());
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int xm = std::max(x - 1, 0), xp = std::min(x + 1, n - 1);
      const int ym = std::max(y - 1, 0), yp = std::min(y + 1, n - 1);
      const float dx = (h[y * n + xp] - h[y * n + xm]) / static_cast<float>(xp - xm);
      const float dy = (h[yp * n + x] - h[ym * n + x]) / static_cast<float>(yp - ym);
      normals_[y * n + x] = Eigen::Vector3f(-dx, -dy, 1.0f).normalized();
    }
  const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
  top_ = *hi + 1e-3f;
  bottom_ = *lo - 1e-3f;
}

SyntheticBtf::Footprint SyntheticBtf::footprint(float px, float py) const {
  const int n = maps_.size;
  const float u = std::clamp(px - 0.5f, 0.0f, static_cast<float>(n - 1));
  const float v = std::clamp(py - 0.5f, 0.0f, static_cast<float>(n - 1));
  const int i0 = std::min(static_cast<int>(u), n - 2), j0 = std::min(static_cast<int>(v), n - 2);
  const float fu = u - static_cast<float>(i0), fv = v - static_cast<float>(j0);
  const int base = j0 * n + i0;
  return {{base, base + 1, base + n, base + n + 1},
          {(1 - fu) * (1 - fv), fu * (1 - fv), (1 - fu) * fv, fu * fv}};
}

float SyntheticBtf::heightAt(float px, float py) const {
  const Footprint f = footprint(px, py);
  const auto& h = maps_.height;
  return f.weight[0] * h[f.index[0]] + f.weight[1] * h[f.index[1]] + f.weight[2] * h[f.index[2]] +
         f.weight[3] * h[f.index[3]];
}

SyntheticBtf::Material SyntheticBtf::material(const Footprint& f) const {
  Material m{Eigen::Vector3f::Zero(), 0, 0, 0, Eigen::Vector3f::Zero()};
  for (int k = 0; k < 4; ++k) {
    const float w = f.weight[k];
    m.albedo += w * maps_.albedo[f.index[k]];
    m.specular += w * maps_.specular[f.index[k]];
    m.exponent += w * maps_.exponent[f.index[k]];
    m.normal += w * normals_[f.index[k]];
  }
  m.normal.normalize();
  m.cosCutoff = std::pow(kLobeCutoff, 1.0f / m.exponent);
  return m;
}

Eigen::Vector2f SyntheticBtf::traceView(int x, int y, const Eigen::Vector3f& view) const {
  const Eigen::Vector2f p0(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
  if (view.z() <= 0) return p0;
  const Eigen::Vector2f d(view.x(), view.y());
  const float ds = kMarchStep / std::max(d.norm(), view.z());
  const float sTop = top_ / view.z(), sBottom = bottom_ / view.z();
  auto below = [&](float s) {
    const Eigen::Vector2f p = p0 + s * d;
    return s * view.z() <= heightAt(p.x(), p.y());
  };
  // Above the top every ray is free; step down until the ray is under the surface.
  float above = sTop, s = sTop;
  if (!below(sTop)) {
    for (;;) {
      s = std::max(above - ds, sBottom);
      if (below(s) || s <= sBottom) break;
      above = s;
    }
    for (int k = 0; k < kBisections; ++k) {
      const float mid = 0.5f * (above + s);
      if (below(mid)) s = mid;
      else above = mid;
    }
    s = 0.5f * (above + s);
  }
  return p0 + s * d;
}

Eigen::Vector3f SyntheticBtf::viewHit(int x, int y, const Eigen::Vector3d& view) const {
  const Eigen::Vector2f p = traceView(x, y, view.cast<float>());
  return {p.x(), p.y(), heightAt(p.x(), p.y())};
}

float SyntheticBtf::visibility(int i, int j, const Eigen::Vector3f& l) const {
  if (l.z() <= 0) return 0;
  const Eigen::Vector2f d(l.x(), l.y());
  const float horizontal = d.norm();
  if (horizontal < 1e-6f) return 1;  // straight up: nothing lies above a point
  const Eigen::Vector2f c(static_cast<float>(i) + 0.5f, static_cast<float>(j) + 0.5f);
  const float z0 = maps_.height[static_cast<std::size_t>(j) * maps_.size + i];
  const float dt = kMarchStep / std::max(horizontal, l.z());
  for (int k = 1;; ++k) {
    const float t = dt * static_cast<float>(k);
    const float z = z0 + t * l.z();
    if (z >= top_) return 1;
    const Eigen::Vector2f p = c + t * d;
    if (heightAt(p.x(), p.y()) > z + kShadowBias) return 0;
  }
}

Eigen::Vector3f SyntheticBtf::halfVector(const Eigen::Vector3f& l, const Eigen::Vector3f& v) {
  return (l + v).normalized();
}

Eigen::Vector3f SyntheticBtf::shade(const Material& m, float shadow, const Eigen::Vector3f& l,
                                    const Eigen::Vector3f& h) {
  const float cosLight = m.normal.dot(l);
  if (cosLight <= 0 || shadow <= 0) return Eigen::Vector3f::Zero();
  const float cosHalf = m.normal.dot(h);
  const float glossy = cosHalf > m.cosCutoff ? m.specular * (m.exponent + 8.0f) * (0.125f * kInvPi) *
                                         std::pow(cosHalf, m.exponent)
                                   : 0.0f;
  return (m.albedo * kInvPi + Eigen::Vector3f::Constant(glossy)) * (cosLight * shadow);
}

Eigen::Vector3f SyntheticBtf::evaluate(int x, int y, const Eigen::Vector3d& light, const Eigen::Vector3d& view) const {
  BTF_CHECK(0 <= x && x < size() && 0 <= y && y < size());
  const Eigen::Vector3f l = light.cast<float>(), v = view.cast<float>();
  if (l.z() <= 0 || v.z() <= 0) return Eigen::Vector3f::Zero();
  const Eigen::Vector2f hit = traceView(x, y, v);
  const Footprint f = footprint(hit.x(), hit.y());
  const int n = maps_.size;
  float shadow = 0;
  for (int k = 0; k < 4; ++k) shadow += f.weight[k] * visibility(f.index[k] % n, f.index[k] / n, l);
  return shade(material(f), shadow, l, halfVector(l, v));
}

void SyntheticBtf::updateVisibility(int row0, int row1, const std::vector<Eigen::Vector3f>& lights,
                                    SyntheticRenderCache& cache) const {
  const int n = maps_.size;
  const std::size_t nl = lights.size();
  const std::size_t rowFloats = static_cast<std::size_t>(n) * nl;
  const bool sameLights = cache.lights_ == lights;
  std::vector<float> rows(static_cast<std::size_t>(row1 - row0) * rowFloats);
  std::vector<int> missing;
  for (int j = row0; j < row1; ++j) {
    if (sameLights && j >= cache.row0_ && j < cache.row1_)
      std::copy_n(cache.visibility_.begin() + static_cast<std::ptrdiff_t>((j - cache.row0_) * rowFloats), rowFloats,
                  rows.begin() + static_cast<std::ptrdiff_t>((j - row0) * rowFloats));
    else
      missing.push_back(j);
  }
  const std::int64_t work = static_cast<std::int64_t>(missing.size()) * n;
#pragma omp parallel for schedule(dynamic, 16)
  for (std::int64_t w = 0; w < work; ++w) {
    const int j = missing[static_cast<std::size_t>(w / n)];
    const int i = static_cast<int>(w % n);
    float* dst = rows.data() + (static_cast<std::size_t>(j - row0) * n + i) * nl;
    for (std::size_t l = 0; l < nl; ++l) dst[l] = visibility(i, j, lights[l]);
  }
  cache.lights_ = lights;
  cache.row0_ = row0;
  cache.row1_ = row1;
  cache.visibility_ = std::move(rows);
}

void SyntheticBtf::renderRows(int y0, int y1, const DirectionSet& lightSet, const DirectionSet& viewSet,
                              float* out, SyntheticRenderCache* cache) const {
  const int n = maps_.size;
  BTF_CHECK(0 <= y0 && y0 <= y1 && y1 <= n);
  if (y0 == y1) return;
  const auto lights = floatVectors(lightSet);
  const auto views = floatVectors(viewSet);
  const std::size_t nl = lights.size(), nv = views.size();
  const std::int64_t texels = static_cast<std::int64_t>(y1 - y0) * n;

  // 1. View-ray hits per (texel, view), and the texel rows their shadows need.
  std::vector<Footprint> hits(static_cast<std::size_t>(texels) * nv);
  int rowLo = y0, rowHi = y1;
#pragma omp parallel for schedule(dynamic, 16) reduction(min : rowLo) reduction(max : rowHi)
  for (std::int64_t t = 0; t < texels; ++t) {
    const int x = static_cast<int>(t % n), y = y0 + static_cast<int>(t / n);
    for (std::size_t v = 0; v < nv; ++v) {
      const Eigen::Vector2f p = traceView(x, y, views[v]);
      const Footprint f = footprint(p.x(), p.y());
      hits[static_cast<std::size_t>(t) * nv + v] = f;
      rowLo = std::min(rowLo, f.index[0] / n);
      rowHi = std::max(rowHi, f.index[3] / n + 1);
    }
  }

  // 2. Visibility of every light from the texel centres those hits touch.
  SyntheticRenderCache local;
  SyntheticRenderCache& vis = cache ? *cache : local;
  updateVisibility(rowLo, rowHi, lights, vis);

  std::vector<Eigen::Vector3f> halves(nv * nl);
  for (std::size_t v = 0; v < nv; ++v)
    for (std::size_t l = 0; l < nl; ++l) halves[v * nl + l] = halfVector(lights[l], views[v]);

  // 3. Shade. Same footprint, visibility sum order and shade() as evaluate().
  const std::size_t column = nv * nl;  // floats per (texel, channel)
  const std::size_t visOffset = static_cast<std::size_t>(vis.row0_) * n;
#pragma omp parallel for schedule(dynamic, 4)
  for (std::int64_t t = 0; t < texels; ++t) {
    float* texelOut = out + static_cast<std::size_t>(t) * 3 * column;
    for (std::size_t v = 0; v < nv; ++v) {
      float* o0 = texelOut + v * nl;
      float* o1 = o0 + column;
      float* o2 = o1 + column;
      if (views[v].z() <= 0) {
        std::fill_n(o0, nl, 0.0f), std::fill_n(o1, nl, 0.0f), std::fill_n(o2, nl, 0.0f);
        continue;
      }
      const Footprint& f = hits[static_cast<std::size_t>(t) * nv + v];
      const Material m = material(f);
      const float* vrow[4];
      for (int k = 0; k < 4; ++k) vrow[k] = vis.visibility_.data() + (static_cast<std::size_t>(f.index[k]) - visOffset) * nl;
      for (std::size_t l = 0; l < nl; ++l) {
        Eigen::Vector3f value = Eigen::Vector3f::Zero();
        if (lights[l].z() > 0) {
          float shadow = 0;
          for (int k = 0; k < 4; ++k) shadow += f.weight[k] * vrow[k][l];
          value = shade(m, shadow, lights[l], halves[v * nl + l]);
        }
        o0[l] = value.x(), o1[l] = value.y(), o2[l] = value.z();
      }
    }
  }
}

// ---------------------------------------------------------------------------

SyntheticSource::SyntheticSource(std::shared_ptr<const SyntheticBtf> model, DirectionSet lights, DirectionSet views)
    : model_(std::move(model)), lights_(std::move(lights)), views_(std::move(views)) {
  BTF_CHECK(model_ != nullptr);
}

void SyntheticSource::readRows(int y0, int y1, float* out) const {
  std::lock_guard lock(cacheMutex_);
  model_->renderRows(y0, y1, lights_, views_, out, &cache_);
}

std::string SyntheticSource::description() const {
  return fmt::format("synthetic {} (seed {}, {}×{}, {}×{})", model_->spec().at("preset").get<std::string>(),
                     model_->spec().at("seed").get<std::int64_t>(), width(), height(), lights_.size(), views_.size());
}

nlohmann::json SyntheticSource::info() const {
  return {{"kind", "synthetic"}, {"width", width()}, {"height", height()}, {"lights", lights_.size()},
          {"views", views_.size()}, {"light_set", lights_.name()}, {"view_set", views_.name()},
          {"synthetic", model_->spec()}};
}

}  // namespace btf::engine
