// The GLSL mirror of RenderSurface::locate (shaders/render_surface.glsl)
// against the CPU's, field by field, on the arrays uploaded as the renderer
// uploads them (compute/gpu_render_data.h): a polycube dressing (cells from
// several charts, triangles spanning several cells, turned frames) and a UV
// dressing, at random interior points and on triangle corners and edges,
// where the cell lookup clamps. On lavapipe with validation.
#include "compute/commands.h"
#include "compute/gpu_render_data.h"
#include "compute/pipeline.h"
#include "engine/mesh/procedural.h"
#include "engine/render/render_surface.h"
#include "engine/tiling/dressing.h"
#include "gpu_test.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace btf::compute {
namespace {

using RenderSurfaceGpuTest = testing::GpuTest;

struct LocateConstants {
  std::uint32_t count, tileSize, tilesPerCell, pad0;
};

struct Query {
  int triangle;
  float b1, b2;
};

// Interior points plus the corners and edge midpoints of every triangle.
std::vector<Query> queriesOf(const engine::RenderSurface& s, int perTriangle, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<Query> out;
  for (int t = 0; t < s.triangleCount(); ++t) {
    for (const auto& [b1, b2] : {std::pair{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}, {0.5f, 0.0f}, {0.5f, 0.5f}})
      out.push_back({t, b1, b2});
    for (int k = 0; k < perTriangle; ++k) {
      float b1 = unit(rng), b2 = unit(rng);
      if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
      out.push_back({t, b1, b2});
    }
  }
  return out;
}

struct Mismatches {
  int queries = 0, integerFields = 0;  // queries with some integer field different
  double maxFrame = 0, maxPosition = 0;
};

Mismatches compareLocate(Context& context, const engine::RenderSurface& surface, int tileSize, const char* what) {
  const std::vector<Query> queries = queriesOf(surface, 12, 5);
  std::vector<std::uint32_t> packed;
  for (const Query& q : queries)
    for (std::uint32_t w : {static_cast<std::uint32_t>(q.triangle), std::bit_cast<std::uint32_t>(q.b1),
                            std::bit_cast<std::uint32_t>(q.b2), 0u})
      packed.push_back(w);
  const auto count = static_cast<std::uint32_t>(queries.size());
  GpuSurface gpu = uploadSurface(context, surface);
  Buffer in = uploadStorage(context, packed.data(), packed.size() * sizeof(std::uint32_t));
  Buffer out = createBuffer(context, std::size_t{count} * 20 * sizeof(std::uint32_t),
                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Device);
  ComputePipeline pipeline = createComputePipeline(context, "render_locate_test");
  const LocateConstants constants{count, static_cast<std::uint32_t>(tileSize),
                                  static_cast<std::uint32_t>(surface.tilesPerCell), 0};
  submitAndWait(context, [&](VkCommandBuffer cmd) {
    dispatch(cmd, pipeline, count, 1, constants,
             {in, gpu.vertices, gpu.indices, gpu.triangles, gpu.cellTable, gpu.cells, out});
    hostReadBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT);
  });
  std::vector<std::uint32_t> results(std::size_t{count} * 20);
  readbackBuffer(context, out, results.data(), results.size() * sizeof(std::uint32_t));
  destroyPipeline(context, pipeline);
  destroyBuffer(context, in);
  destroyBuffer(context, out);
  destroySurface(context, gpu);

  Mismatches m;
  m.queries = static_cast<int>(count);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const engine::SurfacePoint p = surface.locate(queries[i].triangle, queries[i].b1, queries[i].b2, tileSize);
    const std::uint32_t* r = results.data() + 20 * i;
    const int frameTurns = surface.cells[static_cast<std::size_t>(p.cell)].frameTurns;
    if (static_cast<int>(r[0]) != p.cell || static_cast<int>(r[1]) != p.tileId || static_cast<int>(r[2]) != p.texelX ||
        static_cast<int>(r[3]) != p.texelY || static_cast<int>(r[4]) != frameTurns)
      ++m.integerFields;
    auto at = [&](int k) {
      return Eigen::Vector3d(std::bit_cast<float>(r[5 + 3 * k]), std::bit_cast<float>(r[6 + 3 * k]),
                             std::bit_cast<float>(r[7 + 3 * k]));
    };
    m.maxPosition = std::max(m.maxPosition, (at(0) - p.position).cwiseAbs().maxCoeff());
    for (int k = 0; k < 3; ++k)
      m.maxFrame = std::max(m.maxFrame, (at(k + 1) - p.worldToTile.row(k).transpose()).cwiseAbs().maxCoeff());
  }
  std::printf("%s: %d queries, %d with a different cell/tile/texel/turn, max |Δ position| %.2e, max |Δ frame| %.2e\n",
              what, m.queries, m.integerFields, m.maxPosition, m.maxFrame);
  return m;
}

// Tolerances: the same float arithmetic on both sides up to contraction into
// fused multiply-adds, so a query whose (u, v) lies within rounding of a cell
// or texel edge may land on the other side (expected: none or a handful), and
// frames agree to a few float ulps.
TEST_F(RenderSurfaceGpuTest, PolycubeDressingLocatesLikeTheCpu) {
  engine::DressOptions options;
  options.targetCells = 120;
  options.tiling = {engine::TileSet::Surface96, 2, 4};
  const engine::Dressing dressing =
      engine::dressMesh(engine::makeRoundedCube(6, 1.0, 0.4), options, "rounded cube").dressing;
  ASSERT_EQ(dressing.param, engine::DressParam::Polycube);
  for (int tilesPerCell : {1, 3}) {
    const engine::RenderSurface surface = engine::buildRenderSurface(dressing, tilesPerCell, "rounded cube");
    int multiCell = 0;
    for (const engine::RenderTriangle& t : surface.triangles) multiCell += t.width * t.height > 1;
    ASSERT_GT(multiCell, 10) << "the test wants triangles that span several chart squares";
    const std::string what = "polycube rounded cube, " + std::to_string(tilesPerCell) + " tiles per cell";
    const Mismatches m = compareLocate(context(), surface, 16, what.c_str());
    EXPECT_LE(m.integerFields, m.queries / 1000);
    EXPECT_LT(m.maxPosition, 1e-5);
    EXPECT_LT(m.maxFrame, 1e-5);
  }
}

TEST_F(RenderSurfaceGpuTest, UvDressingLocatesLikeTheCpu) {
  engine::TriangleMesh mesh = engine::makeTorus(24, 12);
  for (Eigen::Vector2d& uv : mesh.uvs) uv = Eigen::Vector2d(8 * uv.x(), 3 * uv.y());
  const engine::Dressing dressing = engine::dressFromUvMesh(mesh, {engine::TileSet::Surface96, 2, 9});
  const engine::RenderSurface surface = engine::buildRenderSurface(dressing, 2, "torus");
  const Mismatches m = compareLocate(context(), surface, 8, "uv torus");
  EXPECT_LE(m.integerFields, m.queries / 1000);
  EXPECT_LT(m.maxPosition, 1e-5);
  EXPECT_LT(m.maxFrame, 1e-5);
}

}  // namespace
}  // namespace btf::compute
