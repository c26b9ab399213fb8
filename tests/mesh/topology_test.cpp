#include "engine/mesh/repair.h"
#include "engine/mesh/topology.h"
#include "engine/mesh/validation.h"
#include "engine/mesh/weld.h"
#include "engine/util/error.h"
#include "mesh_test_util.h"

#include <gtest/gtest.h>

namespace btf::engine {
namespace {

TriangleMesh makeMesh(std::vector<Eigen::Vector3d> positions, std::vector<Triangle> triangles) {
  TriangleMesh mesh;
  mesh.positions = std::move(positions);
  mesh.triangles = std::move(triangles);
  return mesh;
}

//  3 ----- 2
//  |  B  / |
//  |   /   |      A = (0,1,2), B = (0,2,3), both counter-clockwise (+z)
//  | /  A  |
//  0 ----- 1
TriangleMesh square() {
  return makeMesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}});
}

// Tetrahedron with outward faces; vertex 3 on top.
TriangleMesh tetrahedron() {
  return makeMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}});
}

TEST(MeshTopology, SquareEdgesNeighboursAndLoop) {
  const MeshTopology topo(square());
  EXPECT_EQ(topo.edgeCount(), 5);
  EXPECT_EQ(topo.boundaryEdgeCount(), 4);
  const int diagonal = topo.findEdge(2, 0);
  ASSERT_GE(diagonal, 0);
  EXPECT_EQ(topo.edges()[diagonal].triangleCount, 2);
  EXPECT_EQ(topo.neighbour(0, 2), 1);  // side 2 of A runs 2 → 0
  EXPECT_EQ(topo.neighbour(1, 0), 0);  // side 0 of B runs 0 → 2
  EXPECT_EQ(topo.neighbour(0, 0), -1);
  EXPECT_EQ(std::vector<int>(topo.vertexTriangles(0).begin(), topo.vertexTriangles(0).end()), (std::vector<int>{0, 1}));
  ASSERT_EQ(topo.boundaryLoops().size(), 1u);
  EXPECT_EQ(topo.boundaryLoops()[0], (std::vector<int>{0, 1, 2, 3}));  // along the winding
  const ComponentInfo& c = topo.components()[0];
  EXPECT_EQ(c.eulerCharacteristic, 1);  // 4 - 5 + 2
  EXPECT_EQ(c.boundaryLoops, 1);
  EXPECT_EQ(c.genus, 0);
  EXPECT_FALSE(c.closed);
}

TEST(MeshTopology, TetrahedronAndTwoComponents) {
  TriangleMesh mesh = tetrahedron();
  TriangleMesh shifted = tetrahedron();
  for (auto& p : shifted.positions) p.x() += 5;
  mesh.append(shifted);
  const MeshTopology topo(mesh);
  ASSERT_EQ(topo.componentCount(), 2);
  for (const ComponentInfo& c : topo.components()) {
    EXPECT_EQ(c.vertexCount, 4);
    EXPECT_EQ(c.edgeCount, 6);
    EXPECT_EQ(c.eulerCharacteristic, 2);
    EXPECT_EQ(c.genus, 0);
    EXPECT_TRUE(c.closed && c.manifold && c.oriented);
  }
  EXPECT_EQ(topo.componentOf(5), 1);
  EXPECT_TRUE(topo.boundaryLoops().empty());
}

TEST(ValidateMesh, CleanMeshIsOk) {
  const ValidationReport report = validateMesh(tetrahedron());
  EXPECT_TRUE(report.ok()) << report.summary(tetrahedron());
  EXPECT_EQ(report.summary(tetrahedron()), "ok");
}

