// Polycube labeling by graph cut with validity enforced inside the
// optimisation. Energy and moves: swap_moves.h (Boykov, Veksler, Zabih 2001);
// labeling rules: chart_graph.h (Gregson et al. 2011 §4; Livesu et al. 2013,
// "PolyCut", §3). PolyCut also alternates a graph cut with local validity
// repairs; here the repairs are not edits of the labels but biases of the
// energy, so every round is again a minimiser of (biased) E and the
// pairwise hard constraints keep holding.
#include "engine/param/polycube_labeling.h"

#include "engine/param/swap_moves.h"
#include "engine/util/error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <utility>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

// Bias factors double per round, capped so that biases never reach
// kHardCost and opposite labels stay priced out.
constexpr int kMaxBiasDoublings = 20;
// A bias stays well below kHardCost, so however many rounds run, no bias
// can buy an opposite-label contact.
constexpr std::int64_t kMaxBias = kHardCost / 64;
// Post-pass merge attempts, so a mesh with thousands of slivers stays fast.
constexpr int kMaxMergeAttempts = 400;

class RuleBiaser {
public:
  RuleBiaser(const TriangleMesh& mesh, const MeshTopology& topology, const LabelEnergy& energy,
             const LabelingOptions& options, std::vector<std::int64_t>& bias)
      : mesh_(mesh), topology_(topology), energy_(energy), options_(options), bias_(bias) {
    // A triangle's bias unit: its fidelity scale plus its boundary cost, so a
    // factor of a few outweighs whatever keeps the triangle where it is.
    unit_.resize(idx(energy.triangleCount));
    for (int t = 0; t < energy.triangleCount; ++t) {
      std::int64_t u = energy.unitArea[idx(t)];
      const auto others = energy.neighbours(t);
      for (std::size_t k = 0; k < others.size(); ++k) u += energy.weight(t, static_cast<int>(k));
      unit_[idx(t)] = u;
    }
  }

  // Raises the biases of the regions behind each violation; round ≥ 0.
  void apply(const ChartGraph& graph, const LabelingReport& report, std::span<const AxisLabel> labels, int round) {
    factor_ = std::int64_t{1} << std::min(round + 1, kMaxBiasDoublings);
    std::vector<char> chartDone(idx(graph.chartCount()), 0);
    const double totalArea = energy_.totalArea;
    for (const LabelingViolation& v : report.violations) {
      switch (v.kind) {
        case ViolationKind::OppositeAtEdge: {
          const int c = smaller(graph, v.chartA, v.chartB);
          const MeshEdge& edge = topology_.edges()[idx(v.edge)];
          pushOffVertex(graph, c, edge.v0);
          pushOffVertex(graph, c, edge.v1);
          break;
        }
        case ViolationKind::OppositeAtVertex:
        case ViolationKind::SameLabelAtVertex:
          pushOffVertex(graph, smaller(graph, v.chartA, v.chartB), v.vertex);
          break;
        case ViolationKind::TooFewNeighbours:
        case ViolationKind::MissingInPlaneAxis: {
          if (chartDone[idx(v.chartA)]) break;
          chartDone[idx(v.chartA)] = 1;
          const ChartInfo& info = graph.charts[idx(v.chartA)];
          if (info.area < options_.splitAreaFraction * totalArea) {
            mergeAway(graph, labels, v.chartA);
          } else {
            split(graph, v.chartA);
          }
          break;
        }
      }
    }
  }

private:
  std::int64_t amount(int t) const { return std::min(unit_[idx(t)] * factor_, kMaxBias / 16); }
  void penalize(int t, AxisLabel l) {
    std::int64_t& b = bias_[idx(t * kLabelCount + labelIndex(l))];
    b = std::min(b + amount(t), kMaxBias);
  }
  void pullTo(int t, AxisLabel target) {
    for (const AxisLabel l : kAllLabels) {
      if (l != target) penalize(t, l);
    }
  }

  static int smaller(const ChartGraph& graph, int a, int b) {
    const ChartInfo& ca = graph.charts[idx(a)];
    const ChartInfo& cb = graph.charts[idx(b)];
    return std::make_pair(ca.area, -a) < std::make_pair(cb.area, -b) ? a : b;
  }

  // Chart c gives up its triangles around vertex v.
  void pushOffVertex(const ChartGraph& graph, int c, int v) {
    for (const int t : topology_.vertexTriangles(v)) {
      if (graph.chartOfTriangle[idx(t)] == c) penalize(t, graph.charts[idx(c)].label);
    }
  }

  void mergeAway(const ChartGraph& graph, std::span<const AxisLabel> labels, int c) {
    for (int t = 0; t < energy_.triangleCount; ++t) {
      if (graph.chartOfTriangle[idx(t)] == c) penalize(t, labels[idx(t)]);
    }
  }

  // Gain the missing in-plane neighbour labels: the quarter of the chart (by
  // area) whose normals lean furthest towards a missing direction is pulled
  // to that label; the swap moves then carve it out with a short boundary.
  void split(const ChartGraph& graph, int c) {
    const ChartInfo& info = graph.charts[idx(c)];
    std::array<bool, kLabelCount> present{};
    for (const int n : info.edgeNeighbours) present[idx(labelIndex(graph.charts[idx(n)].label))] = true;
    std::vector<int> triangles;
    for (int t = 0; t < energy_.triangleCount; ++t) {
      if (graph.chartOfTriangle[idx(t)] == c) triangles.push_back(t);
    }
    for (const AxisLabel target : kAllLabels) {
      if (labelAxis(target) == labelAxis(info.label) || present[idx(labelIndex(target))]) continue;
      const Eigen::Vector3d d = labelDirection(target);
      std::vector<std::pair<double, int>> order;
      for (const int t : triangles) {
        const Eigen::Vector3d n = faceNormal(mesh_, t);
        const double len = n.norm();
        order.emplace_back(len > 0.0 ? -n.dot(d) / len : 0.0, t);
      }
      std::sort(order.begin(), order.end());
      double area = 0.0;
      for (const auto& [key, t] : order) {
        if (area >= 0.25 * info.area) break;
        area += 0.5 * doubleArea(mesh_, t);
        pullTo(t, target);
      }
    }
  }

