#pragma once
// Inputs for the edit tests: a random in-memory SH-BTF (any bands, layer
// ranges straddling 0 so a gain < 1 keeps every tuned value in range), the
// holes preset compressed small (with its surface maps as ground truth), and
// a temporary folder.
#include "engine/btf/directions.h"
#include "engine/btf/synthetic.h"
#include "engine/codec/compressor.h"
#include "engine/codec/fit_backend.h"
#include "engine/codec/shbtf.h"
#include "engine/synth/feature_mask.h"

#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

namespace btf::engine::testing {

// Layer i: offset −a_i, scale 2a_i/255 (range [−a_i, a_i]) with a_i in
// [0.05, 0.5]; the DC layer of every channel is [0, 1] instead. Bytes uniform.
inline ShBtf randomShBtf(int width, int height, int bands, std::uint64_t seed) {
  ShBtfShape shape;
  shape.width = width;
  shape.height = height;
  shape.lightBands = shape.viewBands = bands;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> amplitude(0.05f, 0.5f);
  std::vector<float> scale, offset;
  const int block = shape.lightCoefficients() * shape.viewCoefficients();
  for (int l = 0; l < shape.layers(); ++l) {
    const float a = amplitude(rng);
    const bool dc = l % block == 0;
    offset.push_back(dc ? 0.0f : -a);
    scale.push_back(dc ? 1.0f / 255 : 2 * a / 255);
  }
  std::vector<std::uint8_t> data(shape.texels() * static_cast<std::uint64_t>(shape.layers()));
  for (std::uint8_t& b : data) b = static_cast<std::uint8_t>(rng() % 256);
  return ShBtf(shape, std::move(scale), std::move(offset), std::move(data), nlohmann::json::object());
}

// An empty feature called `name` (the 0×0 box).
inline FeatureMask named(const std::string& name) {
  FeatureMask f;
  f.name = name;
  return f;
}

// A fresh folder under the system temp dir, removed on destruction.
struct TempFolder {
  std::filesystem::path path;
  explicit TempFolder(const std::string& name)
      : path(std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
};

inline constexpr int kHolesSize = 48;
inline const nlohmann::json& holesSpec() {
  static const nlohmann::json spec = completeSyntheticSpec({{"preset", "holes"}, {"size", kHolesSize}, {"seed", 5}});
  return spec;
}

// The holes preset at 48², compressed with 3 × 3 SH bands; made once.
inline const ShBtf& holesShBtf() {
  static const ShBtf shbtf = [] {
    const TempFolder folder("btftile-edit-holes");
    const SyntheticSource source(SyntheticBtf::fromSpec(holesSpec()), DirectionSet::ubo2003(),
                                 DirectionSet::ubo2003());
    CompressOptions options;
    options.lightBands = options.viewBands = 3;
    options.quiet = true;
    options.heldOutDirections = 0;
    options.evalTexels = 64;
    CpuFitBackend fit;
    compressBtf(source, folder.path / "holes.shbtf", options, fit);
    return loadShBtf(folder.path / "holes.shbtf");
  }();
  return shbtf;
}

}  // namespace btf::engine::testing
