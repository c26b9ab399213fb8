// Synthetic BTF presets: height field + spatially varying BRDF maps, in the
// spirit of the measured materials of the paper (fabric, perforated, organic,
// tiled, glossy). Every random choice is a hash of (seed, position, salt), so a
// spec always yields the same maps, whatever the thread count.
#include "engine/btf/synthetic.h"

#include "engine/util/error.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>

namespace btf::engine {
namespace {

// ---- Parameters ------------------------------------------------------------

struct Param {
  const char* name;
  nlohmann::json value;  // default; a number or an RGB array
  double min, max;       // per component for arrays
  const char* help;
};

struct Preset {
  const char* name;
  const char* summary;
  std::vector<Param> params;
};

using Rgb = std::array<double, 3>;

const std::vector<Preset>& presets() {
  static const std::vector<Preset> table = {
      {"wrinkles", "fabric-like ridged anisotropic noise, mostly diffuse",
       {{"height", 2.0, 0, kMaxSyntheticHeight, "peak-to-peak height (texels)"},
        {"scale", 10.0, 2, 512, "ridge spacing (texels)"},
        {"stretch", 4.0, 1, 32, "ridge length / spacing"},
        {"angle", 25.0, -180, 180, "ridge direction (degrees from +x)"},
        {"color_a", Rgb{0.45, 0.18, 0.12}, 0, 1, "albedo in the folds"},
        {"color_b", Rgb{0.78, 0.52, 0.38}, 0, 1, "albedo on the ridges"},
        {"gloss", 0.04, 0, 1, "glossy weight k_s"},
        {"exponent", 10.0, 1, 10000, "Blinn-Phong exponent"}}},
      {"holes", "flat surface with jittered round holes, dark insides, strong shadowing",
       {{"height", 3.5, 0, 2 * kMaxSyntheticHeight, "hole depth (texels)"},
        {"radius", 4.5, 1, 256, "mean hole radius (texels)"},
        {"spacing", 14.0, 3, 1024, "mean distance between holes (texels)"},
        {"jitter", 0.6, 0, 1, "position jitter, fraction of the spacing"},
        {"color", Rgb{0.72, 0.70, 0.64}, 0, 1, "albedo of the surface"},
        {"inside", 0.3, 0, 1, "albedo factor at the bottom of a hole"},
        {"gloss", 0.12, 0, 1, "glossy weight k_s of the surface"},
        {"exponent", 60.0, 1, 10000, "Blinn-Phong exponent"}}},
      {"reactdiffuse", "Gray-Scott reaction-diffusion pattern as height and albedo",
       {{"height", 1.5, 0, kMaxSyntheticHeight, "peak-to-peak height (texels)"},
        {"feed", 0.0545, 0.001, 0.1, "feed rate f"},
        {"kill", 0.062, 0.001, 0.1, "kill rate k"},
        {"steps", 3000.0, 10, 100000, "simulation steps"},
        {"cell", 1.0, 0.25, 64, "texels per simulation cell (raised so the grid stays <= 384 cells)"},
        {"color_a", Rgb{0.85, 0.80, 0.65}, 0, 1, "albedo of the substrate"},
        {"color_b", Rgb{0.25, 0.35, 0.15}, 0, 1, "albedo of the pattern"},
        {"gloss", 0.2, 0, 1, "glossy weight k_s"},
        {"exponent", 40.0, 1, 10000, "Blinn-Phong exponent"}}},
      {"floortile", "irregular glossy tiles with per-tile colour and grout",
       {{"height", 1.2, 0, 2 * kMaxSyntheticHeight, "grout depth (texels)"},
        {"spacing", 22.0, 4, 1024, "mean tile size (texels)"},
        {"grout", 1.5, 0.5, 32, "grout width (texels)"},
        {"tilt", 0.03, 0, 0.3, "largest tile slope (height per texel)"},
        {"color", Rgb{0.62, 0.36, 0.25}, 0, 1, "mean tile albedo"},
        {"variation", 0.35, 0, 1, "per-tile brightness variation"},
        {"grout_color", Rgb{0.55, 0.55, 0.52}, 0, 1, "grout albedo"},
        {"gloss", 0.35, 0, 1, "glossy weight k_s of the tiles"},
        {"exponent", 200.0, 1, 10000, "Blinn-Phong exponent of the tiles"}}},
      {"specular", "bumpy dark surface with very sharp highlights (hard for SH)",
       {{"height", 1.0, 0, kMaxSyntheticHeight, "peak-to-peak height (texels)"},
        {"scale", 7.0, 2, 512, "bump size (texels)"},
        {"color", Rgb{0.04, 0.04, 0.05}, 0, 1, "albedo"},
        {"gloss", 0.85, 0, 1, "glossy weight k_s"},
        {"exponent", 800.0, 1, 100000, "Blinn-Phong exponent"}}},
  };
  return table;
}

const Preset& findPreset(const std::string& name) {
  for (const auto& p : presets())
    if (name == p.name) return p;
  fail("unknown synthetic preset '{}' (known: {})", name, fmt::join(syntheticPresetNames(), ", "));
}

Eigen::Vector3f rgb(const nlohmann::json& spec, const char* key) {
  const auto& a = spec.at(key);
  return {a[0].get<float>(), a[1].get<float>(), a[2].get<float>()};
}

// ---- Deterministic noise -----------------------------------------------------

std::uint64_t mix64(std::uint64_t z) {  // splitmix64 finaliser
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::uint64_t hash(std::uint64_t seed, std::int64_t i, std::int64_t j, std::uint64_t salt) {
  return mix64(seed ^ mix64(static_cast<std::uint64_t>(i) ^ mix64(static_cast<std::uint64_t>(j) ^ mix64(salt))));
}

double unit(std::uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)

// Gradient noise with 8 fixed lattice gradients (no trigonometry), ≈ [−1, 1].
double gradientNoise(std::uint64_t seed, double x, double y) {
  static constexpr double kG[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1},
                                      {0.7071067811865476, 0.7071067811865476}, {-0.7071067811865476, 0.7071067811865476},
                                      {0.7071067811865476, -0.7071067811865476}, {-0.7071067811865476, -0.7071067811865476}};
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double tx = x - fx, ty = y - fy;
  auto corner = [&](std::int64_t di, std::int64_t dj) {
    const auto& g = kG[hash(seed, ix + di, iy + dj, 7) & 7];
    return g[0] * (tx - static_cast<double>(di)) + g[1] * (ty - static_cast<double>(dj));
  };
  auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
  const double u = fade(tx), v = fade(ty);
  const double a = corner(0, 0) + u * (corner(1, 0) - corner(0, 0));
  const double b = corner(0, 1) + u * (corner(1, 1) - corner(0, 1));
  return std::sqrt(2.0) * (a + v * (b - a));
}

double fbm(std::uint64_t seed, double x, double y, int octaves) {
  double sum = 0, amplitude = 1, frequency = 1;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * gradientNoise(mix64(seed + static_cast<std::uint64_t>(o)), x * frequency, y * frequency);
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return sum;
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Maps a field to [0, 1] by its range.
void normalise(std::vector<double>& f) {
  const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
  const double a = *lo, range = std::max(*hi - *lo, 1e-12);
  for (double& v : f) v = (v - a) / range;
}

SurfaceMaps emptyMaps(int n) {
  SurfaceMaps m;
  m.size = n;
  const auto count = static_cast<std::size_t>(n) * n;
  m.height.assign(count, 0);
  m.albedo.assign(count, Eigen::Vector3f::Zero());
  m.specular.assign(count, 0);
  m.exponent.assign(count, 1);
  return m;
}

// ---- Presets -------------------------------------------------------------------

void buildWrinkles(const nlohmann::json& s, std::uint64_t seed, SurfaceMaps& m) {
  const int n = m.size;
  const double scale = s["scale"], stretch = s["stretch"];
  const double angle = s["angle"].get<double>() * std::numbers::pi / 180;
  const double c = std::cos(angle), sn = std::sin(angle);
  std::vector<double> ridge(static_cast<std::size_t>(n) * n), tone(ridge.size());
#pragma omp parallel for schedule(static)
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      // Warp the domain a little so ridges meander like folds in cloth.
      const double warp = 0.6 * fbm(seed ^ 0x51, px / (3 * scale), py / (3 * scale), 2);
      const double u = (c * px + sn * py) / (scale * stretch);
      const double w = (-sn * px + c * py) / scale + warp;
      double r = 0, amplitude = 1;
      for (int o = 0; o < 4; ++o) {
        const double f = std::ldexp(1.0, o);
        const double g = 1 - std::abs(gradientNoise(mix64(seed + 101 + static_cast<std::uint64_t>(o)), u * f, w * f));
        r += amplitude * g * g;
        amplitude *= 0.45;
      }
      ridge[static_cast<std::size_t>(y) * n + x] = r;
      tone[static_cast<std::size_t>(y) * n + x] = fbm(seed ^ 0x77, px / 2.5, py / 2.5, 2);
    }
  normalise(ridge);
  const Eigen::Vector3f a = rgb(s, "color_a"), b = rgb(s, "color_b");
  const float height = s["height"], gloss = s["gloss"], exponent = s["exponent"];
  for (std::size_t i = 0; i < ridge.size(); ++i) {
    const auto r = static_cast<float>(ridge[i]);
    m.height[i] = height * r;
    const float fibre = 0.92f + 0.08f * static_cast<float>(tone[i]);
    m.albedo[i] = ((1 - r) * a + r * b) * fibre;
    m.specular[i] = gloss;
    m.exponent[i] = exponent;
  }
}

void buildHoles(const nlohmann::json& s, std::uint64_t seed, SurfaceMaps& m) {
  const int n = m.size;
  const double radius = s["radius"], spacing = s["spacing"], jitter = s["jitter"];
  const Eigen::Vector3f color = rgb(s, "color");
  const float depth = s["height"], inside = s["inside"], gloss = s["gloss"], exponent = s["exponent"];
  const int reach = 1 + static_cast<int>(std::ceil(1.5 * radius / spacing));
#pragma omp parallel for schedule(static)
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      const auto ci = static_cast<std::int64_t>(std::floor(px / spacing));
      const auto cj = static_cast<std::int64_t>(std::floor(py / spacing));
      double p = 0;  // 1 at the flat bottom of a hole, 0 outside
      for (std::int64_t j = cj - reach; j <= cj + reach; ++j)
        for (std::int64_t i = ci - reach; i <= ci + reach; ++i) {
          const double hx = (static_cast<double>(i) + 0.5 + jitter * (unit(hash(seed, i, j, 1)) - 0.5)) * spacing;
          const double hy = (static_cast<double>(j) + 0.5 + jitter * (unit(hash(seed, i, j, 2)) - 0.5)) * spacing;
          const double r = radius * (0.75 + 0.5 * unit(hash(seed, i, j, 3)));
          const double d = std::hypot(px - hx, py - hy) / r;
          p = std::max(p, smoothstep(1.0, 0.7, d));  // steep walls: strong shadows
        }
      const std::size_t k = static_cast<std::size_t>(y) * n + x;
      const auto pf = static_cast<float>(p);
      m.height[k] = -depth * pf + 0.08f * static_cast<float>(fbm(seed ^ 0x33, px / 3, py / 3, 2));
      m.albedo[k] = color * (1 - (1 - inside) * pf) * (0.95f + 0.05f * static_cast<float>(fbm(seed ^ 0x44, px / 2, py / 2, 2)));
      m.specular[k] = gloss * (1 - pf);
      m.exponent[k] = exponent;
    }
}

// Gray–Scott reaction–diffusion (Pearson 1993) with the 3×3 Laplacian
// (centre −1, edges 0.2, corners 0.05), D_a = 1, D_b = 0.5, dt = 1. Simulated
// on a grid with margins and zero-flux borders, then cropped, so the border
// artefacts stay outside and the result is not periodic.
void buildReactionDiffusion(const nlohmann::json& s, std::uint64_t seed, SurfaceMaps& m) {
  const int n = m.size;
  const double cell = std::max(s["cell"].get<double>(), n / 384.0);
  const int margin = 12;
  const int inner = static_cast<int>(std::ceil(n / cell));
  const int g = inner + 2 * margin;
  const double feed = s["feed"], kill = s["kill"];
  const int steps = s["steps"].get<int>();
  const auto cells = static_cast<std::size_t>(g) * g;
  std::vector<double> a(cells, 1.0), b(cells, 0.0), a2(cells), b2(cells);
  const std::int64_t seeds = std::max<std::int64_t>(1, static_cast<std::int64_t>(cells / 120));
  for (std::int64_t k = 0; k < seeds; ++k) {
    const int cx = static_cast<int>(unit(hash(seed, k, 0, 11)) * g);
    const int cy = static_cast<int>(unit(hash(seed, k, 0, 12)) * g);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = std::clamp(cx + dx, 0, g - 1), y = std::clamp(cy + dy, 0, g - 1);
        b[static_cast<std::size_t>(y) * g + x] = 1.0;
      }
  }
  for (int step = 0; step < steps; ++step) {
#pragma omp parallel for schedule(static)
    for (int y = 0; y < g; ++y) {
      const int ym = std::max(y - 1, 0), yp = std::min(y + 1, g - 1);
      for (int x = 0; x < g; ++x) {
        const int xm = std::max(x - 1, 0), xp = std::min(x + 1, g - 1);
        auto lap = [&](const std::vector<double>& f) {
          auto at = [&](int i, int j) { return f[static_cast<std::size_t>(j) * g + i]; };
          return -at(x, y) + 0.2 * (at(xm, y) + at(xp, y) + at(x, ym) + at(x, yp)) +
                 0.05 * (at(xm, ym) + at(xp, ym) + at(xm, yp) + at(xp, yp));
        };
        const std::size_t k = static_cast<std::size_t>(y) * g + x;
        const double abb = a[k] * b[k] * b[k];
        a2[k] = std::clamp(a[k] + lap(a) - abb + feed * (1 - a[k]), 0.0, 1.0);
        b2[k] = std::clamp(b[k] + 0.5 * lap(b) + abb - (kill + feed) * b[k], 0.0, 1.0);
      }
    }
    a.swap(a2);
    b.swap(b2);
  }
  // Bilinear resampling of b onto the texel grid.
  std::vector<double> pattern(static_cast<std::size_t>(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double u = std::clamp((x + 0.5) / cell - 0.5 + margin, 0.0, g - 1.001);
      const double v = std::clamp((y + 0.5) / cell - 0.5 + margin, 0.0, g - 1.001);
      const int i = static_cast<int>(u), j = static_cast<int>(v);
      const double fu = u - i, fv = v - j;
      auto at = [&](int ii, int jj) { return b[static_cast<std::size_t>(jj) * g + ii]; };
      pattern[static_cast<std::size_t>(y) * n + x] =
          (1 - fv) * ((1 - fu) * at(i, j) + fu * at(i + 1, j)) + fv * ((1 - fu) * at(i, j + 1) + fu * at(i + 1, j + 1));
    }
  normalise(pattern);
  const Eigen::Vector3f ca = rgb(s, "color_a"), cb = rgb(s, "color_b");
  const float height = s["height"], gloss = s["gloss"], exponent = s["exponent"];
  for (std::size_t k = 0; k < pattern.size(); ++k) {
    const auto p = static_cast<float>(pattern[k]);
    m.height[k] = height * p;
    m.albedo[k] = (1 - p) * ca + p * cb;
    m.specular[k] = gloss * (0.5f + 0.5f * p);  // the pattern is wetter than the substrate
    m.exponent[k] = exponent;
  }
}

// Voronoi tiles of jittered sites; the distance to the cell border (nearest
// bisector) gives the grout and a bevel of one texel.
void buildFloorTile(const nlohmann::json& s, std::uint64_t seed, SurfaceMaps& m) {
  const int n = m.size;
  const double spacing = s["spacing"], grout = s["grout"], tilt = s["tilt"], variation = s["variation"];
  const Eigen::Vector3f color = rgb(s, "color"), groutColor = rgb(s, "grout_color");
  const float depth = s["height"], gloss = s["gloss"], exponent = s["exponent"];
  auto site = [&](std::int64_t i, std::int64_t j) {
    return Eigen::Vector2d((static_cast<double>(i) + 0.1 + 0.8 * unit(hash(seed, i, j, 21))) * spacing,
                           (static_cast<double>(j) + 0.1 + 0.8 * unit(hash(seed, i, j, 22))) * spacing);
  };
#pragma omp parallel for schedule(static)
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      const auto ci = static_cast<std::int64_t>(std::floor(p.x() / spacing));
      const auto cj = static_cast<std::int64_t>(std::floor(p.y() / spacing));
      std::int64_t bi = 0, bj = 0;
      double best = 1e300;
      for (std::int64_t j = cj - 2; j <= cj + 2; ++j)
        for (std::int64_t i = ci - 2; i <= ci + 2; ++i)
          if (const double d = (site(i, j) - p).squaredNorm(); d < best) best = d, bi = i, bj = j;
      const Eigen::Vector2d s1 = site(bi, bj);
      double edge = 1e300;
      for (std::int64_t j = bj - 2; j <= bj + 2; ++j)
        for (std::int64_t i = bi - 2; i <= bi + 2; ++i) {
          if (i == bi && j == bj) continue;
          const Eigen::Vector2d s2 = site(i, j), d = s2 - s1;
          edge = std::min(edge, (0.5 * (s1 + s2) - p).dot(d) / d.norm());
        }
      const double slopeX = tilt * (2 * unit(hash(seed, bi, bj, 23)) - 1);
      const double slopeY = tilt * (2 * unit(hash(seed, bi, bj, 24)) - 1);
      const double tileHeight = slopeX * (p.x() - s1.x()) + slopeY * (p.y() - s1.y());
      const auto t = static_cast<float>(smoothstep(0.0, 1.0, edge - 0.5 * grout));  // 0 grout, 1 tile
      const float bright = 1 + static_cast<float>(variation * (2 * unit(hash(seed, bi, bj, 25)) - 1));
      const Eigen::Vector3f hue(1 + 0.15f * static_cast<float>(variation * (2 * unit(hash(seed, bi, bj, 26)) - 1)), 1,
                                1 + 0.15f * static_cast<float>(variation * (2 * unit(hash(seed, bi, bj, 27)) - 1)));
      const Eigen::Vector3f tileColor = (color.cwiseProduct(hue) * bright).cwiseMin(1.0f);
      const std::size_t k = static_cast<std::size_t>(y) * n + x;
      m.height[k] = (1 - t) * -depth + t * static_cast<float>(tileHeight);
      m.albedo[k] = (1 - t) * groutColor + t * tileColor;
      m.specular[k] = t * gloss + (1 - t) * 0.02f;
      m.exponent[k] = t * exponent + (1 - t) * 8.0f;
    }
}

