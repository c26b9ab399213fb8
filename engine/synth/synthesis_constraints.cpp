// Synthesis constraints (paper §3.3, Fig. 7): the JSON form of docs/constraints.md
// and the checks against a tile set's geometry (tile_frame.h strip and tile frames).
#include "engine/synth/synthesis_constraints.h"

#include "engine/synth/tile_synthesis.h"
#include "engine/tiling/canonical_arrangement.h"
#include "engine/util/atomic_file.h"
#include "engine/util/error.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>

namespace btf::engine {

namespace {

constexpr const char* kFormat = "btftile-constraints";
constexpr int kVersion = 1;

const char* targetName(FeaturePlacement::Target target) {
  return target == FeaturePlacement::Target::Edge ? "edge" : "interior";
}

// An int-valued JSON number (a float or an out-of-range integer would not
// convert exactly); btf::Error naming where/what.
int integer(const nlohmann::json& v, const std::string& where, const std::string& what) {
  const bool fits = v.is_number_unsigned()  ? v.get<std::uint64_t>() <= std::numeric_limits<int>::max()
                    : v.is_number_integer() ? v.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                                                  v.get<std::int64_t>() <= std::numeric_limits<int>::max()
                                            : false;
  if (!fits) fail("{}: {} must be an integer, not {}", where, what, v.dump());
  return static_cast<int>(v.get<std::int64_t>());
}

// Field `key` of object `j` as T; btf::Error naming where/element.key.
template <typename T>
T field(const nlohmann::json& j, const char* key, const std::string& where, const std::string& element) {
  if (!j.is_object()) fail("{}: {} is not an object", where, element);
  const auto it = j.find(key);
  if (it == j.end()) fail("{}: {} has no '{}'", where, element, key);
  if constexpr (std::is_same_v<T, int>) {
    return integer(*it, where, element + "." + key);
  } else {
    try {
      return it->get<T>();
    } catch (const nlohmann::json::exception&) {
      fail("{}: {}.{} has the wrong type ({})", where, element, key, it->type_name());
    }
  }
}

const nlohmann::json& arrayField(const nlohmann::json& j, const char* key, const std::string& where) {
  static const nlohmann::json kEmpty = nlohmann::json::array();
  const auto it = j.find(key);
  if (it == j.end()) return kEmpty;
  if (!it->is_array()) fail("{}: '{}' is not a list", where, key);
  return *it;
}

nlohmann::json maskRows(const FeatureMask& f) {
  nlohmann::json rows = nlohmann::json::array();
  for (int y = 0; y < f.height; ++y) {
    std::string row(static_cast<std::size_t>(f.width), '0');
    for (int x = 0; x < f.width; ++x)
      if (f.contains(x, y)) row[static_cast<std::size_t>(x)] = '1';
    rows.push_back(row);
  }
  return rows;
}

FeatureMask featureFromJson(const nlohmann::json& j, const std::string& where, const std::string& element) {
  FeatureMask f;
  f.name = j.is_object() && j.contains("name") ? field<std::string>(j, "name", where, element) : std::string();
  f.x = field<int>(j, "x", where, element);
  f.y = field<int>(j, "y", where, element);
  const auto rows = field<std::vector<std::string>>(j, "mask", where, element);
  f.height = static_cast<int>(rows.size());
  f.width = rows.empty() ? 0 : static_cast<int>(rows.front().size());
  if (f.width == 0) fail("{}: {}.mask is empty", where, element);
  f.mask.reserve(static_cast<std::size_t>(f.width) * f.height);
  for (std::size_t y = 0; y < rows.size(); ++y) {
    if (rows[y].size() != static_cast<std::size_t>(f.width))
      fail("{}: {}.mask[{}] has {} texels, row 0 has {}", where, element, y, rows[y].size(), f.width);
    for (char c : rows[y]) {
      if (c != '0' && c != '1') fail("{}: {}.mask[{}] holds '{}', only '0' and '1' are allowed", where, element, y, c);
      f.mask.push_back(c == '1' ? 1 : 0);
    }
  }
  return f;
}

CornerSample sampleFromJson(const nlohmann::json& j, const char* key, const std::string& where,
                            const std::string& element) {
  const auto it = j.find(key);
  if (it == j.end()) fail("{}: {} has no '{}'", where, element, key);
  if (!it->is_array() || it->size() != 2) fail("{}: {}.{} must be [x, y]", where, element, key);
  const std::string what = element + "." + key;
  return {integer((*it)[0], where, what + "[0]"), integer((*it)[1], where, what + "[1]")};
}

// A placement's pinned texels: strip (Edge) or tile (Interior) coordinates.
struct PinnedTexel {
  int x = 0, y = 0;
};
std::vector<PinnedTexel> pinnedTexels(const FeatureMask& f, const FeaturePlacement& p) {
  std::vector<PinnedTexel> texels;
  for (int by = 0; by < f.height; ++by)
    for (int bx = 0; bx < f.width; ++bx)
      if (f.contains(bx, by)) texels.push_back({p.x + bx, p.y + by});
  return texels;
}

}  // namespace

nlohmann::json SynthesisConstraints::toJson() const {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["features"] = nlohmann::json::array();
  for (const FeatureMask& f : features)
    j["features"].push_back({{"name", f.name}, {"x", f.x}, {"y", f.y}, {"mask", maskRows(f)}});
  j["placements"] = nlohmann::json::array();
  for (const FeaturePlacement& p : placements) {
    nlohmann::json e = {{"feature", p.feature}, {"target", targetName(p.target)}, {"x", p.x}, {"y", p.y}};
    if (p.target == FeaturePlacement::Target::Edge)
      e["colour"] = p.colour;
    else
      e["tile"] = p.tile;
    j["placements"].push_back(e);
  }
  j["corners"] = nlohmann::json::array();
  for (const CornerConstraint& c : corners)
    j["corners"].push_back({{"colour", c.colour}, {"left", {c.left.x, c.left.y}}, {"right", {c.right.x, c.right.y}}});
  return j;
}

SynthesisConstraints SynthesisConstraints::fromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) fail("{}: constraints must be a JSON object", where);
  if (j.contains("format") && field<std::string>(j, "format", where, "the file") != kFormat)
    fail("{}: format is not '{}'", where, kFormat);
  if (j.contains("version") && field<int>(j, "version", where, "the file") != kVersion)
    fail("{}: constraints version {} is not supported (this build reads version {})", where,
         field<int>(j, "version", where, "the file"), kVersion);
  SynthesisConstraints c;
  const nlohmann::json& features = arrayField(j, "features", where);
  for (std::size_t i = 0; i < features.size(); ++i)
    c.features.push_back(featureFromJson(features[i], where, fmt::format("features[{}]", i)));
  const nlohmann::json& placements = arrayField(j, "placements", where);
  for (std::size_t i = 0; i < placements.size(); ++i) {
    const std::string element = fmt::format("placements[{}]", i);
    const nlohmann::json& e = placements[i];
    FeaturePlacement p;
    p.feature = field<int>(e, "feature", where, element);
    const std::string target = field<std::string>(e, "target", where, element);
    if (target == "edge") {
      p.target = FeaturePlacement::Target::Edge;
      p.colour = field<int>(e, "colour", where, element);
    } else if (target == "interior") {
      p.target = FeaturePlacement::Target::Interior;
      p.tile = field<int>(e, "tile", where, element);
    } else {
      fail("{}: {}.target '{}' is neither 'edge' nor 'interior'", where, element, target);
    }
    p.x = field<int>(e, "x", where, element);
    p.y = field<int>(e, "y", where, element);
    c.placements.push_back(p);
  }
  const nlohmann::json& corners = arrayField(j, "corners", where);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const std::string element = fmt::format("corners[{}]", i);
    c.corners.push_back({field<int>(corners[i], "colour", where, element),
                         sampleFromJson(corners[i], "left", where, element),
                         sampleFromJson(corners[i], "right", where, element)});
  }
  return c;
}

