// The per-pixel shading (btf_shading.h) against independent formulas: point
// and directional lights against TileLibrary::evaluate, the SH environment
// against a hemisphere quadrature of f(l, v)·L(l), the per-vertex variant
// against the per-pixel one at a vertex.
#include "engine/render/btf_shading.h"

#include "engine/light/environment_sh.h"
#include "engine/light/procedural_sky.h"
#include "engine/mesh/procedural.h"
#include "engine/sh/hemisphere.h"
#include "engine/sh/rotation.h"
#include "tests/render/render_test_util.h"
#include "tests/tiling/polycube_test_maps.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <set>

namespace btf::engine {
namespace {

double relativeError(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).norm() / std::max(1e-30, b.norm());
}

struct Fixture {
  Dressing dressing = dressFromPolycubeMap(testing::cubeSphereMap(3, 6), {TileSet::Surface96, 2, 11});
  RenderSurface surface = buildRenderSurface(dressing, 2, "cube");
  TileLibrary tiles = testing::randomTileLibrary(4, 3, 8, 5);
};

TEST(BtfShading, LocalLightsMatchTileLibraryEvaluate) {
  const Fixture fx;
  const Eigen::Vector3d eye(2.5, 1.9, 3.1);
  PreparedLocalLight point;
  point.point = true;
  point.position = Eigen::Vector3d(-1.5, 2.8, 2.2);
  point.power = Eigen::Vector3d(3, 2, 1);
  PreparedLocalLight sun;
  sun.point = false;
  sun.direction = Eigen::Vector3d(0.3, 0.8, 0.5).normalized();
  sun.power = Eigen::Vector3d(1, 1.5, 2);
  int lit = 0;
  for (int t = 0; t < fx.surface.triangleCount(); t += 5) {
    const SurfacePoint p = fx.surface.locate(t, 0.25, 0.35, fx.tiles.tileSize());
    const Eigen::Vector3d v = (eye - p.position).normalized();
    const ViewTexel texel = viewTexel(fx.tiles, p, v);
    const Eigen::Vector3d l = (point.position - p.position).normalized();
    const double d2 = (point.position - p.position).squaredNorm();
    const Eigen::Vector3d expectedPoint =
        fx.tiles.evaluate(p.tileId, p.texelX, p.texelY, p.worldToTile * l, p.worldToTile * v).cast<double>()
            .cwiseProduct(point.power) / d2;
    const Eigen::Vector3d expectedSun =
        fx.tiles.evaluate(p.tileId, p.texelX, p.texelY, p.worldToTile * sun.direction, p.worldToTile * v)
            .cast<double>().cwiseProduct(sun.power);
    const Eigen::Vector3d gotPoint = localLightRadiance(texel, p, point);
    const Eigen::Vector3d gotSun = localLightRadiance(texel, p, sun);
    if (expectedPoint.norm() == 0) {
      EXPECT_EQ(gotPoint.norm(), 0);
    } else {
      EXPECT_LT(relativeError(gotPoint, expectedPoint), 1e-5) << "triangle " << t;
      ++lit;
    }
    if (expectedSun.norm() == 0) EXPECT_EQ(gotSun.norm(), 0);
    else EXPECT_LT(relativeError(gotSun, expectedSun), 1e-5) << "triangle " << t;
    DirectionalLight sampled{sun.direction, sun.power};
    EXPECT_LT((directionalRadiance(texel, p, sampled) - gotSun).norm(), 1e-12);
  }
  EXPECT_GT(lit, 5);
}

// L_o = ∫_H f(l, v) L(l) dl with L the environment's SH expansion seen in the
// tile frame; the quadrature is exact for the products of these bands (the
// float frame is orthonormal to ~1e-7, which shRotation projects away).
Eigen::Vector3d quadratureEnvironment(const ViewTexel& texel, const SurfacePoint& p, const EnvironmentSh& sh) {
  const HemisphereQuadrature q = hemisphereQuadratureForBands(std::max(sh.bands, texel.lightBands) + 1);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int s = 0; s < q.size(); ++s) {
    const Eigen::Vector3d& l = q.directions[static_cast<std::size_t>(s)];
    sum += q.weights[static_cast<std::size_t>(s)] *
           btfValue(texel, l).cwiseProduct(sh.evaluate(p.worldToTile.transpose() * l));
  }
  return sum;
}

