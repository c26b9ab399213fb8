#pragma once
// The tile set file (.btftiles): a Wang BTF tile set packed for rendering
// (paper §3.2 and §4.2): the BTFel table (btfel_table.h) and per-tile index
// maps, plus what made it (method, seed, per-step synthesis times, source
// provenance) and how good it is (seam metrics, seam_metrics.h). Any tile set
// dresses any dressing: tile t is canonical tile id t (canonical_arrangement.h).
//
// File (little-endian), versioned like .shbtf:
//   "BTFTILE1" | uint32 header bytes | JSON header | pad to 16 |
//   float scale[layers] | float offset[layers] | float weights[layers] |
//   uint16 source[entries][4] (x, y, quarter turns, 0) |
//   index[tiles][w][w] (uint16 when entries ≤ 65536, else uint32; row-major, tile frame) |
//   uint8 values[entries][layers]   (layer order of shbtf.h, quantized per layer)
// Written atomically. The same tile set, exemplar and metadata give the same
// bytes. The only wall-clock numbers in a file are the synthesis times, which
// live in the JSON header ("times") and come from the SynthesizedTileSet, not
// from the save.
#include "engine/synth/btfel_table.h"
#include "engine/synth/rotated_exemplar.h"
#include "engine/synth/tile_set.h"

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace btf::engine {

inline constexpr int kBtfTilesFormatVersion = 1;

struct TileLibrary {
  TileSet set = TileSet::Surface96;
  int colours = kDefaultWangColours;
  int edgeHeight = 0;   // h, texels
  std::string method;   // "four-step", "diamond", "crop", ...
  std::uint64_t seed = 0;
  SynthesisTimes times;  // wall-clock seconds per step of the synthesis
  BtfelTable table;      // bands, exemplar size, quantization, entries, index maps
  std::vector<float> weights;  // the exemplar's metric weights (layers values), for seam errors
  nlohmann::json seams;        // SeamMetrics::toJson() of the set at save time
  nlohmann::json metadata;     // caller's provenance (source file, options, ...)

  int tileCount() const { return table.tileCount; }
  int tileSize() const { return table.tileSize; }
  int lightBands() const { return table.lightBands; }
  int viewBands() const { return table.viewBands; }
  int layers() const { return table.layers(); }
  // Mean weighted SSD of adjacent exemplar texels (the seam ratios' denominator).
  double exemplarPairMean() const;

  // Dequantized coefficients of texel (x, y) of tile `tile`, tile frame,
  // layers() floats. Preconditions: indices in range.
  void texelCoefficients(int tile, int x, int y, float* out) const;
  // RGB radiance for unit light/view vectors in the TILE frame (z = normal);
  // 0 when either is below the horizon. Reconstructed with reconstructChannel.
  Eigen::Vector3f evaluate(int tile, int x, int y, const Eigen::Vector3d& light, const Eigen::Vector3d& view) const;
  // The same with the SH bases already evaluated (k_l and k_v values).
  Eigen::Vector3f evaluate(int tile, int x, int y, std::span<const double> yLight, std::span<const double> yView) const;
};

// Packs a tile set: the BTFel table (8 bits) and the seam metrics
// (measureSeams with its defaults). Throws btf::Error if the set does not
// match the exemplar (checkTileSet).
TileLibrary makeTileLibrary(const SynthesizedTileSet& tiles, const RotatedExemplars& exemplars,
                            const nlohmann::json& metadata);

// The provenance every writer of a tile set records: the exemplar file name,
// the synthesis options that shape the tiles, the coefficient weights and the
// error-map backend. Callers add their own fields.
struct TileSynthesisOptions;
nlohmann::json synthesisMetadata(const TileSynthesisOptions& options, const std::string& source,
                                 const std::string& weights, const std::string& errorMaps);

void saveBtfTiles(const std::filesystem::path& path, const TileLibrary& library);
void saveBtfTiles(const std::filesystem::path& path, const SynthesizedTileSet& tiles,
                  const RotatedExemplars& exemplars, const nlohmann::json& metadata);

// Throws btf::Error naming the file: bad magic or version, bad header,
// truncated or trailing bytes, sizes inconsistent with the header, non-finite
// or negative scales or weights, sources outside the exemplar or unsorted,
// indices past the table.
TileLibrary loadBtfTiles(const std::filesystem::path& path);
// True when the file starts with the .btftiles magic.
bool isBtfTilesFile(const std::filesystem::path& path);

}  // namespace btf::engine
