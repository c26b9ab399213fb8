// Chart extraction and the polycube labeling rules; see chart_graph.h for the
// rules and where they come from (PolyCut, Livesu et al. 2013 §3; Gregson et
// al. 2011 §4).
#include "engine/param/chart_graph.h"

#include "engine/util/error.h"

#include <algorithm>
#include <array>
#include <tuple>
#include <utility>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

double edgeLength(const TriangleMesh& mesh, const MeshEdge& edge) {
  return (mesh.positions[idx(edge.v1)] - mesh.positions[idx(edge.v0)]).norm();
}

}  // namespace

const char* violationKindName(ViolationKind kind) {
  switch (kind) {
    case ViolationKind::OppositeAtEdge: return "opposite labels at an edge";
    case ViolationKind::OppositeAtVertex: return "opposite labels at a vertex";
    case ViolationKind::TooFewNeighbours: return "chart with fewer than 4 neighbours";
    case ViolationKind::MissingInPlaneAxis: return "chart whose neighbours miss an in-plane axis";
    case ViolationKind::SameLabelAtVertex: return "same-label charts sharing a vertex";
  }
  return "?";
}

ChartGraph buildChartGraph(const TriangleMesh& mesh, const MeshTopology& topology, std::span<const AxisLabel> labels) {
  const int triangleCount = mesh.triangleCount();
  BTF_CHECK(static_cast<int>(labels.size()) == triangleCount);
  BTF_CHECK(topology.triangleCount() == triangleCount);

  ChartGraph graph;
  graph.chartOfTriangle.assign(idx(triangleCount), -1);
  // Flood fill through edges (all triangles of an edge, so non-manifold edges
  // connect too), seeds in triangle order so chart ids are deterministic.
  std::vector<int> stack;
  for (int seed = 0; seed < triangleCount; ++seed) {
    if (graph.chartOfTriangle[idx(seed)] >= 0) continue;
    const int chart = graph.chartCount();
    ChartInfo info;
    info.label = labels[idx(seed)];
    info.firstTriangle = seed;
    graph.chartOfTriangle[idx(seed)] = chart;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      ++info.triangleCount;
      info.area += 0.5 * doubleArea(mesh, t);
      for (int k = 0; k < 3; ++k) {
        const int e = topology.triangleEdge(t, k);
        if (topology.edges()[idx(e)].triangleCount == 1) info.touchesBoundary = true;
        for (const int u : topology.edgeTriangles(e)) {
          if (graph.chartOfTriangle[idx(u)] < 0 && labels[idx(u)] == info.label) {
            graph.chartOfTriangle[idx(u)] = chart;
            stack.push_back(u);
          }
        }
      }
    }
    graph.charts.push_back(std::move(info));
  }

  // Edge adjacency with shared length: collect (a, b, length) per edge and
  // chart pair, then sort and sum, which keeps the result order-independent.
  std::vector<std::tuple<int, int, double>> edgePairs;
  for (int e = 0; e < topology.edgeCount(); ++e) {
    const auto triangles = topology.edgeTriangles(e);
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      for (std::size_t j = i + 1; j < triangles.size(); ++j) {
        const int a = graph.chartOfTriangle[idx(triangles[i])];
        const int b = graph.chartOfTriangle[idx(triangles[j])];
        if (a == b) continue;
        const double length = edgeLength(mesh, topology.edges()[idx(e)]);
        edgePairs.emplace_back(a, b, length);
        edgePairs.emplace_back(b, a, length);
      }
    }
  }
  std::sort(edgePairs.begin(), edgePairs.end());
  for (const auto& [a, b, length] : edgePairs) {
    ChartInfo& info = graph.charts[idx(a)];
    if (info.edgeNeighbours.empty() || info.edgeNeighbours.back() != b) {
      info.edgeNeighbours.push_back(b);
      info.sharedLength.push_back(0.0);
      info.neighbourAxes = static_cast<std::uint8_t>(info.neighbourAxes | (1u << labelAxis(graph.charts[idx(b)].label)));
    }
    info.sharedLength.back() += length;
  }

  // Vertex-only adjacency: chart pairs around a vertex that share no edge.
  std::vector<std::pair<int, int>> vertexPairs;
  std::vector<int> fanCharts;
  for (int v = 0; v < topology.vertexCount(); ++v) {
    fanCharts.clear();
    for (const int t : topology.vertexTriangles(v)) fanCharts.push_back(graph.chartOfTriangle[idx(t)]);
    std::sort(fanCharts.begin(), fanCharts.end());
    fanCharts.erase(std::unique(fanCharts.begin(), fanCharts.end()), fanCharts.end());
    for (std::size_t i = 0; i < fanCharts.size(); ++i) {
      for (std::size_t j = 0; j < fanCharts.size(); ++j) {
        if (i != j) vertexPairs.emplace_back(fanCharts[i], fanCharts[j]);
      }
    }
  }
  std::sort(vertexPairs.begin(), vertexPairs.end());
  vertexPairs.erase(std::unique(vertexPairs.begin(), vertexPairs.end()), vertexPairs.end());
  for (const auto& [a, b] : vertexPairs) {
    ChartInfo& info = graph.charts[idx(a)];
    if (!std::binary_search(info.edgeNeighbours.begin(), info.edgeNeighbours.end(), b)) info.vertexNeighbours.push_back(b);
  }
  return graph;
}

