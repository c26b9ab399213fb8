// Chart extraction and the labeling rules on tiny hand-built examples, plus
// the one case the pairwise vertex rule exists for.
#include "engine/mesh/procedural.h"
#include "engine/mesh/topology.h"
#include "engine/param/chart_graph.h"
#include "engine/param/polycube_labeling.h"
#include "engine/util/error.h"

#include <gtest/gtest.h>

namespace btf::engine {
namespace {

// A fan of four triangles around the origin v (an open disk; every chart
// touches the boundary, so only the contact rules apply):
//
//            p1 (0,0,1)
//          T0 |  T1            T0 = (v,p0,p1) faces +X
//   p0 -------v------- p2      T1 = (v,p1,p2) faces +Y
//          T3 |  T2            T2 = (v,p2,p3) faces mostly −X
//            p3                T3 = (v,p3,p0) faces +Z
//
// T0 and T2 share only v. Their best-normal labels +X and −X touch there.
TriangleMesh makeSaddleFan() {
  TriangleMesh mesh;
  mesh.positions = {{0, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5, 0, -1}, {0.5, -1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  return mesh;
}

std::vector<AxisLabel> bestNormal(const TriangleMesh& mesh) {
  std::vector<AxisLabel> labels;
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    const Eigen::Vector3d n = faceNormal(mesh, t).normalized();
    AxisLabel best = AxisLabel::PosX;
    for (const AxisLabel l : kAllLabels) {
      if (n.dot(labelDirection(l)) > n.dot(labelDirection(best))) best = l;
    }
    labels.push_back(best);
  }
  return labels;
}

TEST(ChartGraph, SaddleFanHasTheDrawnNormals) {
  const TriangleMesh mesh = makeSaddleFan();
  const std::vector<AxisLabel> expected{AxisLabel::PosX, AxisLabel::PosY, AxisLabel::NegX, AxisLabel::PosZ};
  EXPECT_EQ(bestNormal(mesh), expected);
}

TEST(ChartGraph, ChartsAndAdjacency) {
  const TriangleMesh mesh = makeSaddleFan();
  const MeshTopology topology(mesh);
  const std::vector<AxisLabel> labels{AxisLabel::PosX, AxisLabel::PosY, AxisLabel::PosY, AxisLabel::PosZ};
  const ChartGraph graph = buildChartGraph(mesh, topology, labels);
  ASSERT_EQ(graph.chartCount(), 3);
  EXPECT_EQ(graph.chartOfTriangle, (std::vector<int>{0, 1, 1, 2}));
  EXPECT_EQ(graph.charts[0].edgeNeighbours, (std::vector<int>{1, 2}));
  EXPECT_EQ(graph.charts[1].triangleCount, 2);
  EXPECT_TRUE(graph.charts[1].touchesBoundary);
  EXPECT_EQ(graph.charts[0].neighbourAxes, 0b110);  // Y and Z
  EXPECT_NEAR(graph.charts[0].sharedLength[0], 1.0, 1e-12);  // edge v–p1
  EXPECT_TRUE(validateLabeling(mesh, topology, labels, graph).valid());
}

TEST(ChartGraph, VertexOnlyNeighbours) {
  const TriangleMesh mesh = makeSaddleFan();
  const MeshTopology topology(mesh);
  const ChartGraph graph = buildChartGraph(mesh, topology, bestNormal(mesh));
  ASSERT_EQ(graph.chartCount(), 4);
  EXPECT_EQ(graph.charts[0].edgeNeighbours, (std::vector<int>{1, 3}));
  EXPECT_EQ(graph.charts[0].vertexNeighbours, (std::vector<int>{2}));
}

TEST(ValidateLabeling, OppositeAtVertex) {
  const TriangleMesh mesh = makeSaddleFan();
  const MeshTopology topology(mesh);
  const LabelingReport report = validateLabeling(mesh, topology, bestNormal(mesh));
  ASSERT_EQ(report.violations.size(), 1u);
  EXPECT_EQ(report.violations[0].kind, ViolationKind::OppositeAtVertex);
  EXPECT_EQ(report.violations[0].vertex, 0);
  EXPECT_EQ(report.violations[0].chartA, 0);
  EXPECT_EQ(report.violations[0].chartB, 2);
}

TEST(ValidateLabeling, OppositeAtEdge) {
  const TriangleMesh mesh = makeSaddleFan();
  const MeshTopology topology(mesh);
  const std::vector<AxisLabel> labels{AxisLabel::PosX, AxisLabel::NegX, AxisLabel::NegX, AxisLabel::PosZ};
  const LabelingReport report = validateLabeling(mesh, topology, labels);
  EXPECT_EQ(report.count(ViolationKind::OppositeAtEdge), 1);
  EXPECT_EQ(report.count(ViolationKind::OppositeAtVertex), 0);  // the edge already says it
  EXPECT_EQ(report.violations[0].edge, topology.findEdge(0, 2));
}

TEST(ValidateLabeling, SameLabelAtVertex) {
  const TriangleMesh mesh = makeSaddleFan();
  const MeshTopology topology(mesh);
  const std::vector<AxisLabel> labels{AxisLabel::PosX, AxisLabel::PosY, AxisLabel::PosX, AxisLabel::PosZ};
  const ChartGraph graph = buildChartGraph(mesh, topology, labels);
  const LabelingReport report = validateLabeling(mesh, topology, labels, graph);
  ASSERT_EQ(report.violations.size(), 1u);
  EXPECT_EQ(report.violations[0].kind, ViolationKind::SameLabelAtVertex);
  EXPECT_NE(report.summary(graph).find("same-label"), std::string::npos);
}

TEST(ValidateLabeling, ChartsWithTooFewNeighbours) {
  // A sphere cut into a +Z cap and a +X rest: two charts, one neighbour each.
  const TriangleMesh mesh = makeCubeSphere(4);
  const MeshTopology topology(mesh);
  std::vector<AxisLabel> labels;
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
    const double z = (mesh.positions[static_cast<std::size_t>(tri[0])] + mesh.positions[static_cast<std::size_t>(tri[1])] +
                      mesh.positions[static_cast<std::size_t>(tri[2])]).z() / 3.0;
    labels.push_back(z > 0.5 ? AxisLabel::PosZ : AxisLabel::PosX);
  }
  const LabelingReport report = validateLabeling(mesh, topology, labels);
  EXPECT_EQ(report.chartCount, 2);
  EXPECT_EQ(report.count(ViolationKind::TooFewNeighbours), 2);
  EXPECT_EQ(report.count(ViolationKind::MissingInPlaneAxis), 2);
  EXPECT_EQ(report.count(ViolationKind::OppositeAtEdge), 0);
}

// Without the vertex rule the λ = 0 optimum is the best-normal labeling,
// which puts +X against −X at v (test above). With it, the cheapest legal
// change is T0 → +Y or +Z (0.5 of fidelity; T2 would cost more, and T0 → ±Y
// / ±Z opposite T1 or T3 would break the edge rule).
TEST(LabelPolycube, VertexRulePreventsCheaperOppositeContact) {
  const TriangleMesh mesh = makeSaddleFan();
  const MeshTopology topology(mesh);
  LabelingOptions options;
  options.lambda = 0.0;
  options.minChartAreaFraction = 0.0;
  const PolycubeLabeling result = labelPolycube(mesh, topology, options);
  EXPECT_TRUE(result.valid());
  EXPECT_TRUE(result.labels[0] == AxisLabel::PosY || result.labels[0] == AxisLabel::PosZ);
  EXPECT_EQ(result.labels[1], AxisLabel::PosY);
  EXPECT_EQ(result.labels[2], AxisLabel::NegX);
  EXPECT_EQ(result.labels[3], AxisLabel::PosZ);
  EXPECT_TRUE(validateLabeling(mesh, topology, result.labels).valid());
}

// A closed tetrahedron has no valid labeling (a chart would need four
// neighbours among three other triangles): the labeler must say so.
TEST(LabelPolycube, ImpossibleMeshThrowsOrReportsBestEffort) {
  TriangleMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const MeshTopology topology(mesh);
  LabelingOptions options;
  options.maxFixRounds = 4;
  EXPECT_THROW(labelPolycube(mesh, topology, options), btf::Error);
  options.allowInvalid = true;
  const PolycubeLabeling result = labelPolycube(mesh, topology, options);
  EXPECT_FALSE(result.valid());
  EXPECT_GT(result.report.count(ViolationKind::TooFewNeighbours), 0);
}

}  // namespace
}  // namespace btf::engine
