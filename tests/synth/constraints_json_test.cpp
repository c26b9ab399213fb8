// The synthesis constraints file (docs/constraints.md, paper §3.3): JSON
// round trip, atomic save and load, and one test per validation error, each
// message naming the element and the problem.
#include "engine/synth/synthesis_constraints.h"

#include "engine/synth/tile_synthesis.h"
#include "engine/util/error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <unistd.h>

namespace btf::engine {

namespace {

// w 32, h 16 (corner samples s < 8 or s ≥ 24, frame inside [8, 24)²), 2 colours, Planar16.
TileSynthesisOptions options() {
  TileSynthesisOptions o;
  o.set = TileSet::Planar16;
  o.colours = 2;
  o.tileSize = 32;
  o.edgeHeight = 16;
  return o;
}

constexpr int kExemplar = 64;

FeatureMask ring() {
  FeatureMask f;
  f.name = "ring";
  f.x = 10, f.y = 20, f.width = 4, f.height = 3;
  f.mask = {0, 1, 1, 0,  //
            1, 0, 0, 1,  //
            0, 1, 1, 0};
  return f;
}

SynthesisConstraints valid() {
  SynthesisConstraints c;
  c.features = {ring()};
  c.placements.push_back({0, FeaturePlacement::Target::Edge, 1, 0, 10, 7});
  c.placements.push_back({0, FeaturePlacement::Target::Interior, 0, 5, 12, 12});
  c.corners.push_back({0, {3, 4}, {40, 41}});
  return c;
}

// The call throws btf::Error whose message contains every one of `parts`.
void expectError(const std::function<void()>& call, std::initializer_list<std::string> parts) {
  try {
    call();
    ADD_FAILURE() << "no error; expected one containing '" << *parts.begin() << "'";
  } catch (const Error& e) {
    for (const std::string& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

void expectInvalid(const SynthesisConstraints& c, std::initializer_list<std::string> parts,
                   const TileSynthesisOptions& o = options()) {
  expectError([&] { c.validate(o, kExemplar, kExemplar); }, parts);
}

std::filesystem::path tempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()) + ".json");
}

}  // namespace

TEST(ConstraintsJson, RoundTripsThroughJsonAndFiles) {
  const SynthesisConstraints c = valid();
  EXPECT_FALSE(c.empty());
  EXPECT_NO_THROW(c.validate(options(), kExemplar, kExemplar));
  const nlohmann::json j = c.toJson();
  EXPECT_EQ(j["features"][0]["mask"][1], "1001");  // readable rows of '0'/'1'
  EXPECT_EQ(j["placements"][0]["target"], "edge");
  EXPECT_EQ(j["placements"][1]["tile"], 5);
  EXPECT_EQ(SynthesisConstraints::fromJson(j, "test"), c);

  const std::filesystem::path path = tempFile("btftile-constraints");
  c.save(path);
  EXPECT_EQ(SynthesisConstraints::load(path), c);
  std::filesystem::remove(path);

  SynthesisConstraints unplaced;
  unplaced.features = {ring()};
  EXPECT_TRUE(unplaced.empty());
  EXPECT_EQ(SynthesisConstraints::fromJson(nlohmann::json::object(), "x"), SynthesisConstraints{});
}

TEST(ConstraintsJson, BadFilesNameTheFileAndTheElement) {
  const std::filesystem::path path = tempFile("btftile-constraints-bad");
  const std::string text = valid().toJson().dump(2);
  {
    std::ofstream out(path);
    out << text.substr(0, text.size() / 2);  // truncated
  }
  expectError([&] { SynthesisConstraints::load(path); }, {path.string(), "not valid JSON"});
  std::filesystem::remove(path);
  expectError([&] { SynthesisConstraints::load(path); }, {path.string(), "cannot open"});

  nlohmann::json j = valid().toJson();
  j["features"][0]["mask"][1] = "10x1";
  expectError([&] { SynthesisConstraints::fromJson(j, "c.json"); }, {"c.json", "features[0].mask[1]", "'x'"});
  j = valid().toJson();
  j["features"][0]["mask"][2] = "01";
  expectError([&] { SynthesisConstraints::fromJson(j, "c.json"); }, {"features[0].mask[2]", "2 texels"});
  j = valid().toJson();
  j["placements"][1].erase("tile");
  expectError([&] { SynthesisConstraints::fromJson(j, "c.json"); }, {"placements[1]", "'tile'"});
  j = valid().toJson();
  j["placements"][0]["target"] = "corner";
  expectError([&] { SynthesisConstraints::fromJson(j, "c.json"); }, {"placements[0].target", "'corner'"});
  j = valid().toJson();
  j["placements"][0]["x"] = "ten";
  expectError([&] { SynthesisConstraints::fromJson(j, "c.json"); }, {"placements[0].x", "must be an integer"});
  j["placements"][0]["x"] = 1e20;
  expectError([&] { SynthesisConstraints::fromJson(j, "c.json"); }, {"placements[0].x", "must be an integer"});
  j = valid().toJson();
  j["features"][0]["name"] = 5;
  expectError([&] { SynthesisConstraints::fromJson(j, "c.json"); }, {"features[0].name", "wrong type"});
  j = valid().toJson();
  j["corners"][0]["left"] = {1, 2, 3};
  expectError([&] { SynthesisConstraints::fromJson(j, "c.json"); }, {"corners[0].left", "[x, y]"});
  j = valid().toJson();
  j["version"] = 9;
  expectError([&] { SynthesisConstraints::fromJson(j, "c.json"); }, {"c.json", "version 9"});
  j = valid().toJson();
  j["placements"] = 3;
  expectError([&] { SynthesisConstraints::fromJson(j, "c.json"); }, {"'placements' is not a list"});
}

TEST(ConstraintsJson, EachValidationErrorNamesTheElement) {
  SynthesisConstraints c = valid();
  c.features[0].x = kExemplar - 3;
  expectInvalid(c, {"features[0] 'ring'", "not inside the 64×64 exemplar"});
  c = valid();
  c.features[0].mask.pop_back();
  expectInvalid(c, {"features[0]", "11 mask texels"});
  c = valid();
  c.placements[1].feature = 4;
  expectInvalid(c, {"placements[1]", "feature 4"});
  c = valid();
  c.placements[0].colour = 2;
  expectInvalid(c, {"placements[0]", "colour 2", "2 colours"});
  c = valid();
  c.placements[1].tile = 16;
  expectInvalid(c, {"placements[1]", "tile 16", "16 tiles"});
  c = valid();
  c.placements[0].y = 14;  // 3 rows from 14 leave the 16-row strip
  expectInvalid(c, {"placements[0]", "not inside the 32×16 strip"});
  c = valid();
  c.placements[0].x = 6;  // mask texel (6, 8) is on the left corner sample
  expectInvalid(c, {"placements[0]", "corner sample"});
  c = valid();
  c.placements[0].x = 21;  // mask texel (24, 8) is on the right corner sample
  expectInvalid(c, {"placements[0]", "corner sample"});
  c = valid();
  c.placements[1].x = 21;  // mask texel (24, 13) is on the frame
  expectInvalid(c, {"placements[1]", "on the frame"});
  c = valid();
  c.placements.push_back({0, FeaturePlacement::Target::Edge, 1, 0, 11, 6});  // (11, 7) is pinned by both
  expectInvalid(c, {"placements[0] and placements[2]", "strip texel (11, 7)"});
  c = valid();
  c.placements.push_back({0, FeaturePlacement::Target::Edge, 1, 0, 12, 7});  // boxes overlap, masks do not
  EXPECT_NO_THROW(c.validate(options(), kExemplar, kExemplar));
  c = valid();
  c.placements.push_back({0, FeaturePlacement::Target::Edge, 0, 0, 10, 7});  // another colour: no overlap
  EXPECT_NO_THROW(c.validate(options(), kExemplar, kExemplar));
  c = valid();
  c.corners[0].colour = 3;
  expectInvalid(c, {"corners[0]", "colour 3"});
  c = valid();
  c.corners.push_back({0, {0, 0}, {1, 1}});
  expectInvalid(c, {"corners[1]", "second time"});
  c = valid();
  c.corners[0].right = {60, 10};  // an 8-wide sample from x = 60 leaves the exemplar
  expectInvalid(c, {"corners[0].right", "8×16"});
  TileSynthesisOptions diamond = options();
  diamond.method = "diamond";
  expectInvalid(valid(), {"diamond", "only four-step"}, diamond);
  EXPECT_NO_THROW(SynthesisConstraints{}.validate(diamond, kExemplar, kExemplar));
}

}  // namespace btf::engine