void buildSpecular(const nlohmann::json& s, std::uint64_t seed, SurfaceMaps& m) {
  const int n = m.size;
  const double scale = s["scale"];
  std::vector<double> bumps(static_cast<std::size_t>(n) * n);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      bumps[static_cast<std::size_t>(y) * n + x] = fbm(seed ^ 0x91, (x + 0.5) / scale, (y + 0.5) / scale, 3);
  normalise(bumps);
  const Eigen::Vector3f color = rgb(s, "color");
  const float height = s["height"], gloss = s["gloss"], exponent = s["exponent"];
  for (std::size_t k = 0; k < bumps.size(); ++k) {
    m.height[k] = height * static_cast<float>(bumps[k]);
    m.albedo[k] = color;
    m.specular[k] = gloss;
    m.exponent[k] = exponent;
  }
}

}  // namespace

std::vector<std::string> syntheticPresetNames() {
  std::vector<std::string> names;
  for (const auto& p : presets()) names.emplace_back(p.name);
  return names;
}

nlohmann::json completeSyntheticSpec(const nlohmann::json& spec) {
  if (!spec.is_object()) fail("synthetic spec must be a JSON object");
  if (!spec.contains("preset") || !spec["preset"].is_string())
    fail("synthetic spec needs \"preset\" (one of {})", fmt::join(syntheticPresetNames(), ", "));
  const Preset& preset = findPreset(spec["preset"].get<std::string>());
  nlohmann::json out = {{"preset", preset.name}, {"size", 64}, {"seed", 1}};
  for (const auto& p : preset.params) out[p.name] = p.value;
  for (const auto& [key, value] : spec.items()) {
    if (key == "preset") continue;
    if (!out.contains(key)) {
      std::vector<std::string> known = {"size", "seed"};
      for (const auto& p : preset.params) known.emplace_back(p.name);
      fail("preset {}: unknown parameter '{}' (known: {})", preset.name, key, fmt::join(known, ", "));
    }
    out[key] = value;
  }
  auto integer = [&](const char* key, std::int64_t lo, std::int64_t hi) {
    const auto& v = out[key];
    if (!v.is_number_integer() || v.get<std::int64_t>() < lo || v.get<std::int64_t>() > hi)
      fail("preset {}: '{}' must be an integer in [{}, {}], got {}", preset.name, key, lo, hi, v.dump());
  };
  integer("size", kMinSyntheticSize, kMaxSyntheticSize);
  integer("seed", 0, std::int64_t{1} << 53);
  for (const auto& p : preset.params) {
    auto& v = out[p.name];
    auto check = [&](const nlohmann::json& x) {
      if (!x.is_number() || !std::isfinite(x.get<double>()) || x.get<double>() < p.min || x.get<double>() > p.max)
        fail("preset {}: '{}' ({}) must be a number in [{}, {}], got {}", preset.name, p.name, p.help, p.min, p.max,
             x.dump());
    };
    if (p.value.is_array()) {
      if (!v.is_array() || v.size() != 3)
        fail("preset {}: '{}' ({}) must be an [r, g, b] array, got {}", preset.name, p.name, p.help, v.dump());
      for (const auto& x : v) check(x);
    } else {
      check(v);
    }
  }
  if (out.contains("steps")) out["steps"] = static_cast<int>(out["steps"].get<double>());
  return out;
}