SynthesisConstraints SynthesisConstraints::load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("{}: cannot open the constraints file", path.string());
  std::ostringstream buffer;
  buffer << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(buffer.str());
  } catch (const nlohmann::json::exception& e) {
    fail("{}: not valid JSON (truncated?): {}", path.string(), e.what());
  }
  return fromJson(j, path.string());
}

void SynthesisConstraints::save(const std::filesystem::path& path) const {
  writeFileAtomically(path, toJson().dump(2) + "\n");
}

void SynthesisConstraints::validate(const TileSynthesisOptions& options, int exemplarWidth, int exemplarHeight) const {
  if (!empty() && options.method != "four-step")
    fail("constraints: method '{}' takes no constraints (only four-step does)", options.method);
  const int w = options.tileSize, h = options.edgeHeight, n = h / 2;
  const int tiles = tileCount(options.set, options.colours);
  for (std::size_t i = 0; i < features.size(); ++i) {
    const FeatureMask& f = features[i];
    if (f.width < 1 || f.height < 1 || f.mask.size() != static_cast<std::size_t>(f.width) * f.height)
      fail("constraints: features[{}] '{}' has a {}×{} box and {} mask texels", i, f.name, f.width, f.height,
           f.mask.size());
    if (f.x < 0 || f.y < 0 || f.x + f.width > exemplarWidth || f.y + f.height > exemplarHeight)
      fail("constraints: features[{}] '{}' box ({}, {}) {}×{} is not inside the {}×{} exemplar", i, f.name, f.x, f.y,
           f.width, f.height, exemplarWidth, exemplarHeight);
  }
  // Pinned texels per strip (colour) and per tile: which placement holds each.
  std::vector<std::vector<int>> stripOwner(static_cast<std::size_t>(options.colours));
  std::vector<std::vector<int>> tileOwner(static_cast<std::size_t>(tiles));
  for (std::size_t i = 0; i < placements.size(); ++i) {
    const FeaturePlacement& p = placements[i];
    if (p.feature < 0 || p.feature >= static_cast<int>(features.size()))
      fail("constraints: placements[{}] uses feature {}, there are {}", i, p.feature, features.size());
    const FeatureMask& f = features[static_cast<std::size_t>(p.feature)];
    const bool edge = p.target == FeaturePlacement::Target::Edge;
    if (edge && (p.colour < 0 || p.colour >= options.colours))
      fail("constraints: placements[{}] is on colour {}, the set has {} colours", i, p.colour, options.colours);
    if (!edge && (p.tile < 0 || p.tile >= tiles))
      fail("constraints: placements[{}] is on tile {}, the set has {} tiles", i, p.tile, tiles);
    const int areaWidth = w, areaHeight = edge ? h : w;
    if (p.x < 0 || p.y < 0 || p.x + f.width > areaWidth || p.y + f.height > areaHeight)
      fail("constraints: placements[{}] box ({}, {}) {}×{} is not inside the {}×{} {}", i, p.x, p.y, f.width, f.height,
           areaWidth, areaHeight, edge ? "strip" : "tile");
    std::vector<int>& owner = edge ? stripOwner[static_cast<std::size_t>(p.colour)]
                                   : tileOwner[static_cast<std::size_t>(p.tile)];
    owner.resize(static_cast<std::size_t>(areaWidth) * areaHeight, -1);
    for (const PinnedTexel& t : pinnedTexels(f, p)) {
      if (edge && (t.x < n || t.x >= w - n))
        fail("constraints: placements[{}] pins strip texel ({}, {}) on a corner sample (s < {} or s ≥ {})", i, t.x,
             t.y, n, w - n);
      if (!edge && (t.x < n || t.y < n || t.x >= w - n || t.y >= w - n))
        fail("constraints: placements[{}] pins tile texel ({}, {}) on the frame (inside is [{}, {})²)", i, t.x, t.y, n,
             w - n);
      int& o = owner[static_cast<std::size_t>(t.y) * areaWidth + t.x];
      if (o >= 0)
        fail("constraints: placements[{}] and placements[{}] both pin {} texel ({}, {})", o, i, edge ? "strip" : "tile",
             t.x, t.y);
      o = static_cast<int>(i);
    }
  }
  std::vector<std::uint8_t> cornerSeen(static_cast<std::size_t>(options.colours), 0);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const CornerConstraint& c = corners[i];
    if (c.colour < 0 || c.colour >= options.colours)
      fail("constraints: corners[{}] is for colour {}, the set has {} colours", i, c.colour, options.colours);
    if (cornerSeen[static_cast<std::size_t>(c.colour)]++)
      fail("constraints: corners[{}] fixes colour {} a second time", i, c.colour);
    for (const auto& [name, s] : {std::pair{"left", c.left}, std::pair{"right", c.right}})
      if (s.x < 0 || s.y < 0 || s.x + n > exemplarWidth || s.y + h > exemplarHeight)
        fail("constraints: corners[{}].{} ({}, {}) is not a {}×{} block inside the {}×{} exemplar", i, name, s.x, s.y,
             n, h, exemplarWidth, exemplarHeight);
  }
}

}  // namespace btf::engine
