// Polycube labeling: validity on procedural and shared meshes, the obvious
// answer on a rounded cube, scale invariance and determinism.
#include "engine/mesh/mesh_io.h"
#include "engine/mesh/procedural.h"
#include "engine/mesh/topology.h"
#include "engine/param/polycube_labeling.h"
#include "engine/util/error.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

namespace btf::engine {
namespace {

std::filesystem::path sharedMesh(const char* name) {
  return std::filesystem::path(BTFTILE_SHARED_DIR) / "data" / "meshes" / name;
}

PolycubeLabeling labelAndCheck(const TriangleMesh& mesh, const char* name, const LabelingOptions& options = {}) {
  const MeshTopology topology(mesh);
  const PolycubeLabeling result = labelPolycube(mesh, topology, options);
  EXPECT_EQ(result.labels.size(), static_cast<std::size_t>(mesh.triangleCount()));
  EXPECT_EQ(result.chart.size(), static_cast<std::size_t>(mesh.triangleCount()));
  for (const int c : result.chart) EXPECT_TRUE(c >= 0 && c < result.chartCount);
  const ChartGraph graph = buildChartGraph(mesh, topology, result.labels);
  const LabelingReport report = validateLabeling(mesh, topology, result.labels, graph);
  EXPECT_TRUE(report.valid()) << name << ": " << report.summary(graph);
  EXPECT_EQ(graph.chartCount(), result.chartCount);
  // A log line for the report, not an assertion.
  std::printf("[labeling] %s: %d triangles, %d charts, %d rounds, %d sweeps, %d merged, E = %.4f, %s\n", name,
              mesh.triangleCount(), result.chartCount, result.rounds, result.sweeps, result.merged, result.energy,
              report.valid() ? "valid" : "INVALID");
  return result;
}

TEST(PolycubeLabeling, RoundedCubeGivesSixFaceCharts) {
  const TriangleMesh mesh = makeRoundedCube(12);
  const PolycubeLabeling result = labelAndCheck(mesh, "rounded cube");
  ASSERT_EQ(result.chartCount, 6);
  // Each face centre's triangle carries the label of that face's normal.
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    const Eigen::Vector3d n = faceNormal(mesh, t).normalized();
    Eigen::Index axis = 0;
    n.cwiseAbs().maxCoeff(&axis);
    if (std::abs(n[axis]) < 0.99) continue;  // only the flat faces
    const AxisLabel expected = makeLabel(static_cast<int>(axis), n[axis] > 0 ? 1 : -1);
    EXPECT_EQ(result.labels[static_cast<std::size_t>(t)], expected) << "triangle " << t;
  }
  for (const ChartInfo& chart : result.charts.charts) EXPECT_EQ(chart.edgeNeighbours.size(), 4u);
}

TEST(PolycubeLabeling, CubeSphereIsValid) { labelAndCheck(makeCubeSphere(12), "cube sphere"); }

TEST(PolycubeLabeling, TorusIsValid) { labelAndCheck(makeTorus(48, 24), "torus"); }

TEST(PolycubeLabeling, ThreeHolesIsValid) { labelAndCheck(makeThreeHoles(32), "three holes (procedural)"); }

TEST(PolycubeLabeling, SharedBunnyIsValid) { labelAndCheck(loadMesh(sharedMesh("bunny.obj")), "bunny.obj"); }

TEST(PolycubeLabeling, SharedThreeHolesIsValid) { labelAndCheck(loadMesh(sharedMesh("3holes.obj")), "3holes.obj"); }

TEST(PolycubeLabeling, SharedLauranaIsValid) { labelAndCheck(loadMesh(sharedMesh("Laurana.obj")), "Laurana.obj"); }

TEST(PolycubeLabeling, ScaleInvariant) {
  const TriangleMesh mesh = loadMesh(sharedMesh("3holes.obj"));
  TriangleMesh scaled = mesh;
  for (Eigen::Vector3d& p : scaled.positions) p *= 1000.0;
  const PolycubeLabeling a = labelPolycube(mesh, MeshTopology(mesh));
  const PolycubeLabeling b = labelPolycube(scaled, MeshTopology(scaled));
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.chartCount, b.chartCount);
  // Translation too: only edge vectors and normals enter the energy.
  TriangleMesh moved = mesh;
  for (Eigen::Vector3d& p : moved.positions) p += Eigen::Vector3d(0.25, -0.5, 0.125);
  EXPECT_EQ(labelPolycube(moved, MeshTopology(moved)).labels, a.labels);
}

TEST(PolycubeLabeling, DeterministicForASeed) {
  const TriangleMesh mesh = makeThreeHoles(24);
  const MeshTopology topology(mesh);
  LabelingOptions options;
  options.seed = 7;
  const PolycubeLabeling a = labelPolycube(mesh, topology, options);
  const PolycubeLabeling b = labelPolycube(mesh, topology, options);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.chart, b.chart);
}

TEST(PolycubeLabeling, RejectsBadOptions) {
  const TriangleMesh mesh = makeCubeSphere(2);
  const MeshTopology topology(mesh);
  LabelingOptions options;
  options.lambda = -1.0;
  EXPECT_THROW(labelPolycube(mesh, topology, options), btf::Error);
  options = {};
  options.maxSweeps = 0;
  EXPECT_THROW(labelPolycube(mesh, topology, options), btf::Error);
}

}  // namespace
}  // namespace btf::engine
