// The .btftiles file: BTFel table + index maps + provenance (see btftiles_file.h).
#include "engine/synth/btftiles_file.h"

#include "engine/codec/shbtf.h"
#include "engine/sh/basis.h"
#include "engine/synth/seam_metrics.h"
#include "engine/synth/tile_synthesis.h"
#include "engine/util/atomic_file.h"
#include "engine/util/error.h"

#include <array>
#include <cmath>
#include <fstream>

namespace btf::engine {
namespace {

constexpr std::array<char, 8> kMagic = {'B', 'T', 'F', 'T', 'I', 'L', 'E', '1'};
constexpr std::size_t kAlign = 16;
constexpr std::uint32_t kMaxHeaderBytes = 1u << 26;

nlohmann::json timesJson(const SynthesisTimes& t) {
  return {{"corners", t.corners}, {"edges", t.edges}, {"frames", t.frames}, {"interiors", t.interiors},
          {"total", t.total()}};
}

std::string headerText(const TileLibrary& lib) {
  const BtfelTable& t = lib.table;
  const nlohmann::json header = {{"format_version", kBtfTilesFormatVersion},
                                 {"tile_set", tileSetName(lib.set)},
                                 {"colours", lib.colours},
                                 {"tile_count", t.tileCount},
                                 {"tile_size", t.tileSize},
                                 {"edge_height", lib.edgeHeight},
                                 {"method", lib.method},
                                 {"seed", lib.seed},
                                 {"exemplar_width", t.exemplarWidth},
                                 {"exemplar_height", t.exemplarHeight},
                                 {"light_bands", t.lightBands},
                                 {"view_bands", t.viewBands},
                                 {"layers", t.layers()},
                                 {"bits", t.quantization.bits},
                                 {"entries", t.entries()},
                                 {"index_bytes", t.indexBytes()},
                                 {"layer_order", "channel, light coefficient, view coefficient"},
                                 {"sh_convention", "real orthonormal, no Condon-Shortley phase, index l(l+1)+m"},
                                 {"times", timesJson(lib.times)},
                                 {"seams", lib.seams},
                                 {"metadata", lib.metadata}};
  std::string text = header.dump();
  const std::size_t total = kMagic.size() + 4 + text.size();
  text.append((kAlign - total % kAlign) % kAlign, ' ');
  return text;
}

template <typename T>
void readArray(std::ifstream& in, std::vector<T>& out, const std::string& file, const char* what) {
  if (!in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(out.size() * sizeof(T))))
    fail("{}: truncated {}", file, what);
}

void checkFloats(const std::vector<float>& values, bool nonNegative, const std::string& file, const char* what) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]) || (nonNegative && values[i] < 0))
      fail("{}: layer {} has a bad {} ({})", file, i, what, values[i]);
}

}  // namespace

double TileLibrary::exemplarPairMean() const {
  return seams.is_object() && seams.contains("exemplar_mean") && seams["exemplar_mean"].is_number()
             ? seams["exemplar_mean"].get<double>()
             : 0.0;
}

void TileLibrary::texelCoefficients(int tile, int x, int y, float* out) const {
  BTF_DCHECK(tile >= 0 && tile < tileCount() && x >= 0 && y >= 0 && x < tileSize() && y < tileSize());
  table.entryCoefficients(table.index(tile, x, y), out);
}

Eigen::Vector3f TileLibrary::evaluate(int tile, int x, int y, const Eigen::Vector3d& light,
                                      const Eigen::Vector3d& view) const {
  if (light.z() <= 0 || view.z() <= 0) return Eigen::Vector3f::Zero();
  const Eigen::VectorXd yl = evalSh(lightBands(), light);
  const Eigen::VectorXd yv = evalSh(viewBands(), view);
  return evaluate(tile, x, y, std::span<const double>(yl.data(), static_cast<std::size_t>(yl.size())),
                  std::span<const double>(yv.data(), static_cast<std::size_t>(yv.size())));
}

Eigen::Vector3f TileLibrary::evaluate(int tile, int x, int y, std::span<const double> yLight,
                                      std::span<const double> yView) const {
  const auto block = static_cast<std::size_t>(lightBands() * lightBands() * viewBands() * viewBands());
  BTF_DCHECK(yLight.size() * yView.size() == block);
  std::vector<float> c(static_cast<std::size_t>(layers()));
  texelCoefficients(tile, x, y, c.data());
  Eigen::Vector3f rgb;
  for (int ch = 0; ch < 3; ++ch)
    rgb[ch] = reconstructChannel(c.data() + static_cast<std::size_t>(ch) * block, yLight, yView);
  return rgb;
}

nlohmann::json synthesisMetadata(const TileSynthesisOptions& o, const std::string& source, const std::string& weights,
                                 const std::string& errorMaps) {
  return {
      {"source", source},
      {"method", o.method},
      {"weights", weights},
      {"searchRank", o.searchRank},
      {"patchSize", o.patchSize},
      {"refinePatches", o.refinePatches},
      {"patchTurns", o.patchTurns},
      {"maxTexelError", o.maxTexelError},
      {"maxTotalError", o.maxTotalError},
      {"errorMaps", errorMaps},
  };
}

