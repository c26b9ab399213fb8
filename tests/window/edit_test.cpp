// `btftile edit` in a real window (issue #7 part 5; label `window`, run under
// `xvfb-run -a` on lavapipe with BTFTILE_VALIDATION=1 by scripts/test.sh): a
// command script segments two holes of a small `holes` exemplar, drags one
// onto an edge, the other onto an edge of the other colour, then the first
// into a tile interior, undoes and redoes that, and saves. Checked: each
// drag's re-synthesis report lists exactly the strips and tiles the change
// affects; the saved constraints hold the expected placements; the saved
// tile set equals synthesizeTiles(..., constraints) (what `btftile synth
// --constraints` runs) table for table; the screenshot is not blank; and not
// one validation message. Skipped, with the reason, without a display.
//
// Sizes keep it fast on lavapipe: holes at 64², 2 × 2 SH bands, Planar16 with
// w = 32, h = 16 (one full synthesis ≈ 2–3 s on the CPU).
#include "apps/btftile/edit_app.h"
#include "apps/btftile/edit_model.h"
#include "apps/btftile/edit_script.h"
#include "engine/btf/directions.h"
#include "engine/btf/synthetic.h"
#include "engine/codec/compressor.h"
#include "engine/codec/fit_backend.h"
#include "engine/edit/segmentation.h"
#include "engine/synth/btftiles_file.h"
#include "engine/synth/exemplar.h"
#include "engine/synth/tile_synthesis.h"
#include "tests/gpu/gpu_test.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

namespace btf::app {
namespace {

constexpr int kSize = 64, kBands = 2, kTile = 32, kEdge = 16;

struct Folder {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("btftile_edit_test_" + std::to_string(::getpid()));
  Folder() { std::filesystem::create_directories(path); }
  ~Folder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

engine::ShBtf holesShBtf(const std::filesystem::path& folder) {
  const engine::SyntheticSource source(
      engine::SyntheticBtf::fromSpec({{"preset", "holes"}, {"size", kSize}, {"seed", 1}}),
      engine::DirectionSet::ubo2003(), engine::DirectionSet::ubo2003());
  engine::CompressOptions options;
  options.lightBands = options.viewBands = kBands;
  options.quiet = true;
  options.heldOutDirections = 0;
  options.evalTexels = 64;
  engine::CpuFitBackend fit;
  engine::compressBtf(source, folder / "holes.shbtf", options, fit);
  return engine::loadShBtf(folder / "holes.shbtf");
}

EditModelOptions modelOptions(const Folder& folder) {
  EditModelOptions o;
  o.synthesis.set = engine::TileSet::Planar16;
  o.synthesis.tileSize = kTile;
  o.synthesis.edgeHeight = kEdge;
  o.synthesis.seed = 1;
  o.synthesis.quiet = true;
  o.exemplarPath = folder.path / "holes.shbtf";
  o.tilesPath = folder.path / "edited.btftiles";
  o.constraintsPath = folder.path / "edited.json";
  return o;
}

// A hole to seed a flood fill in: the darkest texel of the rendering whose
// 17 × 17 neighbourhood lies inside the exemplar and is clear of `taken`.
std::array<int, 2> darkHole(const engine::ExemplarImage& image, const std::vector<engine::FeatureMask>& taken) {
  std::array<int, 2> best{-1, -1};
  float darkest = 1e30f;
  for (int y = 8; y < image.height - 8; ++y)
    for (int x = 8; x < image.width - 8; ++x) {
      bool clear = true;
      for (const engine::FeatureMask& f : taken)
        clear = clear && (x < f.x - 8 || x >= f.x + f.width + 8 || y < f.y - 8 || y >= f.y + f.height + 8);
      const float luminance = image.at(x, y).dot(engine::kLuminanceWeights);
      if (clear && luminance < darkest) {
        darkest = luminance;
        best = {x, y};
      }
    }
  return best;
}

// Canonical ids with colour c on some side.
std::vector<int> tilesWithColour(int colour) {
  std::vector<int> ids;
  for (int t = 0; t < engine::tileCount(engine::TileSet::Planar16); ++t)
    for (const engine::SideSignature& s : engine::tileSignature(engine::TileSet::Planar16, t).sides)
      if (s.colour == colour) {
        ids.push_back(t);
        break;
      }
  return ids;
}

void run(EditApp& app, const std::string& text) {
  for (const EditScriptLine& line : parseEditScript(text)) {
    runEditScriptLine(app, line, "test script");
    app.present(1);
  }
}

TEST(EditWindow, ScriptedSegmentDragUndoRedoSave) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"))
    GTEST_SKIP() << "no display (DISPLAY unset): the window tests run under `xvfb-run -a`";
  const Folder folder;
  const engine::ShBtf shbtf = holesShBtf(folder.path);
  EditModel model(shbtf, modelOptions(folder));
  // Unconstrained at first: everything synthesized.
  EXPECT_EQ(model.lastReport().tiles.size(), 16u);

