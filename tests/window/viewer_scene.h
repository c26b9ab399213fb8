#pragma once
// A tiny scene for the viewer tests, written to a temporary folder: a 3×3
// plane dressed from its UVs (Surface96, 2 colours), two tile sets cropped
// from two different noise exemplars (2 light × 2 view SH bands, 8² texels),
// one point light above the plane, auto camera, a small output size.
#include "engine/synth/btftiles_file.h"
#include "engine/synth/exemplar.h"
#include "engine/synth/patch_search.h"
#include "engine/synth/rotated_exemplar.h"
#include "engine/synth/seam_metrics.h"
#include "engine/mesh/procedural.h"
#include "engine/tiling/dressing.h"
#include "engine/tiling/dressing_file.h"
#include "engine/util/atomic_file.h"

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace btf::app::testing {

inline constexpr int kLightBands = 2, kViewBands = 2;

// Coefficients in [0, 0.5): positive enough that the plane shows under the
// light, different per texel so every tile differs.
inline engine::Exemplar noiseExemplar(int size, std::uint64_t seed) {
  const int dims = 3 * kLightBands * kLightBands * kViewBands * kViewBands;
  std::vector<float> data(static_cast<std::size_t>(size) * size * dims);
  for (std::size_t i = 0; i < data.size(); ++i)
    data[i] = static_cast<float>(engine::mixSeed(seed, i) >> 40) / static_cast<float>(1ULL << 25);
  return engine::Exemplar::fromData(size, size, dims, std::move(data));
}

class ViewerScene {
public:
  // `name` keeps folders of concurrent tests apart.
  explicit ViewerScene(const std::string& name) {
    dir_ = std::filesystem::temp_directory_path() / ("btftile_viewer_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    const engine::Dressing dressing =
        engine::dressFromUvMesh(engine::makePlane(3, 3), {engine::TileSet::Surface96, 2, 5});
    engine::saveDressing(dir_ / "plane.btfdress", dressing);
    for (int s = 0; s < 2; ++s) {
      const engine::RotatedExemplars exemplars(noiseExemplar(16, 11 + s), kLightBands, kViewBands);
      const engine::SynthesizedTileSet tiles = engine::cropTileSet(exemplars, engine::TileSet::Surface96, 2, 8, 2, 3 + s);
      engine::saveBtfTiles(dir_ / ("set" + std::to_string(s) + ".btftiles"), tiles, exemplars, nlohmann::json::object());
    }
    writeFileAtomically(scenePath(), R"({
  "objects": [{"mesh": "procedural:plane", "dressing": "plane.btfdress",
               "tile_sets": ["set0.btftiles", "set1.btftiles"]}],
  "camera": {"auto": true, "azimuth_deg": 20, "elevation_deg": 50, "fov_deg": 40},
  "lights": [{"type": "point", "position": [1.5, 1.5, 4], "intensity": [40, 40, 40]},
             {"type": "environment", "map": "sky", "sh_bands": 3}],
  "output": {"width": 160, "height": 120, "tone_map": "reinhard", "exposure": 0}
})");
  }
  ~ViewerScene() { std::filesystem::remove_all(dir_); }
  ViewerScene(const ViewerScene&) = delete;
  ViewerScene& operator=(const ViewerScene&) = delete;

  std::filesystem::path scenePath() const { return dir_ / "scene.json"; }
  std::filesystem::path path(const std::string& name) const { return dir_ / name; }

private:
  std::filesystem::path dir_;
};

}  // namespace btf::app::testing