PreparedShEnvironment prepared(const EnvironmentSh& sh, int maxLightBands) {
  PreparedShEnvironment env;
  env.bands = sh.bands;
  env.coefficients = sh.coefficients;
  env.autocorrelation = hemisphericalAutocorrelation(std::max(sh.bands, maxLightBands));
  return env;
}

TEST(BtfShading, ShEnvironmentIsTheHemisphereIntegral) {
  const Fixture fx;
  const EnvironmentMap sky = proceduralSky({.height = 32});
  const Eigen::Vector3d eye(2.5, 1.9, 3.1);
  for (int bands : {3, 4, 5}) {  // fewer, as many and more than the BTF's 4 light bands
    const EnvironmentSh sh = projectEnvironment(sky, bands);
    const PreparedShEnvironment env = prepared(sh, fx.tiles.lightBands());
    int shaded = 0;
    for (int t = 0; t < fx.surface.triangleCount(); t += 9) {
      const SurfacePoint p = fx.surface.locate(t, 0.4, 0.3, fx.tiles.tileSize());
      const ViewTexel texel = viewTexel(fx.tiles, p, (eye - p.position).normalized());
      if (!texel.visible) continue;
      const Eigen::Vector3d expected = quadratureEnvironment(texel, p, sh);
      EXPECT_LT(relativeError(shEnvironmentRadiance(texel, p, env), expected), 1e-6) << bands << " bands";
      ++shaded;
    }
    EXPECT_GT(shaded, 5);
  }
}

TEST(BtfShading, PerVertexEqualsPerPixelAtVertices) {
  Fixture fx;
  // Every chart → tile turn occurs (locate and the per-vertex path both read it).
  for (std::size_t c = 0; c < fx.surface.cells.size(); ++c) fx.surface.cells[c].frameTurns = static_cast<int>(c % 4);
  const EnvironmentSh sh = projectEnvironment(proceduralSky({.height = 32}), 5);
  const PreparedShEnvironment env = prepared(sh, fx.tiles.lightBands());
  const int kl = fx.tiles.lightBands() * fx.tiles.lightBands();
  std::set<int> turns;
  for (int t = 0; t < fx.surface.triangleCount(); t += 3) {
    const SurfacePoint p = fx.surface.locate(t, 0, 0, fx.tiles.tileSize());  // corner 0
    // A view from every side of the cube, so cells of all orientations are seen.
    const Eigen::Vector3d toEye = (p.normal() + Eigen::Vector3d(0.3, -0.2, 0.25)).normalized();
    const ViewTexel texel = viewTexel(fx.tiles, p, toEye);
    if (!texel.visible) continue;
    const RenderVertex& v = fx.surface.vertices[fx.surface.indices[3 * static_cast<std::size_t>(t)]];
    std::vector<double> a(static_cast<std::size_t>(3 * kl));
    shEnvironmentVector(env, vertexChartFrame(v), fx.tiles.lightBands(), a.data());
    std::vector<float> perVertex(static_cast<std::size_t>(3 * kl));  // [i·3 + ch]
    for (int i = 0; i < kl; ++i)
      for (int ch = 0; ch < 3; ++ch)
        perVertex[static_cast<std::size_t>(i * 3 + ch)] = static_cast<float>(a[static_cast<std::size_t>(ch * kl + i)]);
    const int frameTurns = fx.surface.cells[static_cast<std::size_t>(p.cell)].frameTurns;
    turns.insert(frameTurns);
    EXPECT_LT(relativeError(shEnvironmentRadianceFromVertex(texel, perVertex.data(), frameTurns),
                            shEnvironmentRadiance(texel, p, env)),
              1e-5)
        << "triangle " << t << ", " << frameTurns << " turns";
  }
  EXPECT_EQ(turns.size(), 4u);  // the turn is exercised
}

TEST(BtfShading, BelowTheHorizonIsBlack) {
  const Fixture fx;
  const SurfacePoint p = fx.surface.locate(0, 0.3, 0.3, fx.tiles.tileSize());
  const ViewTexel behind = viewTexel(fx.tiles, p, -p.normal());
  EXPECT_FALSE(behind.visible);
  EXPECT_EQ(btfValue(behind, Eigen::Vector3d(0, 0, 1)).norm(), 0);
  const ViewTexel front = viewTexel(fx.tiles, p, p.normal());
  EXPECT_EQ(btfValue(front, Eigen::Vector3d(0.1, 0, -0.5).normalized()).norm(), 0);
}

}  // namespace
}  // namespace btf::engine
