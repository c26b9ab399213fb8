// Tile edges are not visible in renders of dressed meshes (issue #5
// acceptance; paper §3.2, Wang BTF tiles whose edges are synthesized to match
// across every tile pair, and §4.2 rendering). A synthetic preset is
// compressed and synthesized (four-step, small fast options) into a Surface96
// tile set, a plane and the bunny are dressed with it and rendered by the CPU
// reference renderer under a point light. Each covered pixel is classed by its
// G-buffer entry: on a tile edge when its tile texel is in the first or last
// row or column of the tile, or when its right or lower neighbour lies in
// another cell; otherwise interior. Its gradient energy is |∇I|² of the LINEAR
// radiance (sum over RGB) by forward differences, each difference counted only
// between two covered pixels. The acceptance bound: the mean energy on edge
// pixels is within 1.3× of the mean on the others.
#include "engine/btf/directions.h"
#include "engine/btf/synthetic.h"
#include "engine/codec/compressor.h"
#include "engine/codec/fit_backend.h"
#include "engine/codec/shbtf.h"
#include "engine/mesh/mesh_io.h"
#include "engine/mesh/procedural.h"
#include "engine/render/cpu_renderer.h"
#include "engine/synth/btftiles_file.h"
#include "engine/synth/rotated_exemplar.h"
#include "engine/synth/tile_synthesis.h"
#include "engine/tiling/dressing.h"
#include "tests/render/render_test_util.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