int LabelingReport::count(ViolationKind kind) const {
  return static_cast<int>(std::count_if(violations.begin(), violations.end(),
                                        [kind](const LabelingViolation& v) { return v.kind == kind; }));
}

std::string LabelingReport::summary(const ChartGraph& graph, std::size_t maxPerKind) const {
  if (valid()) return fmt::format("valid ({} charts)", chartCount);
  auto chartName = [&graph](int c) {
    if (c < 0 || c >= graph.chartCount()) return fmt::format("chart {}", c);
    const ChartInfo& info = graph.charts[idx(c)];
    return fmt::format("chart {} ({}, {} triangles from {})", c, labelName(info.label), info.triangleCount,
                       info.firstTriangle);
  };
  std::string text = fmt::format("invalid labeling ({} charts, {} violations):", chartCount, violations.size());
  for (int k = 0; k <= static_cast<int>(ViolationKind::SameLabelAtVertex); ++k) {
    const auto kind = static_cast<ViolationKind>(k);
    const int n = count(kind);
    if (n == 0) continue;
    text += fmt::format("\n  {}: {}", violationKindName(kind), n);
    std::size_t shown = 0;
    for (const LabelingViolation& v : violations) {
      if (v.kind != kind || shown++ >= maxPerKind) continue;
      switch (kind) {
        case ViolationKind::OppositeAtEdge:
          text += fmt::format("; edge {} between {} and {}", v.edge, chartName(v.chartA), chartName(v.chartB));
          break;
        case ViolationKind::OppositeAtVertex:
        case ViolationKind::SameLabelAtVertex:
          text += fmt::format("; vertex {} between {} and {}", v.vertex, chartName(v.chartA), chartName(v.chartB));
          break;
        case ViolationKind::TooFewNeighbours:
        case ViolationKind::MissingInPlaneAxis:
          text += fmt::format("; {} with {} neighbours", chartName(v.chartA), v.neighbourCount);
          break;
      }
    }
  }
  return text;
}