TEST(ValidateMesh, FindsEachProblem) {
  // Bowtie: two triangles touching only at vertex 0.
  //   2       3
  //   | \   / |
  //   1 - 0 - 4
  const TriangleMesh bowtie = makeMesh({{0, 0, 0}, {-1, 0, 0}, {-1, 1, 0}, {1, 1, 0}, {1, 0, 0}}, {{0, 2, 1}, {0, 4, 3}});
  const ValidationReport b = validateMesh(bowtie);
  ASSERT_EQ(b.nonManifoldVertices.size(), 1u);
  EXPECT_EQ(b.nonManifoldVertices[0].vertex, 0);
  EXPECT_EQ(b.nonManifoldVertices[0].fans, 2);
  EXPECT_EQ(b.components, 2);

  // Three triangles on edge 0-1.
  const TriangleMesh book = makeMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  const ValidationReport n = validateMesh(book);
  ASSERT_EQ(n.nonManifoldEdges.size(), 1u);
  EXPECT_EQ(n.nonManifoldEdges[0].v0, 0);
  EXPECT_EQ(n.nonManifoldEdges[0].v1, 1);
  EXPECT_EQ(n.nonManifoldEdges[0].triangles, (std::vector<int>{0, 1, 2}));

  // The square with B flipped: both triangles run the diagonal 2 → 0.
  TriangleMesh flipped = square();
  flipped.flipTriangle(1);
  const ValidationReport f = validateMesh(flipped);
  ASSERT_EQ(f.inconsistentEdges.size(), 1u);
  EXPECT_EQ(f.inconsistentEdges[0].v0, 0);
  EXPECT_EQ(f.inconsistentEdges[0].v1, 2);

  // A repeated index, a collinear triangle and a duplicate of A.
  TriangleMesh degenerate = square();
  degenerate.positions.emplace_back(2, 0, 0);
  degenerate.triangles.push_back({1, 1, 2});
  degenerate.triangles.push_back({0, 1, 4});
  degenerate.triangles.push_back({1, 2, 0});
  const ValidationReport d = validateMesh(degenerate);
  ASSERT_EQ(d.degenerateTriangles.size(), 2u);
  EXPECT_TRUE(d.degenerateTriangles[0].repeatedIndex);
  EXPECT_EQ(d.degenerateTriangles[1].triangle, 3);
  ASSERT_EQ(d.duplicateTriangles.size(), 1u);
  EXPECT_EQ(d.duplicateTriangles[0].triangle, 4);
  EXPECT_EQ(d.duplicateTriangles[0].duplicateOf, 0);
}

TEST(RequireManifold, MessageListsProblemsWithPositions) {
  const TriangleMesh book = makeMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  try {
    requireManifold(book, "book.obj");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("book.obj: not a valid manifold mesh: 1 non-manifold edges: edge 0-1 at (0, 0, 0) in 3 "
                            "triangles 0,1,2",
                            0),
              0u)
        << message;
  }
  EXPECT_NO_THROW(requireManifold(tetrahedron(), "tet"));
}

TEST(RepairMesh, FixesFlippedAndDropsDegenerate) {
  TriangleMesh mesh = tetrahedron();
  mesh.flipTriangle(2);
  mesh.triangles.push_back({0, 0, 3});  // repeated index
  mesh.triangles.push_back({0, 1, 3});  // duplicate of triangle 1
  mesh.positions.emplace_back(9, 9, 9);  // unreferenced
  const RepairReport report = repairMesh(mesh);
  EXPECT_EQ(report.degenerateRemoved, 1);
  EXPECT_EQ(report.duplicatesRemoved, 1);
  EXPECT_EQ(report.trianglesFlipped, 1);
  EXPECT_EQ(report.unreferencedRemoved, 1);
  EXPECT_EQ(report.describe(),
            "1 degenerate triangle removed, 1 duplicate triangle removed, 1 triangle flipped, 1 unreferenced vertex "
            "removed");
  EXPECT_TRUE(validateMesh(mesh).ok());
  EXPECT_EQ(mesh.triangles, tetrahedron().triangles);
  EXPECT_NEAR(signedVolume(mesh), 1.0 / 6.0, 1e-15);
}

TEST(RepairMesh, TurnsInsideOutClosedMeshOutward) {
  TriangleMesh mesh = tetrahedron();
  for (int t = 0; t < 4; ++t) mesh.flipTriangle(t);
  const RepairReport report = repairMesh(mesh);
  EXPECT_EQ(report.trianglesFlipped, 4);
  EXPECT_GT(signedVolume(mesh), 0.0);
  TriangleMesh clean = tetrahedron();
  EXPECT_EQ(repairMesh(clean).describe(), "nothing to repair");
}

TEST(WeldVertices, MergesPositionsAndKeepsUvSeams) {
  // The square as a triangle soup (six vertices), with the UVs of B shifted by
  // one unit: after welding, the diagonal joins A and B, but B's UV corners
  // stay separate, so the diagonal is a seam.
  TriangleMesh mesh = makeMesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {3, 4, 5}});
  mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {1, 0}, {2, 1}, {1, 1}};
  mesh.uvTriangles = mesh.triangles;
  mesh.positions[3].x() += 1e-9;  // within the 1e-6 relative tolerance
  EXPECT_EQ(weldVertices(mesh, 1e-6), 2);
  EXPECT_EQ(removeUnreferencedVertices(mesh), 2);
  EXPECT_EQ(mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(mesh.uvs.size(), 4u);  // equal values merged: (1,0) and (1,1) were listed twice
  EXPECT_NE(mesh.uvTriangles[0][0], mesh.uvTriangles[1][0]);
  const MeshTopology topo(mesh);
  EXPECT_EQ(topo.boundaryLoops().size(), 1u);
  EXPECT_EQ(weldVertices(mesh, 0.0), 0);
}

}  // namespace
}  // namespace btf::engine