namespace btf::engine {
namespace {

constexpr int kBands = 3;
constexpr int kTileSize = 16;
constexpr int kEdgeHeight = 4;
constexpr double kMaxRatio = 1.3;  // issue #5 acceptance

// A Surface96 tile set synthesized from the wrinkles preset (48² exemplar,
// 3 × 3 SH bands, w 16, h 4), made once for the tests of this file.
const TileLibrary& synthesizedTiles() {
  static const TileLibrary library = [] {
    const testing::TempFolder folder("btftile-tile-edge-visibility");
    const DirectionSet dirs = DirectionSet::byName("ubo2003");
    const SyntheticSource source(SyntheticBtf::fromSpec({{"preset", "wrinkles"}, {"size", 48}, {"seed", 1}}), dirs,
                                 dirs);
    CompressOptions compress;
    compress.lightBands = compress.viewBands = kBands;
    compress.quiet = true;
    CpuFitBackend fit;
    const auto shbtf = folder.path / "wrinkles.shbtf";
    compressBtf(source, shbtf, compress, fit);
    const RotatedExemplars exemplars(Exemplar::fromShBtf(loadShBtf(shbtf)), kBands, kBands);
    TileSynthesisOptions synth;
    synth.set = TileSet::Surface96;
    synth.tileSize = kTileSize;
    synth.edgeHeight = kEdgeHeight;
    synth.patchSize = kTileSize;
    synth.refinePatches = 1;
    synth.quiet = true;
    return makeTileLibrary(synthesizeTiles(exemplars, synth), exemplars, nlohmann::json::object());
  }();
  return library;
}

struct EdgeEnergy {
  double edgeMean = 0, otherMean = 0;
  long edgePixels = 0, otherPixels = 0;
  double ratio() const { return edgeMean / otherMean; }
};

// Renders the scene on the CPU and splits the gradient energy as in the header.
EdgeEnergy measureEdgeEnergy(const Scene& scene) {
  const SceneData data = loadSceneData(scene, true);
  const RenderResult r = renderSceneCpu(data);
  const CameraView camera =
      makeCameraView(data.scene.camera, data.mesh.positions, data.scene.output.width, data.scene.output.height);
  RenderStats stats;
  const GBuffer g = castPrimaryRays(data, RayCaster(data.mesh), camera, 1, stats);
  const int w = camera.width, h = camera.height;
  const int last = data.objects[0].activeTiles().table.tileSize - 1;
  auto sameCell = [](const GBufferPixel& a, const GBufferPixel& b) {
    return a.object == b.object && a.point.cell == b.point.cell;
  };
  double edgeSum = 0, otherSum = 0;
  EdgeEnergy e;
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      const GBufferPixel& p = g.at(x, y);
      const GBufferPixel& right = g.at(x + 1, y);
      const GBufferPixel& down = g.at(x, y + 1);
      if (!p.covered()) continue;
      double energy = 0;
      bool any = false;
      const Eigen::Vector3f c = r.radiance.at(x, y);
      if (right.covered()) energy += (r.radiance.at(x + 1, y) - c).squaredNorm(), any = true;
      if (down.covered()) energy += (r.radiance.at(x, y + 1) - c).squaredNorm(), any = true;
      if (!any) continue;
      const SurfacePoint& s = p.point;
      const bool edge = s.texelX == 0 || s.texelX == last || s.texelY == 0 || s.texelY == last ||
                        (right.covered() && !sameCell(p, right)) || (down.covered() && !sameCell(p, down));
      (edge ? edgeSum : otherSum) += energy;
      ++(edge ? e.edgePixels : e.otherPixels);
    }
  e.edgeMean = e.edgePixels > 0 ? edgeSum / static_cast<double>(e.edgePixels) : 0;
  e.otherMean = e.otherPixels > 0 ? otherSum / static_cast<double>(e.otherPixels) : 0;
  return e;
}

void report(const char* what, const EdgeEnergy& e) {
  std::printf("%s: mean |grad I|^2 (linear RGB) on tile edges %.6g over %ld pixels, elsewhere %.6g over %ld pixels, "
              "ratio %.3f (bound %.1f)\n",
              what, e.edgeMean, e.edgePixels, e.otherMean, e.otherPixels, e.ratio(), kMaxRatio);
}

TEST(TileEdgeVisibility, PlaneEdgesCarryNoExtraGradientEnergy) {
  const testing::TempFolder folder("btftile-tile-edge-plane");
  // 6 × 6 cells of 16 texels seen from above: about 2 pixels per texel.
  const Dressing plane = dressFromUvMesh(makePlane(6, 6, 2), {TileSet::Surface96, kDefaultWangColours, 3});
  Scene scene = testing::sceneOf(folder.path, plane, synthesizedTiles(), 200, 200);
  scene.camera.autoFrame = false;
  scene.camera.position = Eigen::Vector3d(3, 2.5, 8);
  scene.camera.target = Eigen::Vector3d(3, 3, 0);
  scene.camera.up = Eigen::Vector3d::UnitY();
  scene.camera.fovDeg = 40;
  SceneLight light;
  light.position = Eigen::Vector3d(1.5, 2, 5);
  light.intensity = Eigen::Vector3d(30, 30, 30);
  scene.lights.push_back(light);
  const EdgeEnergy e = measureEdgeEnergy(scene);
  report("plane", e);
  ASSERT_GT(e.edgePixels, 1000);
  ASSERT_GT(e.otherPixels, 1000);
  EXPECT_LE(e.ratio(), kMaxRatio);
}

TEST(TileEdgeVisibility, BunnyEdgesCarryNoExtraGradientEnergy) {
  const auto path = std::filesystem::path(BTFTILE_SHARED_DIR) / "data" / "meshes" / "bunny.obj";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing (the shared test data)";
  const testing::TempFolder folder("btftile-tile-edge-bunny");
  DressOptions options;
  options.targetCells = 100;  // few, large cells: a tile texel covers about a pixel
  options.tiling = {TileSet::Surface96, kDefaultWangColours, 7};
  const Dressing bunny = dressMesh(loadMesh(path), options, "bunny.obj").dressing;
  Scene scene = testing::sceneOf(folder.path, bunny, synthesizedTiles(), 320, 240);
  scene.objects[0].mesh = path.string();
  Eigen::Vector3d lo = bunny.mesh.positions.front(), hi = lo;
  for (const Eigen::Vector3d& p : bunny.mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double radius = 0.5 * (hi - lo).norm();
  SceneLight light;
  light.position = 0.5 * (lo + hi) + radius * Eigen::Vector3d(1.0, 2.0, 2.0);
  light.intensity = Eigen::Vector3d::Constant(9 * radius * radius);
  scene.lights.push_back(light);
  const EdgeEnergy e = measureEdgeEnergy(scene);
  report("bunny", e);
  ASSERT_GT(e.edgePixels, 1000);
  ASSERT_GT(e.otherPixels, 1000);
  EXPECT_LE(e.ratio(), kMaxRatio);
}

}  // namespace
}  // namespace btf::engine