  auto log = std::make_shared<compute::MessageLog>();
  EditAppOptions appOptions;
  appOptions.visible = false;
  appOptions.quiet = true;
  appOptions.screenshots = folder.path;
  appOptions.log = log;
  std::unique_ptr<EditApp> app;
  try {
    app = std::make_unique<EditApp>(model, appOptions);
  } catch (const Error& e) {
    const std::string what = e.what();
    for (const char* reason : {"GLFW could not start", "no Vulkan device", "cannot present"})
      if (what.find(reason) != std::string::npos) GTEST_SKIP() << what;
    throw;
  }

  // Segment: flood fill from the two darkest holes.
  run(*app, "light 30 0\n");
  const auto h1 = darkHole(model.rawExemplarView(), {});
  run(*app, fmt::format("segment flood {} {} 3 hole1\n", h1[0], h1[1]));
  const auto h2 = darkHole(model.rawExemplarView(), model.document().constraints().features);
  run(*app, fmt::format("segment flood {} {} 3 hole2\n", h2[0], h2[1]));
  const auto& features = model.document().constraints().features;
  ASSERT_EQ(features.size(), 2u);
  for (const engine::FeatureMask& f : features) {
    EXPECT_GE(engine::featureArea(f), 9) << f.name;
    EXPECT_LE(f.width, kTile - kEdge) << f.name << ": a hole is smaller than the strip between the corners";
    EXPECT_LE(f.height, kEdge) << f.name;
  }

  // The flood tool's click (the pointer path) makes the same feature as the
  // script's segment line; removing it restores the two holes.
  const auto click = app->layout().exemplarToWindow(h1[0] + 0.5, h1[1] + 0.5);
  run(*app, fmt::format("tool flood\nthreshold 3\npress {} {}\nrelease {} {}\n", click[0], click[1], click[0],
                        click[1]));
  ASSERT_EQ(features.size(), 3u) << model.status();
  EXPECT_EQ(features[2].mask, features[0].mask);
  EXPECT_EQ(features[2].x, features[0].x);
  EXPECT_EQ(features[2].y, features[0].y);
  run(*app, fmt::format("remove {}\ntool drag\n", features[2].name));
  ASSERT_EQ(features.size(), 2u);

  // Drag hole1 onto the south side of tile 0, its grabbed texel on the row
  // next to the edge (colour 0, '+': half A): the
  // first placement switches to constrained synthesis, so everything is redone.
  const engine::SideSignature south0 = engine::tileSignature(engine::TileSet::Planar16, 0).sides[engine::kSouth];
  run(*app, "drag hole1 to tile 0 16 0\n");
  ASSERT_EQ(model.document().constraints().placements.size(), 1u) << model.status();
  EXPECT_EQ(model.lastReport().tiles.size(), 16u);