  const TriangleMesh& mesh_;
  const MeshTopology& topology_;
  const LabelEnergy& energy_;
  const LabelingOptions& options_;
  std::vector<std::int64_t>& bias_;
  std::vector<std::int64_t> unit_;
  std::int64_t factor_ = 1;
};

void checkOptions(const LabelingOptions& options) {
  if (options.maxSweeps < 1) fail("polycube labeling: maxSweeps = {} must be >= 1", options.maxSweeps);
  if (options.maxFixRounds < 0) fail("polycube labeling: maxFixRounds = {} must be >= 0", options.maxFixRounds);
  if (!(options.minChartAreaFraction >= 0.0 && options.minChartAreaFraction < 1.0)) {
    fail("polycube labeling: minChartAreaFraction = {} must be in [0, 1)", options.minChartAreaFraction);
  }
  if (!(options.splitAreaFraction >= 0.0 && options.splitAreaFraction <= 1.0)) {
    fail("polycube labeling: splitAreaFraction = {} must be in [0, 1]", options.splitAreaFraction);
  }
}

// Merges charts below the area threshold into the neighbour they share the
// longest boundary with, or the next one, as long as the labeling stays valid.
int mergeTinyCharts(const TriangleMesh& mesh, const MeshTopology& topology, double minArea,
                    std::vector<AxisLabel>& labels, ChartGraph& graph) {
  int merged = 0, attempts = 0;
  std::vector<char> tried(labels.size(), 0);  // by first triangle: failed charts stay failed
  bool progress = true;
  while (progress && attempts < kMaxMergeAttempts) {
    progress = false;
    std::vector<int> order(idx(graph.chartCount()));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&graph](int a, int b) { return graph.charts[idx(a)].area < graph.charts[idx(b)].area; });
    for (const int c : order) {
      const ChartInfo& info = graph.charts[idx(c)];
      if (info.area >= minArea) break;
      if (tried[idx(info.firstTriangle)]) continue;
      tried[idx(info.firstTriangle)] = 1;
      std::vector<int> byLength(info.edgeNeighbours.size());
      std::iota(byLength.begin(), byLength.end(), 0);
      std::stable_sort(byLength.begin(), byLength.end(),
                       [&info](int a, int b) { return info.sharedLength[idx(a)] > info.sharedLength[idx(b)]; });
      std::vector<AxisLabel> candidate;
      for (const int k : byLength) {
        if (++attempts > kMaxMergeAttempts) break;
        candidate = labels;
        const AxisLabel target = graph.charts[idx(info.edgeNeighbours[idx(k)])].label;
        for (std::size_t t = 0; t < labels.size(); ++t) {
          if (graph.chartOfTriangle[t] == c) candidate[t] = target;
        }
        ChartGraph candidateGraph = buildChartGraph(mesh, topology, candidate);
        if (validateLabeling(mesh, topology, candidate, candidateGraph).valid()) {
          labels = std::move(candidate);
          graph = std::move(candidateGraph);
          ++merged;
          progress = true;
          break;
        }
      }
      if (progress) break;  // chart ids changed: rescan
    }
  }
  return merged;
}

}  // namespace

PolycubeLabeling labelPolycube(const TriangleMesh& mesh, const MeshTopology& topology,
                               const LabelingOptions& options) {
  checkOptions(options);
  if (mesh.triangleCount() == 0) fail("polycube labeling: the mesh has no triangles");
  BTF_CHECK(topology.triangleCount() == mesh.triangleCount());

  const LabelEnergy energy = buildLabelEnergy(mesh, topology, options.lambda);
  PolycubeLabeling result;
  result.labels = bestNormalLabels(energy);
  std::vector<std::int64_t> bias(result.labels.size() * kLabelCount, 0);
  RuleBiaser biaser(mesh, topology, energy, options, bias);

  ChartGraph graph;
  LabelingReport report;
  for (int round = 0;; ++round) {
    const SwapStats stats = runSwapSweeps(energy, bias, {}, options.seed + static_cast<std::uint64_t>(round),
                                          options.maxSweeps, result.labels);
    result.sweeps += stats.sweeps;
    result.rounds = round + 1;
    graph = buildChartGraph(mesh, topology, result.labels);
    report = validateLabeling(mesh, topology, result.labels, graph);
    if (report.valid() || round >= options.maxFixRounds) break;
    biaser.apply(graph, report, result.labels, round);
  }

  if (report.valid() && options.minChartAreaFraction > 0.0) {
    result.merged = mergeTinyCharts(mesh, topology, options.minChartAreaFraction * energy.totalArea, result.labels,
                                    graph);
    report = validateLabeling(mesh, topology, result.labels, graph);
  }
  if (!report.valid() && !options.allowInvalid) {
    fail("polycube labeling: no valid labeling after {} rounds; {}", result.rounds, report.summary(graph));
  }
  result.energy = static_cast<double>(labelingEnergy(energy, result.labels, {})) / kCostScale;
  result.chart = graph.chartOfTriangle;
  result.chartCount = graph.chartCount();
  result.charts = std::move(graph);
  result.report = std::move(report);
  return result;
}

}  // namespace btf::engine