SurfaceMaps buildSurfaceMaps(const nlohmann::json& spec) {
  const std::string name = spec.at("preset");
  const int n = spec.at("size");
  // FNV-1a of the name (std::hash differs between standard libraries).
  std::uint64_t nameHash = 0xcbf29ce484222325ull;
  for (const char c : name) nameHash = (nameHash ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  const auto seed = mix64(spec.at("seed").get<std::uint64_t>() ^ nameHash);
  SurfaceMaps m = emptyMaps(n);
  if (name == "wrinkles") buildWrinkles(spec, seed, m);
  else if (name == "holes") buildHoles(spec, seed, m);
  else if (name == "reactdiffuse") buildReactionDiffusion(spec, seed, m);
  else if (name == "floortile") buildFloorTile(spec, seed, m);
  else if (name == "specular") buildSpecular(spec, seed, m);
  else fail("unknown synthetic preset '{}'", name);
  // z = 0 is the reference plane the views are rectified to: the mean height.
  const double mean = std::accumulate(m.height.begin(), m.height.end(), 0.0) / static_cast<double>(m.height.size());
  for (float& h : m.height)
    h = std::clamp(h - static_cast<float>(mean), -kMaxSyntheticHeight, kMaxSyntheticHeight);
  for (auto& a : m.albedo) a = a.cwiseMax(0.0f).cwiseMin(1.0f);
  return m;
}

}  // namespace btf::engine