LabelingReport validateLabeling(const TriangleMesh& mesh, const MeshTopology& topology,
                                std::span<const AxisLabel> labels, const ChartGraph& graph) {
  BTF_CHECK(static_cast<int>(labels.size()) == mesh.triangleCount());
  BTF_CHECK(static_cast<int>(graph.chartOfTriangle.size()) == mesh.triangleCount());
  LabelingReport report;
  report.chartCount = graph.chartCount();
  auto chartOf = [&graph](int t) { return graph.chartOfTriangle[idx(t)]; };

  std::vector<bool> vertexOnOppositeEdge(idx(topology.vertexCount()), false);
  for (int e = 0; e < topology.edgeCount(); ++e) {
    const auto triangles = topology.edgeTriangles(e);
    bool found = false;
    for (std::size_t i = 0; i < triangles.size() && !found; ++i) {
      for (std::size_t j = i + 1; j < triangles.size() && !found; ++j) {
        if (!areOpposite(labels[idx(triangles[i])], labels[idx(triangles[j])])) continue;
        found = true;
        LabelingViolation v;
        v.kind = ViolationKind::OppositeAtEdge;
        v.edge = e;
        v.vertex = topology.edges()[idx(e)].v0;
        v.chartA = std::min(chartOf(triangles[i]), chartOf(triangles[j]));
        v.chartB = std::max(chartOf(triangles[i]), chartOf(triangles[j]));
        report.violations.push_back(v);
        vertexOnOppositeEdge[idx(topology.edges()[idx(e)].v0)] = true;
        vertexOnOppositeEdge[idx(topology.edges()[idx(e)].v1)] = true;
      }
    }
  }

  // Per vertex: the first triangle's chart of each label seen in the fan.
  for (int v = 0; v < topology.vertexCount(); ++v) {
    std::array<int, kLabelCount> chartOfLabel;
    chartOfLabel.fill(-1);
    std::vector<std::pair<int, int>> sameLabel;
    for (const int t : topology.vertexTriangles(v)) {
      const int l = labelIndex(labels[idx(t)]);
      const int c = chartOf(t);
      if (chartOfLabel[idx(l)] < 0) {
        chartOfLabel[idx(l)] = c;
      } else if (chartOfLabel[idx(l)] != c) {
        sameLabel.emplace_back(std::min(chartOfLabel[idx(l)], c), std::max(chartOfLabel[idx(l)], c));
      }
    }
    if (!vertexOnOppositeEdge[idx(v)]) {
      for (int axis = 0; axis < 3; ++axis) {
        const int a = chartOfLabel[idx(2 * axis)], b = chartOfLabel[idx(2 * axis + 1)];
        if (a < 0 || b < 0) continue;
        LabelingViolation violation;
        violation.kind = ViolationKind::OppositeAtVertex;
        violation.vertex = v;
        violation.chartA = std::min(a, b);
        violation.chartB = std::max(a, b);
        report.violations.push_back(violation);
      }
    }
    std::sort(sameLabel.begin(), sameLabel.end());
    sameLabel.erase(std::unique(sameLabel.begin(), sameLabel.end()), sameLabel.end());
    for (const auto& [a, b] : sameLabel) {
      LabelingViolation violation;
      violation.kind = ViolationKind::SameLabelAtVertex;
      violation.vertex = v;
      violation.chartA = a;
      violation.chartB = b;
      report.violations.push_back(violation);
    }
  }

  for (int c = 0; c < graph.chartCount(); ++c) {
    const ChartInfo& info = graph.charts[idx(c)];
    if (info.touchesBoundary) continue;
    const int n = static_cast<int>(info.edgeNeighbours.size());
    const int axis = labelAxis(info.label);
    const unsigned inPlane = 0b111u & ~(1u << axis);
    LabelingViolation violation;
    violation.chartA = c;
    violation.neighbourCount = n;
    if (n < 4) {
      violation.kind = ViolationKind::TooFewNeighbours;
      report.violations.push_back(violation);
    }
    if ((info.neighbourAxes & inPlane) != inPlane) {
      violation.kind = ViolationKind::MissingInPlaneAxis;
      report.violations.push_back(violation);
    }
  }
  return report;
}

LabelingReport validateLabeling(const TriangleMesh& mesh, const MeshTopology& topology,
                                std::span<const AxisLabel> labels) {
  return validateLabeling(mesh, topology, labels, buildChartGraph(mesh, topology, labels));
}

}  // namespace btf::engine