  // hole2 onto the south side of tile 15 (colour 1): strip 1 and the tiles
  // with colour 1 on a side, nothing else.
  const engine::SideSignature south15 = engine::tileSignature(engine::TileSet::Planar16, 15).sides[engine::kSouth];
  ASSERT_NE(south0.colour, south15.colour);
  run(*app, "drag hole2 to tile 15 16 0\n");
  ASSERT_EQ(model.document().constraints().placements.size(), 2u) << model.status();
  EXPECT_EQ(model.lastReport().strips, std::vector<int>{south15.colour});
  EXPECT_EQ(model.lastReport().tiles, tilesWithColour(south15.colour));
  EXPECT_NE(model.status().find("re-synthesized 1 strips"), std::string::npos) << model.status();

  // hole1 into the interior of tile 5: that tile alone.
  run(*app, "drag hole1 to tile 5 16 16\n");
  ASSERT_EQ(model.document().constraints().placements.size(), 3u) << model.status();
  EXPECT_TRUE(model.lastReport().strips.empty());
  EXPECT_EQ(model.lastReport().tiles, std::vector<int>{5});

  // Undo and redo the interior drop: tile 5 each time.
  const engine::SynthesisConstraints three = model.document().constraints();
  run(*app, "undo\n");
  EXPECT_EQ(model.document().constraints().placements.size(), 2u);
  EXPECT_EQ(model.lastReport().tiles, std::vector<int>{5});
  run(*app, "redo\nexpect-placements 3\nexpect-failures 0\n");
  EXPECT_EQ(model.document().constraints(), three);
  EXPECT_EQ(model.lastReport().tiles, std::vector<int>{5});

  run(*app, "save\nscreenshot edit_test\n");

  // The saved constraints: the placements as dropped. The drop texel of each
  // gesture holds the feature's grabbed (mask) texel.
  const engine::SynthesisConstraints saved = engine::SynthesisConstraints::load(folder.path / "edited.json");
  EXPECT_EQ(saved, three);
  const auto& p = saved.placements;

  using Target = engine::FeaturePlacement::Target;
  EXPECT_EQ(p[0].feature, 0);
  EXPECT_EQ(p[0].target, Target::Edge);
  EXPECT_EQ(p[0].colour, south0.colour);
  EXPECT_TRUE(features[0].contains(16 - p[0].x, kEdge / 2 - p[0].y));  // strip texel (16, h/2)
  EXPECT_LT(p[0].y, kEdge / 2);  // straddles the edge: on both tiles that meet there
  EXPECT_GT(p[0].y + features[0].height, kEdge / 2);
  EXPECT_EQ(p[1].feature, 1);
  EXPECT_EQ(p[1].target, Target::Edge);
  EXPECT_EQ(p[1].colour, south15.colour);
  EXPECT_TRUE(features[1].contains(16 - p[1].x, kEdge / 2 - p[1].y));
  EXPECT_EQ(p[2].feature, 0);
  EXPECT_EQ(p[2].target, Target::Interior);
  EXPECT_EQ(p[2].tile, 5);
  EXPECT_TRUE(features[0].contains(16 - p[2].x, 16 - p[2].y));

