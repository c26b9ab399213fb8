// The viewer in a real window (label `window`, run under `xvfb-run -a` on
// lavapipe by scripts/test.sh): a few frames of a tiny dressed plane, a tile
// set switch by an injected key event that leaves every dressing array byte-
// identical, a screenshot of the right size that is not blank, and not one
// validation message. Skipped, with the reason, without a display.
#include "apps/btftile/viewer_app.h"
#include "engine/image/image.h"
#include "engine/render/scene.h"
#include "engine/render/scene_data.h"
#include "engine/tiling/dressing_file.h"
#include "engine/util/srgb.h"
#include "tests/gpu/gpu_test.h"
#include "viewer_scene.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <tuple>

namespace btf::app {
namespace {

// Every byte of what dressing an object means: the dressing file encoding
// (cells, tile ids, rotations, mesh) and the RenderSurface arrays.
std::string dressingBytes(const engine::SceneData& data) {
  std::string bytes;
  auto append = [&bytes](const auto& vector) {
    bytes.append(reinterpret_cast<const char*>(vector.data()), vector.size() * sizeof(vector[0]));
  };
  for (const engine::SceneObjectData& o : data.objects) {
    bytes += engine::encodeDressing(o.dressing);
    append(o.surface.vertices);
    append(o.surface.indices);
    append(o.surface.triangles);
    append(o.surface.cellTable);
    append(o.surface.cells);
    bytes += std::to_string(o.surface.tilesPerCell);
  }
  return bytes;
}

bool haveDisplay() { return std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY"); }

// The viewer on `data`, or null with the reason in `skip` when this machine
// cannot open a window with a presenting Vulkan device.
std::unique_ptr<Viewer> openViewer(engine::SceneData data, const ViewerOptions& options, std::string& skip) {
  try {
    return std::make_unique<Viewer>(std::move(data), options);
  } catch (const Error& e) {
    // No X server behind DISPLAY, or no Vulkan driver that presents: the
    // machine cannot run window tests, which is not the viewer's failure.
    const std::string what = e.what();
    for (const char* reason : {"GLFW could not start", "no Vulkan device", "cannot present"})
      if (what.find(reason) != std::string::npos) {
        skip = what;
        return nullptr;
      }
    throw;
  }
}

ViewerOptions testOptions(const std::shared_ptr<compute::MessageLog>& log, bool overlay) {
  ViewerOptions options;
  options.quiet = true;
  options.visible = false;
  options.overlay = overlay;
  options.log = log;
  return options;
}

// Number of pixels whose RGBA bytes differ.
std::size_t differingPixels(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t n = 0;
  for (std::size_t p = 0; p + 3 < a.size() && p + 3 < b.size(); p += 4) n += std::memcmp(&a[p], &b[p], 4) != 0;
  return n;
}

TEST(Viewer, SwitchesTileSetsWithoutTouchingTheDressingAndScreenshots) {
  if (!haveDisplay()) GTEST_SKIP() << "no display (DISPLAY unset): the window tests run under `xvfb-run -a`";
  compute::testing::useTestEnvironmentDefaults();
  const testing::ViewerScene files("switch");
  engine::SceneData data = engine::loadSceneData(engine::loadScene(files.scenePath()), true);
  ASSERT_EQ(data.objects.size(), 1u);
  ASSERT_EQ(data.objects[0].tileSets.size(), 2u);
  const std::string before = dressingBytes(data);
  // The loaded tile libraries themselves: a switch must not reload or remake them.
  std::vector<const engine::TileLibrary*> libraries;
  for (const auto& t : data.objects[0].tileSets) libraries.push_back(t.get());
  std::vector<std::uint8_t> presented;

  auto log = std::make_shared<compute::MessageLog>();
  {
    std::string skip;
    const std::unique_ptr<Viewer> viewer = openViewer(std::move(data), testOptions(log, true), skip);
    if (!viewer) GTEST_SKIP() << skip;
    const char* validation = std::getenv("BTFTILE_VALIDATION");  // set to 1 unless the caller chose
    if (validation && std::string(validation) == "1") {
      EXPECT_TRUE(viewer->context().validationEnabled());
    }
    EXPECT_EQ(viewer->width(), 160);
    EXPECT_EQ(viewer->height(), 120);
    ASSERT_TRUE(viewer->frame());
    ASSERT_TRUE(viewer->frame());
    EXPECT_EQ(viewer->sceneData().objects[0].activeTileSet, 0);
    viewer->handleKey('2');  // GLFW's key code of the digit keys is their ASCII code
    EXPECT_EQ(viewer->sceneData().objects[0].activeTileSet, 1);
    viewer->handleKey('7');  // no object has a seventh set: nothing changes
    EXPECT_EQ(viewer->sceneData().objects[0].activeTileSet, 1);
    viewer->dragCamera(30, -10);
    viewer->dragLight(-20, 15);
    ASSERT_TRUE(viewer->frame());
    EXPECT_EQ(dressingBytes(viewer->sceneData()), before);

    viewer->run(2, files.path("shot.png"));
    EXPECT_EQ(viewer->stats().frames, 5);
    EXPECT_EQ(dressingBytes(viewer->sceneData()), before);
    ASSERT_EQ(viewer->capturedWidth(), 160);
    ASSERT_EQ(viewer->capturedRgba().size(), 160u * 120u * 4u);
    presented = viewer->capturedRgba();
    for (std::size_t i = 0; i < libraries.size(); ++i)
      EXPECT_EQ(viewer->sceneData().objects[0].tileSets[i].get(), libraries[i]);
  }
  EXPECT_EQ(log->count(), 0u) << "validation messages:" << compute::testing::joinMessages(*log);

  ASSERT_TRUE(std::filesystem::exists(files.path("shot.png")));
  const engine::Image shot = engine::readImage(files.path("shot.png"));
  EXPECT_EQ(shot.width, 160);
  EXPECT_EQ(shot.height, 120);
  // Not blank: the plane, its tiles and the overlay give many colours and a
  // wide range of values.
  std::set<std::tuple<float, float, float>> colours;
  float lo = 1, hi = 0;
  for (int y = 0; y < shot.height; ++y)
    for (int x = 0; x < shot.width; ++x) {
      const Eigen::Vector3f c = shot.at(x, y);
      colours.insert({c.x(), c.y(), c.z()});
      lo = std::min(lo, c.minCoeff());
      hi = std::max(hi, c.maxCoeff());
    }
  EXPECT_GE(colours.size(), 32u);
  EXPECT_GT(hi - lo, 0.2f);
  // The file holds exactly the presented frame (8-bit sRGB codes round-trip).
  std::size_t mismatches = 0;
  for (int y = 0; y < shot.height; ++y)
    for (int x = 0; x < shot.width; ++x)
      for (int c = 0; c < 3; ++c)
        mismatches += engine::encodeSrgb8(shot.at(x, y)[c]) !=
                      presented[(static_cast<std::size_t>(y) * shot.width + x) * 4 + static_cast<std::size_t>(c)];
  EXPECT_EQ(mismatches, 0u);
}

// The switch reaches the renderer: the plane looks different under set 1, and
// switching back gives the first frame again, byte for byte (nothing else
// changed on the way). Then effect toggles and a resize.
TEST(Viewer, SwitchingTileSetsChangesTheImageAndSwitchingBackRestoresIt) {
  if (!haveDisplay()) GTEST_SKIP() << "no display (DISPLAY unset): the window tests run under `xvfb-run -a`";
  compute::testing::useTestEnvironmentDefaults();
  const testing::ViewerScene files("back");
  auto log = std::make_shared<compute::MessageLog>();
  {
    std::string skip;
    const std::unique_ptr<Viewer> viewer = openViewer(
        engine::loadSceneData(engine::loadScene(files.scenePath()), true), testOptions(log, false), skip);
    if (!viewer) GTEST_SKIP() << skip;
    ASSERT_TRUE(viewer->frame(true));
    const std::vector<std::uint8_t> first = viewer->capturedRgba();
    std::size_t covered = 0;  // pixels brighter than the black background
    for (std::size_t p = 0; p < first.size(); p += 4) covered += first[p] + first[p + 1] + first[p + 2] > 0;
    ASSERT_GT(covered, first.size() / 4 / 10) << "the plane covers less than a tenth of the frame";

    viewer->handleKey('2');
    ASSERT_TRUE(viewer->frame(true));
    EXPECT_GT(differingPixels(viewer->capturedRgba(), first), covered / 2);
    viewer->handleKey('1');
    ASSERT_TRUE(viewer->frame(true));
    EXPECT_EQ(differingPixels(viewer->capturedRgba(), first), 0u);

    // Toggling shadows of the point light plans a BVH and shadow rays; turning
    // the environment off drops its pass; the frame still renders.
    EffectToggles toggles = viewer->toggles();
    toggles.shadows[0] = 1;
    toggles.enabled[1] = 0;
    viewer->setToggles(toggles);
    EXPECT_TRUE(viewer->plan().buildsBvh);
    EXPECT_FALSE(viewer->plan().has(engine::PassKind::ShEnvironment));
    ASSERT_TRUE(viewer->frame(true));
    EXPECT_GT(differingPixels(viewer->capturedRgba(), first), covered / 2);

    // A resized window rebuilds the swapchain; frames follow the new size.
    viewer->setWindowSize(200, 100);
    for (int i = 0; i < 3 && viewer->capturedWidth() != 200; ++i) ASSERT_TRUE(viewer->frame(true));
    EXPECT_EQ(viewer->capturedWidth(), 200);
    EXPECT_EQ(viewer->capturedHeight(), 100);
    EXPECT_EQ(viewer->width(), 200);
  }
  EXPECT_EQ(log->count(), 0u) << "validation messages:" << compute::testing::joinMessages(*log);
}

}  // namespace
}  // namespace btf::app
