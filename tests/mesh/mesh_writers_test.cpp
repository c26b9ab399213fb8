#include "engine/mesh/mesh_io.h"
#include "engine/mesh/procedural.h"
#include "engine/util/error.h"
#include "mesh_test_util.h"

#include <gtest/gtest.h>

namespace btf::engine {
namespace {

TEST(SaveObj, RoundTripsExactlyWithSeams) {
  const TriangleMesh torus = makeTorus(8, 5, 1.0, 0.3);
  const auto path = testing::testDir() / "torus.obj";
  saveObj(path, torus);
  LoadOptions raw;
  raw.weld = false;
  const TriangleMesh back = loadMesh(path, raw);
  EXPECT_EQ(back.positions, torus.positions);
  EXPECT_EQ(back.triangles, torus.triangles);
  EXPECT_EQ(back.uvs, torus.uvs);
  EXPECT_EQ(back.uvTriangles, torus.uvTriangles);
  EXPECT_EQ(back.normals, torus.normals);
  EXPECT_EQ(back.normalTriangles, torus.normalTriangles);
}

TEST(SavePly, SplitsSeamsAndWeldsBackOnLoad) {
  // The torus' UV seams split its 40 vertices into 54 PLY vertices; loading
  // with the default weld gives the original topology back.
  const TriangleMesh torus = makeTorus(8, 5, 1.0, 0.3);
  const auto dir = testing::testDir();
  saveMeshAny(dir / "torus.ply", torus);
  LoadReport report;
  const TriangleMesh back = loadMesh(dir / "torus.ply", {}, &report);
  EXPECT_EQ(report.verticesRead, 9 * 6);
  EXPECT_EQ(back.vertexCount(), 40);
  EXPECT_EQ(back.triangleCount(), torus.triangleCount());
  EXPECT_EQ(testing::genusOf(back), 1);
  ASSERT_TRUE(back.hasUvs());
  EXPECT_EQ(back.uvs.size(), torus.uvs.size());
  EXPECT_THROW(saveMeshAny(dir / "torus.stl", torus), Error);
}

}  // namespace
}  // namespace btf::engine