TileLibrary makeTileLibrary(const SynthesizedTileSet& tiles, const RotatedExemplars& exemplars,
                            const nlohmann::json& metadata) {
  TileLibrary lib;
  lib.table = buildBtfelTable(tiles, exemplars);  // checks the set first
  lib.set = tiles.set;
  lib.colours = tiles.colours;
  lib.edgeHeight = tiles.edgeHeight;
  lib.method = tiles.method;
  lib.seed = tiles.seed;
  lib.times = tiles.times;
  lib.weights = exemplars.original().weights();
  lib.seams = measureSeams(tiles, exemplars).toJson();
  lib.metadata = metadata;
  return lib;
}

void saveBtfTiles(const std::filesystem::path& path, const TileLibrary& lib) {
  const BtfelTable& t = lib.table;
  BTF_CHECK(lib.weights.size() == static_cast<std::size_t>(t.layers()));
  BTF_CHECK(t.values.size() == static_cast<std::size_t>(t.entries()) * static_cast<std::size_t>(t.layers()));
  BTF_CHECK(t.indices.size() == static_cast<std::size_t>(t.tileCount) * t.tileSize * t.tileSize);
  AtomicFile file(path);
  const std::string header = headerText(lib);
  const auto length = static_cast<std::uint32_t>(header.size());
  file.write(kMagic.data(), kMagic.size());
  file.write(&length, sizeof length);
  file.writeString(header);
  file.write(std::span<const float>(t.quantization.scale));
  file.write(std::span<const float>(t.quantization.offset));
  file.write(std::span<const float>(lib.weights));
  std::vector<std::uint16_t> sources;
  sources.reserve(t.sources.size() * 4);
  for (const TexelSource& s : t.sources) sources.insert(sources.end(), {s.x, s.y, s.quarterTurns, 0});
  file.write(std::span<const std::uint16_t>(sources));
  if (t.indexBytes() == 2) {
    const std::vector<std::uint16_t> narrow(t.indices.begin(), t.indices.end());
    file.write(std::span<const std::uint16_t>(narrow));
  } else {
    file.write(std::span<const std::uint32_t>(t.indices));
  }
  file.write(std::span<const std::uint8_t>(t.values));
  file.commit();
}

void saveBtfTiles(const std::filesystem::path& path, const SynthesizedTileSet& tiles,
                  const RotatedExemplars& exemplars, const nlohmann::json& metadata) {
  saveBtfTiles(path, makeTileLibrary(tiles, exemplars, metadata));
}

bool isBtfTilesFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 8> magic{};
  return in.read(magic.data(), magic.size()) && magic == kMagic;
}

