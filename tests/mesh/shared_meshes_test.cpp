// The shared test meshes: their topology as measured, so a reader or
// topology change that alters it is caught.
#include "engine/mesh/mesh_io.h"
#include "engine/mesh/topology.h"
#include "engine/mesh/validation.h"
#include "mesh_test_util.h"

#include <gtest/gtest.h>

namespace btf::engine {
namespace {

struct Measured {
  int vertices, triangles, components, genus, loops;
  bool ok;
};

Measured measure(const char* name) {
  LoadReport report;
  const TriangleMesh mesh = loadMesh(testing::sharedMesh(name), {}, &report);
  const MeshTopology topo(mesh);
  const ValidationReport validation = validateMesh(mesh, topo);
  int genus = 0;
  for (const ComponentInfo& c : topo.components()) genus += c.genus;
  std::printf("%s: %d vertices (%d read, %d welded), %d triangles, %d components, genus %d, %d boundary loops: %s\n",
              name, mesh.vertexCount(), report.verticesRead, report.weldedVertices, mesh.triangleCount(),
              topo.componentCount(), genus, static_cast<int>(topo.boundaryLoops().size()),
              validation.summary(mesh).c_str());
  return {mesh.vertexCount(), mesh.triangleCount(), topo.componentCount(), genus,
          static_cast<int>(topo.boundaryLoops().size()), validation.ok()};
}

TEST(SharedMeshes, Bunny) {
  const Measured m = measure("bunny.obj");
  EXPECT_EQ(m.vertices, 14290);
  EXPECT_EQ(m.triangles, 28576);
  EXPECT_EQ(m.components, 1);
  EXPECT_EQ(m.genus, 0);
  EXPECT_EQ(m.loops, 0);
  EXPECT_TRUE(m.ok);
}

TEST(SharedMeshes, ThreeHoles) {
  const Measured m = measure("3holes.obj");
  EXPECT_EQ(m.vertices, 1987);
  EXPECT_EQ(m.triangles, 3982);
  EXPECT_EQ(m.components, 1);
  EXPECT_EQ(m.genus, 3);
  EXPECT_EQ(m.loops, 0);
  EXPECT_TRUE(m.ok);
}

TEST(SharedMeshes, Laurana) {
  // Open: a disk (genus 0, one boundary loop).
  const Measured m = measure("Laurana.obj");
  EXPECT_EQ(m.vertices, 14578);
  EXPECT_EQ(m.triangles, 28944);
  EXPECT_EQ(m.components, 1);
  EXPECT_EQ(m.genus, 0);
  EXPECT_EQ(m.loops, 1);
  EXPECT_TRUE(m.ok);
}

}  // namespace
}  // namespace btf::engine
