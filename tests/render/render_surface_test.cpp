// RenderSurface::locate (render_surface.h) against the dressing it was built
// from: on a UV-grid plane and a polycube cube, the located cell is
// Dressing::cellAt, the tile texel is tileTexelOfCellTexel of the cell texel
// derived independently (from the lattice, not the chart table), and the tile
// frame is orthonormal and right-handed with the normal on the outside.
// Also loadSceneData (scene_data.h): files, concatenated mesh, errors.
#include "engine/render/render_surface.h"
#include "engine/render/scene_data.h"

#include "engine/mesh/procedural.h"
#include "engine/synth/seam_metrics.h"
#include "engine/util/error.h"
#include "tests/render/render_test_util.h"
#include "tests/tiling/polycube_test_maps.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <random>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

// Cell texel coordinate of cell coordinate x in [0, 1] with n repeats.
int cellTexel(double x, int n, int w) {
  const double f = n * x - std::floor(n * x);
  return std::clamp(static_cast<int>(std::floor(f * w)), 0, w - 1);
}

bool nearLattice(double x, int n, int w) {  // within 1e-3 texel of a texel border
  const double s = x * n * w;
  return std::abs(s - std::round(s)) < 1e-3;
}

// Checks `samples` random points of every triangle.
void checkLocate(const Dressing& d, int tilesPerCell, int tileSize, int samples) {
  const RenderSurface s = buildRenderSurface(d, tilesPerCell, "test");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0;
  for (int t = 0; t < d.mesh.triangleCount(); ++t)
    for (int k = 0; k < samples; ++k) {
      double b1 = unit(rng), b2 = unit(rng);
      if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
      const Eigen::Vector3d w(1 - b1 - b2, b1, b2);
      Eigen::Vector2d uv = Eigen::Vector2d::Zero();
      Eigen::Vector3d position = Eigen::Vector3d::Zero(), lattice = Eigen::Vector3d::Zero();
      for (int c = 0; c < 3; ++c) {
        uv += w[c] * d.mesh.uvs[idx(d.mesh.uvTriangles[idx(t)][idx(c)])];
        position += w[c] * d.mesh.positions[idx(d.mesh.triangles[idx(t)][idx(c)])];
        if (!d.lattice.empty()) lattice += w[c] * d.lattice[idx(d.mesh.triangles[idx(t)][idx(c)])];
      }
      const int cell = d.cellAt(t, uv);
      if (cell < 0) continue;
      const SurfacePoint p = s.locate(t, b1, b2, tileSize);
      ASSERT_EQ(p.cell, cell) << "triangle " << t;
      EXPECT_EQ(p.tileId, d.cellTiles[idx(cell)].tileId);
      EXPECT_LT((p.position - position).norm(), 1e-5);
      // Cell coordinates from the lattice (polycube) or the UV square (uv).
      const LatticeCell& lc = d.cells[idx(cell)];
      double cs = 0, ct = 0;
      if (d.param == DressParam::Uv) {
        cs = uv.x() - lc.origin.x();
        ct = uv.y() - lc.origin.y();
      } else {
        const Eigen::Vector3d rel = lattice - lc.origin.cast<double>();
        cs = rel.dot(lc.u.cast<double>());
        ct = rel.dot(lc.v.cast<double>());
      }
      if (nearLattice(cs, tilesPerCell, tileSize) || nearLattice(ct, tilesPerCell, tileSize)) continue;
      const auto [tx, ty] = tileTexelOfCellTexel(tileSize, d.cellTiles[idx(cell)].rotation,
                                                 cellTexel(cs, tilesPerCell, tileSize),
                                                 cellTexel(ct, tilesPerCell, tileSize));
      EXPECT_EQ(p.texelX, tx);
      EXPECT_EQ(p.texelY, ty);
      // Frame: orthonormal, right-handed.
      const Eigen::Matrix3d& f = p.worldToTile;
      EXPECT_LT((f * f.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-5);
      EXPECT_NEAR(f.determinant(), 1.0, 1e-5);
      ++checked;
    }
  EXPECT_GT(checked, d.mesh.triangleCount() * samples / 2);
}

TEST(RenderSurface, LocateOnUvPlaneMatchesTheDressing) {
  const Dressing d = dressFromUvMesh(makePlane(4, 3, 2), {TileSet::Surface96, 2, 5});
  checkLocate(d, 1, 8, 20);
  checkLocate(d, 3, 5, 20);
  // The plane's normal is +z, so the tile normal is +z everywhere.
  const RenderSurface s = buildRenderSurface(d, 1, "plane");
  EXPECT_NEAR(s.locate(0, 0.2, 0.3, 8).normal().z(), 1.0, 1e-6);
}

TEST(RenderSurface, LocateOnPolycubeCubeMatchesTheDressing) {
  const Dressing d = dressFromPolycubeMap(testing::cubeSphereMap(3, 6), {TileSet::Surface96, 2, 11});
  checkLocate(d, 1, 8, 10);
  checkLocate(d, 2, 4, 10);
  // Outward normals: the normal points away from the centre.
  const RenderSurface s = buildRenderSurface(d, 1, "cube");
  for (int t = 0; t < d.mesh.triangleCount(); t += 7) {
    const SurfacePoint p = s.locate(t, 1.0 / 3, 1.0 / 3, 8);
    EXPECT_GT(p.normal().dot(p.position.normalized()), 0.5) << "triangle " << t;
  }
}

TEST(SceneData, LoadsFilesAndConcatenatesObjects) {
  testing::TempFolder folder("btftile-scene-data");
  const Dressing plane = dressFromUvMesh(makePlane(2, 2, 1), {TileSet::Surface96, 2, 5});
  const TileLibrary tiles = testing::randomTileLibrary(2, 2, 4, 3);
  Scene scene = testing::sceneOf(folder.path, plane, tiles, 32, 24);
  scene.objects.push_back(scene.objects[0]);
  scene.lights.push_back({});
  SceneLight sky;
  sky.type = LightType::Environment;
  sky.builtinSky = true;
  scene.lights.push_back(sky);
  const SceneData data = loadSceneData(scene, true);
  ASSERT_EQ(data.objects.size(), 2u);
  EXPECT_EQ(data.mesh.triangleCount(), 2 * plane.mesh.triangleCount());
  EXPECT_EQ(data.objects[1].firstTriangle, plane.mesh.triangleCount());
  EXPECT_EQ(data.objectOf(plane.mesh.triangleCount() + 1), 1);
  EXPECT_EQ(data.localTriangle(plane.mesh.triangleCount() + 1), 1);
  // One file, one library, shared.
  EXPECT_EQ(data.objects[0].tileSets[0].get(), data.objects[1].tileSets[0].get());
  EXPECT_EQ(data.objects[0].activeTiles().table.values, tiles.table.values);
  EXPECT_FALSE(data.environments[0].has_value());
  ASSERT_TRUE(data.environments[1].has_value());
  EXPECT_GT(data.environments[1]->totalLuminousPower(), 0);

  // Errors name the file.
  Scene missing = scene;
  missing.objects[0].tileSets[0] = folder.path / "nope.btftiles";
  try {
    (void)loadSceneData(missing, true);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nope.btftiles"), std::string::npos) << e.what();
  }
  TileLibrary threeColours = tiles;
  threeColours.colours = 3;
  saveBtfTiles(folder.path / "three.btftiles", threeColours);
  Scene wrong = scene;
  wrong.objects[0].tileSets[0] = folder.path / "three.btftiles";
  EXPECT_THROW((void)loadSceneData(wrong, true), Error);
}

}  // namespace
}  // namespace btf::engine
