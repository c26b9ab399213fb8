// The editing commands of issue #7 (paper §3.3, Fig. 7) from the command line:
// `btftile tune` (colour tuning in the SH coefficients, engine/edit/colour_tuning.h)
// writes a valid .shbtf and fails cleanly — naming the option or file, leaving
// no output behind; `btftile synth --constraints` (docs/constraints.md) takes a
// small valid constraints file and names a malformed one; `btftile edit --help`
// works without a display. Inputs are a random in-memory SH-BTF written by the
// engine, so the test needs no shared data.
#include "cli_test_util.h"

#include "engine/edit/colour_tuning.h"
#include "engine/edit/exemplar_view.h"
#include "engine/synth/btftiles_file.h"
#include "tests/edit/edit_test_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <initializer_list>

namespace btf::test {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Expects `run` to have failed with an error message holding every one of `parts`.
void expectError(const CliResult& run, std::initializer_list<const char*> parts) {
  EXPECT_NE(run.exitCode, 0) << run.output;
  for (const char* part : parts) EXPECT_TRUE(contains(run.output, part)) << part << "\n" << run.output;
}

// Expects `run` to have succeeded, printing every one of `parts`; returns whether it succeeded.
bool expectSuccess(const CliResult& run, std::initializer_list<const char*> parts) {
  EXPECT_EQ(run.exitCode, 0) << run.output;
  for (const char* part : parts) EXPECT_TRUE(contains(run.output, part)) << part << "\n" << run.output;
  return run.exitCode == 0;
}

// The names of the files in `dir` (not recursive), sorted.
std::vector<std::string> filesIn(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// 24 × 24 texels, 2 × 2 SH bands: small enough for a 16-texel planar16 set.
void writeExemplar(const ScratchDir& dir) {
  engine::saveShBtf(dir / "in.shbtf", engine::testing::randomShBtf(24, 24, 2, 11));
}

TEST(TuneCli, WritesAValidShBtf) {
  ScratchDir dir("edit-cli-tune");
  writeExemplar(dir);
  ASSERT_TRUE(expectSuccess(runCli({"tune", "in.shbtf", "-o", "grey.shbtf", "--saturation", "0"}, dir.path()),
                            {"tuned in.shbtf -> grey.shbtf"}));
  const engine::ShBtf input = engine::loadShBtf(dir / "in.shbtf");
  const engine::ShBtf tuned = engine::loadShBtf(dir / "grey.shbtf");
  EXPECT_EQ(tuned.shape().width, input.shape().width);
  EXPECT_EQ(tuned.shape().height, input.shape().height);
  EXPECT_EQ(tuned.shape().lightBands, input.shape().lightBands);
  EXPECT_EQ(tuned.shape().viewBands, input.shape().viewBands);
  // Saturation 0 turns every colour grey, up to the 8-bit requantization: the
  // mean chroma (linear RGB distance from grey) drops by far more than 90 %.
  const Eigen::Vector3d light(0, 0, 1), view(0, 0, 1);
  const double before = engine::meanChroma(engine::renderExemplar(input, light, view));
  const double after = engine::meanChroma(engine::renderExemplar(tuned, light, view));
  EXPECT_GT(before, 0.01);
  EXPECT_LT(after, 0.1 * before) << "before " << before << ", after " << after;
}

TEST(TuneCli, HelpAndErrors) {
  ScratchDir dir("edit-cli-tune-errors");
  writeExemplar(dir);
  expectSuccess(runCli({"tune", "--help"}, dir.path()), {"--hue", "--saturation", "--gain", "--keep"});
  expectError(runCli({"tune", "in.shbtf", "-o", "out.shbtf", "--saturation", "-1"}, dir.path()),
              {"--saturation", "saturation -1"});
  expectError(runCli({"tune", "missing.shbtf", "-o", "out.shbtf", "--hue", "30"}, dir.path()),
              {"missing.shbtf: no such file"});
  // Neither failure left an output (or a temporary file) behind.
  EXPECT_EQ(filesIn(dir.path()), std::vector<std::string>{"in.shbtf"});
}

// docs/constraints.md: a 2 × 2 feature of the exemplar pinned across edge
// colour 0 (straddling the centre line t = h/2 = 2, clear of the corner
// samples: 2 ≤ s < 14) and into the interior of tile 0 (inside the frame).
const char* kConstraints = R"({
  "format": "btftile-constraints",
  "version": 1,
  "features": [{"name": "dot", "x": 5, "y": 7, "mask": ["11", "11"]}],
  "placements": [
    {"feature": 0, "target": "edge", "colour": 0, "x": 6, "y": 1},
    {"feature": 0, "target": "interior", "tile": 0, "x": 7, "y": 7}
  ]
})";

std::vector<std::string> synthArgs(const std::string& constraints, const std::string& output) {
  return {"synth",          "in.shbtf", "-o",    output, "--set", "planar16", "--tile-size", "16", "--edge-height",
          "4",              "--gpu",    "off",   "--rank", "4",   "--constraints", constraints};
}

TEST(SynthCli, ConstraintsFile) {
  ScratchDir dir("edit-cli-synth");
  writeExemplar(dir);
  std::ofstream(dir / "pins.json") << kConstraints;
  ASSERT_TRUE(expectSuccess(runCli(synthArgs("pins.json", "tiles.btftiles"), dir.path()),
                            {"constraints pins.json: 2 feature placements"}));
  const engine::TileLibrary library = engine::loadBtfTiles(dir / "tiles.btftiles");
  EXPECT_EQ(library.tileCount(), 16);
  EXPECT_EQ(library.tileSize(), 16);
  EXPECT_EQ(library.metadata.value("constraints", ""), "pins.json");
  EXPECT_EQ(library.metadata.value("pinnedFeatures", 0), 2);

  std::ofstream(dir / "bad.json") << R"({"features": [{"x": 5, "y": 7, "mask": ["11", "1x"]}]})";
  expectError(runCli(synthArgs("bad.json", "bad.btftiles"), dir.path()), {"bad.json: features[0].mask[1]"});
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.btftiles"));
}

TEST(EditCli, Help) {
  ScratchDir dir("edit-cli-help");
  expectSuccess(runCli({"edit", "--help"}, dir.path()),
                {"exemplar", "--tiles", "--constraints", "--script", "--frames"});
}

}  // namespace
}  // namespace btf::test