TileLibrary loadBtfTiles(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open {}", name);
  std::array<char, 8> magic{};
  std::uint32_t length = 0;
  if (!in.read(magic.data(), magic.size()) || magic != kMagic) fail("{}: not a .btftiles file (bad magic)", name);
  if (!in.read(reinterpret_cast<char*>(&length), sizeof length) || length > kMaxHeaderBytes)
    fail("{}: truncated or corrupt header", name);
  std::string text(length, '\0');
  if (!in.read(text.data(), length)) fail("{}: truncated header", name);

  TileLibrary lib;
  BtfelTable& t = lib.table;
  ShBtfShape shape;  // reuses the SH-BTF range checks for exemplar size, bands and bits
  int layers = 0, entries = 0, indexBytes = 0;
  try {
    const nlohmann::json header = nlohmann::json::parse(text);
    const int version = header.at("format_version").get<int>();
    if (version != kBtfTilesFormatVersion)
      fail("{}: format version {}, this btftile reads version {}", name, version, kBtfTilesFormatVersion);
    lib.set = parseTileSet(header.at("tile_set").get<std::string>(), name);
    lib.colours = header.at("colours").get<int>();
    t.tileCount = header.at("tile_count").get<int>();
    t.tileSize = header.at("tile_size").get<int>();
    lib.edgeHeight = header.at("edge_height").get<int>();
    lib.method = header.at("method").get<std::string>();
    lib.seed = header.at("seed").get<std::uint64_t>();
    shape = {header.at("exemplar_width").get<int>(), header.at("exemplar_height").get<int>(),
             header.at("light_bands").get<int>(), header.at("view_bands").get<int>(), header.at("bits").get<int>()};
    layers = header.at("layers").get<int>();
    entries = header.at("entries").get<int>();
    indexBytes = header.at("index_bytes").get<int>();
    const auto& times = header.at("times");
    lib.times = {times.at("corners").get<double>(), times.at("edges").get<double>(), times.at("frames").get<double>(),
                 times.at("interiors").get<double>()};
    lib.seams = header.value("seams", nlohmann::json::object());
    lib.metadata = header.value("metadata", nlohmann::json::object());
  } catch (const nlohmann::json::exception& e) {
    fail("{}: bad header: {}", name, e.what());
  }
  shape.validate(name);
  if (lib.colours < 1 || lib.colours > kMaxWangColours)
    fail("{}: {} colours, expected 1..{}", name, lib.colours, kMaxWangColours);
  if (t.tileCount != tileCount(lib.set, lib.colours))
    fail("{}: {} tiles, but a {} set with {} colours has {}", name, t.tileCount, tileSetName(lib.set), lib.colours,
         tileCount(lib.set, lib.colours));
  if (t.tileSize < 2 || t.tileSize > 4096) fail("{}: tile size {} out of range 2..4096", name, t.tileSize);
  if (lib.edgeHeight < 0 || lib.edgeHeight > t.tileSize)
    fail("{}: edge height {} out of range 0..{}", name, lib.edgeHeight, t.tileSize);
  if (layers != shape.layers())
    fail("{}: {} layers, but {}×{} SH bands give {}", name, layers, shape.lightBands, shape.viewBands, shape.layers());
  if (entries < 1 || static_cast<std::uint64_t>(entries) > 4 * shape.texels())
    fail("{}: {} table entries for a {}×{} exemplar (1..{} possible)", name, entries, shape.width, shape.height,
         4 * shape.texels());
  if (indexBytes != (entries <= 65536 ? 2 : 4))
    fail("{}: {}-byte indices for {} entries, expected {}", name, indexBytes, entries, entries <= 65536 ? 2 : 4);
  t.lightBands = shape.lightBands;
  t.viewBands = shape.viewBands;
  t.exemplarWidth = shape.width;
  t.exemplarHeight = shape.height;

  const auto nl = static_cast<std::uint64_t>(layers), ne = static_cast<std::uint64_t>(entries);
  const std::uint64_t indexCount = static_cast<std::uint64_t>(t.tileCount) * t.tileSize * t.tileSize;
  const std::uint64_t expected = kMagic.size() + 4 + length + 3 * nl * sizeof(float) + ne * 4 * sizeof(std::uint16_t) +
                                 indexCount * static_cast<std::uint64_t>(indexBytes) + ne * nl;
  const std::uint64_t actual = std::filesystem::file_size(path);
  if (actual < expected) fail("{}: truncated: {} bytes, expected {}", name, actual, expected);
  if (actual > expected) fail("{}: {} trailing bytes after the data", name, actual - expected);

  t.quantization.bits = shape.bits;
  t.quantization.scale.resize(nl);
  t.quantization.offset.resize(nl);
  lib.weights.resize(nl);
  readArray(in, t.quantization.scale, name, "scales");
  readArray(in, t.quantization.offset, name, "offsets");
  readArray(in, lib.weights, name, "weights");
  checkFloats(t.quantization.scale, true, name, "quantization scale");
  checkFloats(t.quantization.offset, false, name, "quantization offset");
  checkFloats(lib.weights, true, name, "metric weight");

  std::vector<std::uint16_t> sources(ne * 4);
  readArray(in, sources, name, "sources");
  t.sources.resize(ne);
  for (std::size_t i = 0; i < ne; ++i) {
    const std::uint16_t* s = sources.data() + 4 * i;
    if (s[0] >= shape.width || s[1] >= shape.height || s[2] > 3 || s[3] != 0)
      fail("{}: table entry {} has a bad source ({}, {}) turned {} for a {}×{} exemplar", name, i, s[0], s[1], s[2],
           shape.width, shape.height);
    t.sources[i] = {s[0], s[1], static_cast<std::uint8_t>(s[2])};
    const TexelSource& p = t.sources[i > 0 ? i - 1 : 0];
    const auto key = [](const TexelSource& v) { return std::array<int, 3>{v.y, v.x, v.quarterTurns}; };
    if (i > 0 && !(key(p) < key(t.sources[i])))
      fail("{}: table entries {} and {} are not in strictly increasing (y, x, turn) order", name, i - 1, i);
  }
  if (indexBytes == 2) {
    std::vector<std::uint16_t> narrow(indexCount);
    readArray(in, narrow, name, "index maps");
    t.indices.assign(narrow.begin(), narrow.end());
  } else {
    t.indices.resize(indexCount);
    readArray(in, t.indices, name, "index maps");
  }
  for (std::size_t i = 0; i < t.indices.size(); ++i)
    if (t.indices[i] >= ne) {
      const auto texels = static_cast<std::size_t>(t.tileSize) * t.tileSize;
      fail("{}: tile {} texel {} refers to table entry {}, past the {} entries", name, i / texels, i % texels,
           t.indices[i], entries);
    }
  t.values.resize(ne * nl);
  readArray(in, t.values, name, "table values");
  return lib;
}

}  // namespace btf::engine
