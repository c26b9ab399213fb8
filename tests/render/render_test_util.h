#pragma once
// Small in-memory inputs for the renderer tests: a random 8-bit tile library
// (any bands, any tile size, the 96 tiles of the surface set, a table of
// distinct random BTFels) and a scene built in code around a dressing, with
// its files written to a temporary folder.
#include "engine/render/scene.h"
#include "engine/synth/btftiles_file.h"
#include "engine/tiling/dressing.h"
#include "engine/tiling/dressing_file.h"

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

namespace btf::engine::testing {

// Values in [0, 1) quantized per layer; the first light/view coefficient of
// every channel is raised so the BTF is mostly positive.
inline TileLibrary randomTileLibrary(int lightBands, int viewBands, int tileSize, std::uint64_t seed,
                                     int entries = 64) {
  TileLibrary lib;
  lib.set = TileSet::Surface96;
  lib.colours = 2;
  lib.method = "test";
  lib.seed = seed;
  BtfelTable& t = lib.table;
  t.lightBands = lightBands;
  t.viewBands = viewBands;
  t.tileSize = tileSize;
  t.tileCount = tileCount(TileSet::Surface96, 2);
  t.exemplarWidth = entries;
  t.exemplarHeight = 1;
  const int layers = 3 * lightBands * lightBands * viewBands * viewBands;
  std::mt19937_64 rng(seed);
  t.quantization.bits = 8;
  for (int l = 0; l < layers; ++l) {
    const bool dc = l % (lightBands * lightBands * viewBands * viewBands) == 0;
    t.quantization.scale.push_back(dc ? 0.8f / 255 : 0.1f / 255);
    t.quantization.offset.push_back(dc ? 0.2f : -0.05f);
  }
  for (int e = 0; e < entries; ++e) t.sources.push_back({static_cast<std::uint16_t>(e), 0, 0});
  t.values.resize(static_cast<std::size_t>(entries) * layers);
  for (std::uint8_t& v : t.values) v = static_cast<std::uint8_t>(rng() % 256);
  t.indices.resize(static_cast<std::size_t>(t.tileCount) * tileSize * tileSize);
  for (std::uint32_t& i : t.indices) i = static_cast<std::uint32_t>(rng() % static_cast<std::uint64_t>(entries));
  lib.weights.assign(static_cast<std::size_t>(layers), 1.0f);
  lib.seams = nlohmann::json::object();
  lib.metadata = nlohmann::json::object();
  return lib;
}

// A fresh folder under the system temp dir, removed on destruction.
struct TempFolder {
  std::filesystem::path path;
  explicit TempFolder(const std::string& name)
      : path(std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempFolder() { std::filesystem::remove_all(path); }
};

// A scene of one object: `dressing` and `tiles` written into `folder`, the
// camera auto-framed, no lights (the caller adds them).
inline Scene sceneOf(const std::filesystem::path& folder, const Dressing& dressing, const TileLibrary& tiles,
                     int width, int height) {
  saveDressing(folder / "object.btfdress", dressing);
  saveBtfTiles(folder / "tiles.btftiles", tiles);
  Scene scene;
  SceneObject object;
  object.mesh = "procedural:test";
  object.dressing = folder / "object.btfdress";
  object.tileSets = {folder / "tiles.btftiles"};
  scene.objects.push_back(object);
  scene.output.width = width;
  scene.output.height = height;
  return scene;
}

}  // namespace btf::engine::testing
