#include "engine/mesh/procedural.h"
#include "engine/mesh/topology.h"
#include "engine/mesh/validation.h"
#include "engine/util/error.h"
#include "mesh_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace btf::engine {
namespace {

struct Shape {
  int genus, loops, triangles;
};

// Everything a procedural closed shape promises: one component, manifold,
// consistently and outward oriented, no degenerate triangles.
Shape checkShape(const TriangleMesh& mesh, bool closed) {
  checkMeshIndices(mesh, "procedural");
  const MeshTopology topo(mesh);
  const ValidationReport report = validateMesh(mesh, topo);
  EXPECT_TRUE(report.ok()) << report.summary(mesh);
  EXPECT_EQ(topo.componentCount(), 1);
  EXPECT_EQ(topo.components()[0].closed, closed);
  if (closed) {
    EXPECT_GT(signedVolume(mesh), 0.0);
  }
  // Stored normals agree with the winding (their mean over the corners: on a
  // coarse faceted surface one corner's smooth normal may lean past 90°).
  if (mesh.hasNormals()) {
    for (int t = 0; t < mesh.triangleCount(); ++t) {
      const auto& n = mesh.normals;
      const Triangle& c = mesh.normalTriangles[t];
      EXPECT_GT(faceNormal(mesh, t).dot(n[c[0]] + n[c[1]] + n[c[2]]), 0.0) << t;
    }
  }
  return {topo.components()[0].genus, static_cast<int>(topo.boundaryLoops().size()), mesh.triangleCount()};
}

TEST(Procedural, PlaneHasIntegerGridUvsAndOneBoundary) {
  // 3 × 2 cells, 2 quads per cell side: 6 × 4 quads, 48 triangles.
  const TriangleMesh plane = makePlane(3, 2, 2, 0.5);
  const Shape s = checkShape(plane, false);
  EXPECT_EQ(s.genus, 0);
  EXPECT_EQ(s.loops, 1);
  EXPECT_EQ(s.triangles, 48);
  EXPECT_EQ(MeshTopology(plane).boundaryLoops()[0].size(), 20u);  // perimeter of a 6 × 4 grid
  for (int v = 0; v < plane.vertexCount(); ++v)
    EXPECT_EQ(plane.positions[v].head<2>(), 0.5 * plane.uvs[v]);  // uv in cells, position in cellSize units
  for (int t = 0; t < plane.triangleCount(); ++t) EXPECT_GT(faceNormal(plane, t).z(), 0.0);
}

TEST(Procedural, CubeSphereIsASphere) {
  const TriangleMesh sphere = makeCubeSphere(8, 2.0);
  const Shape s = checkShape(sphere, true);
  EXPECT_EQ(s.genus, 0);
  EXPECT_EQ(s.triangles, 12 * 64);
  EXPECT_EQ(sphere.vertexCount(), 6 * 64 + 2);
  for (const auto& p : sphere.positions) EXPECT_NEAR(p.norm(), 2.0, 1e-12);
  EXPECT_NEAR(signedVolume(sphere), 4.0 / 3.0 * std::numbers::pi * 8.0, 0.05 * 33.5);
}

TEST(Procedural, TorusHasGenusOneAndSeamedUvs) {
  const TriangleMesh torus = makeTorus(24, 12, 1.0, 0.3);
  const Shape s = checkShape(torus, true);
  EXPECT_EQ(s.genus, 1);
  EXPECT_EQ(s.triangles, 2 * 24 * 12);
  EXPECT_EQ(torus.uvs.size(), 25u * 13u);
  const double exact = 2.0 * std::numbers::pi * std::numbers::pi * 1.0 * 0.09;
  EXPECT_NEAR(signedVolume(torus), exact, 0.08 * exact);  // inscribed polygons lose ~6%
  EXPECT_THROW(makeTorus(24, 12, 0.3, 1.0), Error);
}

TEST(Procedural, RoundedCube) {
  const TriangleMesh cube = makeRoundedCube(10, 1.0, 0.25);
  const Shape s = checkShape(cube, true);
  EXPECT_EQ(s.genus, 0);
  EXPECT_EQ(s.triangles, 1200);
  for (const auto& p : cube.positions) EXPECT_LE(p.cwiseAbs().maxCoeff(), 1.0 + 1e-12);
  EXPECT_GT(signedVolume(cube), 0.9 * 8.0 - 0.5);
  checkShape(makeRoundedCube(3, 1.0, 1.0), true);  // the sphere limit
}

TEST(Procedural, ThreeHolesHasGenusThree) {
  const TriangleMesh holes = makeThreeHoles();
  const Shape s = checkShape(holes, true);
  EXPECT_EQ(s.genus, 3);
  EXPECT_GE(s.triangles, 5000);
  EXPECT_LE(s.triangles, 20000);
  // Relaxed marching tetrahedra: no slivers (raw output goes down to ~2°).
  double minAngle = 180.0;
  for (int t = 0; t < holes.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& a = holes.positions[holes.triangles[t][k]];
      const Eigen::Vector3d u = (holes.positions[holes.triangles[t][(k + 1) % 3]] - a).normalized();
      const Eigen::Vector3d v = (holes.positions[holes.triangles[t][(k + 2) % 3]] - a).normalized();
      minAngle = std::min(minAngle, std::acos(std::clamp(u.dot(v), -1.0, 1.0)) * 180.0 / std::numbers::pi);
    }
  EXPECT_GT(minAngle, 10.0);
  const BoundingBox box = boundingBox(holes);
  EXPECT_NEAR(box.max.x(), 1.5, 0.05);
  EXPECT_NEAR(box.max.z(), 0.3, 0.05);
  // Coarsest allowed resolution still resolves the three holes.
  EXPECT_EQ(checkShape(makeThreeHoles(16), true).genus, 3);
}

TEST(Procedural, Deterministic) {
  const TriangleMesh a = makeThreeHoles(24), b = makeThreeHoles(24);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.positions, b.positions);
}

}  // namespace
}  // namespace btf::engine