  // The saved tile set is the fresh constrained synthesis, table for table.
  const engine::RotatedExemplars exemplars(engine::Exemplar::fromShBtf(shbtf), kBands, kBands);
  const engine::SynthesizedTileSet fresh = engine::synthesizeTiles(exemplars, model.options().synthesis, saved);
  ASSERT_EQ(fresh.tiles.size(), model.session().tiles().tiles.size());
  for (std::size_t t = 0; t < fresh.tiles.size(); ++t)
    EXPECT_EQ(fresh.tiles[t].texels, model.session().tiles().tiles[t].texels) << "tile " << t;
  const engine::TileLibrary file = engine::loadBtfTiles(folder.path / "edited.btftiles");
  const engine::TileLibrary expected = engine::makeTileLibrary(fresh, exemplars, nlohmann::json::object());
  EXPECT_EQ(file.table.sources, expected.table.sources);
  EXPECT_EQ(file.table.indices, expected.table.indices);
  EXPECT_EQ(file.table.values, expected.table.values);
  // Every pinned texel of the interior placement is the feature's exemplar texel.
  const engine::FeatureMask& f0 = features[0];
  for (int by = 0; by < f0.height; ++by)
    for (int bx = 0; bx < f0.width; ++bx)
      if (f0.contains(bx, by)) {
        const engine::TexelSource s = fresh.tiles[5].texels[static_cast<std::size_t>(p[2].y + by) * kTile + p[2].x + bx];
        EXPECT_EQ(s, (engine::TexelSource{static_cast<std::uint16_t>(f0.x + bx), static_cast<std::uint16_t>(f0.y + by), 0}));
      }

  // The tile views show each texel as the packed tile set reconstructs it:
  // turned texels (strip halves on the sides) included, so the turn's sign is
  // right. Tolerance: the 8-bit quantization of the two files' ranges.
  model.setLight(50, 30);
  model.setView(20, 100);
  const Eigen::Vector3d l = directionFromAngles(50, 30), v = directionFromAngles(20, 100);
  int turned = 0;
  for (int t = 0; t < 16; ++t)
    for (int y = 0; y < kTile; ++y)
      for (int x = 0; x < kTile; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * kTile + x;
        turned += fresh.tiles[static_cast<std::size_t>(t)].texels[i].quarterTurns != 0;
        const Eigen::Vector3f want = expected.evaluate(t, x, y, l, v);
        const float* got = model.tileViews()[static_cast<std::size_t>(t)].data() + 3 * i;
        for (int c = 0; c < 3; ++c)
          ASSERT_NEAR(got[c], want[c], 0.02 * std::abs(want[c]) + 0.01) << "tile " << t << " texel " << x << "," << y;
      }
  EXPECT_GT(turned, 1000);

  // A tuning preview shows without a commit; committing the old tuning ends it.
  const std::size_t depth = model.document().undoDepth();
  model.previewTuning({150, 1.5, 1});
  EXPECT_EQ(model.document().undoDepth(), depth);
  EXPECT_NE(model.exemplarView().rgb, model.rawExemplarView().rgb);
  model.tune(model.document().tuning());
  EXPECT_EQ(model.document().undoDepth(), depth);
  EXPECT_EQ(model.exemplarView().rgb, model.rawExemplarView().rgb);

  // The screenshot: the window's size, many colours (exemplar, tiles, panel).
  ASSERT_TRUE(std::filesystem::exists(folder.path / "edit_test.png"));
  EXPECT_EQ(app->capturedWidth(), appOptions.width);
  EXPECT_EQ(app->capturedHeight(), appOptions.height);
  std::set<std::uint32_t> colours;
  const std::vector<std::uint8_t>& rgba = app->capturedRgba();
  for (std::size_t i = 0; i + 3 < rgba.size(); i += 4)
    colours.insert(rgba[i] | rgba[i + 1] << 8 | static_cast<std::uint32_t>(rgba[i + 2]) << 16);
  EXPECT_GT(colours.size(), 200u);
  app.reset();
  EXPECT_EQ(log->count(), 0u) << "validation messages:" << compute::testing::joinMessages(*log);
}

TEST(EditScript, ParsesWordsAndSkipsComments) {
  const auto lines = parseEditScript("# a comment\n\nlight 30 45  # trailing\n  undo\n");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].number, 3);
  EXPECT_EQ(lines[0].words, (std::vector<std::string>{"light", "30", "45"}));
  EXPECT_EQ(lines[1].number, 4);
  EXPECT_EQ(lines[1].words, std::vector<std::string>{"undo"});
}

}  // namespace
}  // namespace btf::app
