// btftile render (issue #5): a scene file rendered to PNG and EXR on the CPU,
// --explain prints the plan (and renders nothing without -o), --width and
// --height override the scene, the summary names the passes, and errors name
// the bad option or file. Inputs are a procedural plane and a random tile
// library written by the engine, so the test needs no shared data.
#include "cli_test_util.h"

#include "engine/image/image.h"
#include "engine/mesh/procedural.h"
#include "tests/render/render_test_util.h"

#include <gtest/gtest.h>

#include <fstream>

namespace btf::test {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void writeScene(const ScratchDir& dir, bool shadows) {
  const engine::Dressing plane = engine::dressFromUvMesh(engine::makePlane(3, 3, 1), {engine::TileSet::Surface96, 2, 5});
  engine::saveDressing(dir / "plane.btfdress", plane);
  engine::saveBtfTiles(dir / "tiles.btftiles", engine::testing::randomTileLibrary(2, 2, 4, 1));
  std::ofstream(dir / "scene.json") << R"({
  "objects": [{"mesh": "procedural:plane", "dressing": "plane.btfdress", "tile_sets": ["tiles.btftiles"]}],
  "camera": {"position": [1.5, -2, 4], "target": [1.5, 1.5, 0], "up": [0, 0, 1]},
  "lights": [{"type": "point", "position": [1, 1, 3], "intensity": [5, 5, 5]},
             {"type": "environment", "map": "sky", "shadows": )"
                                    << (shadows ? "true" : "false") << R"(, "samples": 8, "sh_bands": 3}],
  "output": {"width": 48, "height": 36, "tone_map": "aces"}
})";
}

TEST(RenderCli, WritesPngAndExrWithASummary) {
  ScratchDir dir("render-cli");
  writeScene(dir, true);
  const CliResult png = runCli({"render", "scene.json", "-o", "out.png", "--device", "cpu"}, dir.path());
  ASSERT_EQ(png.exitCode, 0) << png.output;
  for (const char* part : {"raster", "sample-lights", "shadow-rays", "sampled-shading", "local", "shadow rays",
                           "end to end"})
    EXPECT_TRUE(contains(png.output, part)) << part << "\n" << png.output;
  const engine::Image image = engine::readImage(dir / "out.png");
  EXPECT_EQ(image.width, 48);
  EXPECT_EQ(image.height, 36);
  float brightest = 0;
  for (float v : image.rgb) brightest = std::max(brightest, v);
  EXPECT_GT(brightest, 0.0f);

  const CliResult exr =
      runCli({"-q", "render", "scene.json", "-o", "out.exr", "--device", "cpu", "--width", "20", "--height", "10"},
             dir.path());
  ASSERT_EQ(exr.exitCode, 0) << exr.output;
  EXPECT_TRUE(exr.output.empty()) << exr.output;
  const engine::Image linear = engine::readImage(dir / "out.exr");
  EXPECT_EQ(linear.width, 20);
  EXPECT_EQ(linear.height, 10);
}

TEST(RenderCli, ExplainPrintsThePlanOnly) {
  ScratchDir dir("render-cli-explain");
  writeScene(dir, false);
  const CliResult run = runCli({"render", "scene.json", "--explain"}, dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_TRUE(contains(run.output, "render plan:")) << run.output;
  EXPECT_TRUE(contains(run.output, "sh-project")) << run.output;
  EXPECT_TRUE(contains(run.output, "no Embree scene")) << run.output;
  EXPECT_FALSE(contains(run.output, "shadow-rays")) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));
}

TEST(RenderCli, ErrorsNameTheProblem) {
  ScratchDir dir("render-cli-errors");
  writeScene(dir, false);
  CliResult run = runCli({"render", "scene.json", "-o", "out.png", "--device", "tpu"}, dir.path());
  EXPECT_NE(run.exitCode, 0);
  EXPECT_TRUE(contains(run.output, "--device")) << run.output;
  run = runCli({"render", "scene.json", "-o", "out.tiff", "--device", "cpu"}, dir.path());
  EXPECT_NE(run.exitCode, 0);
  EXPECT_TRUE(contains(run.output, "out.tiff")) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.tiff"));
  std::filesystem::remove(dir / "tiles.btftiles");
  run = runCli({"render", "scene.json", "-o", "out.png", "--device", "cpu"}, dir.path());
  EXPECT_NE(run.exitCode, 0);
  EXPECT_TRUE(contains(run.output, "tiles.btftiles")) << run.output;
  run = runCli({"render", "missing.json", "-o", "out.png"}, dir.path());
  EXPECT_NE(run.exitCode, 0);
  EXPECT_TRUE(contains(run.output, "missing.json")) << run.output;
}

}  // namespace
}  // namespace btf::test
