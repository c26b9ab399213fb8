// Alpha-beta swap moves for the polycube labeling energy (Boykov, Veksler,
// Zabih 2001, §3.3 and §5.1: the graph of one swap move); each move is solved
// with the Boykov–Kolmogorov max flow (Boykov & Kolmogorov 2004) of
// engine/graph/max_flow.h.
// See swap_moves.h for the energy.
#include "engine/param/swap_moves.h"

#include "engine/graph/max_flow.h"
#include "engine/util/error.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <utility>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

std::int64_t toCost(double value) { return static_cast<std::int64_t>(std::llround(value * kCostScale)); }

// One s-t cut problem over integer costs (engine/graph/max_flow.h).
class CutBuilder {
public:
  explicit CutBuilder(int nodeCount) : flow_(idx(nodeCount)) {}

  // costSource: paid when the node ends on the source side; costSink likewise.
  void addTerminals(int node, std::int64_t costSource, std::int64_t costSink) {
    if (costSink > 0) flow_.addEdgePair(flow_.source(), idx(node), costSink, 0);
    if (costSource > 0) flow_.addEdgePair(idx(node), flow_.sink(), costSource, 0);
  }
  void addPair(int a, int b, std::int64_t cost) { flow_.addEdgePair(idx(a), idx(b), cost, cost); }

  std::int64_t solve() { return flow_.solve(); }
  // The source tree is the set reachable from the source in the residual
  // graph: a minimum cut. Free nodes go with the sink.
  bool onSourceSide(int node) const { return flow_.side(idx(node)) == FlowSide::kSource; }

private:
  MaxFlowGraph<std::int64_t> flow_;
};

std::int64_t biasOf(std::span<const std::int64_t> bias, int t, AxisLabel l) {
  return bias.empty() ? 0 : bias[idx(t * kLabelCount + labelIndex(l))];
}

// One alpha-beta swap: the triangles labelled alpha or beta (and active)
// choose between the two; source side = alpha. Returns true when E dropped.
bool swapMove(const LabelEnergy& energy, std::span<const std::int64_t> bias, std::span<const char> active,
              AxisLabel alpha, AxisLabel beta, std::vector<int>& nodeOf, std::vector<AxisLabel>& labels) {
  std::vector<int> nodes;
  for (int t = 0; t < energy.triangleCount; ++t) {
    const AxisLabel l = labels[idx(t)];
    if ((l == alpha || l == beta) && (active.empty() || active[idx(t)])) {
      nodeOf[idx(t)] = static_cast<int>(nodes.size());
      nodes.push_back(t);
    }
  }
  if (nodes.empty()) return false;

  CutBuilder cut(static_cast<int>(nodes.size()));
  std::int64_t current = 0;  // the move's energy of the present labels, same constants as the cut
  const std::int64_t inner = pairCost(alpha, beta, 1) == kHardCost ? kHardCost : -1;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const int t = nodes[i];
    std::int64_t costAlpha = energy.unary[idx(t * kLabelCount + labelIndex(alpha))] + biasOf(bias, t, alpha);
    std::int64_t costBeta = energy.unary[idx(t * kLabelCount + labelIndex(beta))] + biasOf(bias, t, beta);
    const auto others = energy.neighbours(t);
    for (std::size_t k = 0; k < others.size(); ++k) {
      const int u = others[k];
      const std::int64_t w = energy.weight(t, static_cast<int>(k));
      if (nodeOf[idx(u)] >= 0) {
        if (u < t) continue;  // each inner pair once
        // Opposite alpha/beta: hard everywhere; otherwise only edges cost.
        const std::int64_t c = inner == kHardCost ? kHardCost : w;
        if (c > 0) {
          cut.addPair(static_cast<int>(i), nodeOf[idx(u)], c);
          if (labels[idx(t)] != labels[idx(u)]) current += c;
        }
      } else {
        costAlpha += pairCost(alpha, labels[idx(u)], w);
        costBeta += pairCost(beta, labels[idx(u)], w);
      }
    }
    const std::int64_t shift = std::min(costAlpha, costBeta);
    cut.addTerminals(static_cast<int>(i), costAlpha - shift, costBeta - shift);
    current += (labels[idx(t)] == alpha ? costAlpha : costBeta) - shift;
  }

  const std::int64_t best = cut.solve();
  const bool improved = best < current;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const int t = nodes[i];
    if (improved) labels[idx(t)] = cut.onSourceSide(static_cast<int>(i)) ? alpha : beta;
    nodeOf[idx(t)] = -1;
  }
  return improved;
}

}  // namespace

std::span<const int> LabelEnergy::neighbours(int t) const {
  const auto begin = offsets[idx(t)], end = offsets[idx(t) + 1];
  return {others.data() + begin, static_cast<std::size_t>(end - begin)};
}

LabelEnergy buildLabelEnergy(const TriangleMesh& mesh, const MeshTopology& topology, double lambda) {
  BTF_CHECK(topology.triangleCount() == mesh.triangleCount());
  if (!(lambda >= 0.0) || !std::isfinite(lambda)) fail("polycube labeling: lambda = {} must be finite and >= 0", lambda);
  LabelEnergy energy;
  energy.triangleCount = mesh.triangleCount();
  for (int t = 0; t < energy.triangleCount; ++t) energy.totalArea += 0.5 * doubleArea(mesh, t);
  if (!(energy.totalArea > 0.0) || !std::isfinite(energy.totalArea)) {
    fail("polycube labeling: the mesh has total area {}, need a positive finite area", energy.totalArea);
  }
  const double lengthUnit = std::sqrt(energy.totalArea);

  energy.unary.resize(idx(energy.triangleCount * kLabelCount));
  energy.unitArea.resize(idx(energy.triangleCount));
  for (int t = 0; t < energy.triangleCount; ++t) {
    const Eigen::Vector3d n = faceNormal(mesh, t);
    const double twiceArea = n.norm();
    const double areaFraction = 0.5 * twiceArea / energy.totalArea;
    energy.unitArea[idx(t)] = std::max<std::int64_t>(1, toCost(areaFraction));
    for (const AxisLabel l : kAllLabels) {
      // n · d_l = ±n[axis] / |n|; a degenerate triangle costs nothing anywhere.
      const double cosine = twiceArea > 0.0 ? labelSign(l) * n[labelAxis(l)] / twiceArea : 0.0;
      energy.unary[idx(t * kLabelCount + labelIndex(l))] = toCost(areaFraction * (1.0 - cosine));
    }
  }

  // Pairs: edge neighbours with their length weight, vertex-only pairs with 0.
  std::vector<std::tuple<int, int, std::int64_t>> pairs;
  for (int e = 0; e < topology.edgeCount(); ++e) {
    const MeshEdge& edge = topology.edges()[idx(e)];
    const double length = (mesh.positions[idx(edge.v1)] - mesh.positions[idx(edge.v0)]).norm();
    // At least 1 so an edge contact is never mistaken for a vertex contact.
    const std::int64_t w = std::max<std::int64_t>(1, toCost(lambda * length / lengthUnit));
    const auto triangles = topology.edgeTriangles(e);
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      for (std::size_t j = 0; j < triangles.size(); ++j) {
        if (i != j) pairs.emplace_back(triangles[i], triangles[j], w);
      }
    }
  }
  for (int v = 0; v < topology.vertexCount(); ++v) {
    const auto fan = topology.vertexTriangles(v);
    for (const int t : fan) {
      for (const int u : fan) {
        if (t != u) pairs.emplace_back(t, u, 0);
      }
    }
  }
  // Sorted by (t, u, weight descending): the first entry of each (t, u) is
  // the edge one when the pair shares an edge.
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) < std::get<0>(b);
    if (std::get<1>(a) != std::get<1>(b)) return std::get<1>(a) < std::get<1>(b);
    return std::get<2>(a) > std::get<2>(b);
  });
  energy.offsets.assign(idx(energy.triangleCount) + 1, 0);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto [t, u, w] = pairs[i];
    if (i > 0 && std::get<0>(pairs[i - 1]) == t && std::get<1>(pairs[i - 1]) == u) {
      if (w > 0) energy.weights.back() += w;  // a pair sharing two edges (non-manifold): both count
      continue;
    }
    energy.others.push_back(u);
    energy.weights.push_back(w);
    ++energy.offsets[idx(t) + 1];
  }
  for (int t = 0; t < energy.triangleCount; ++t) energy.offsets[idx(t) + 1] += energy.offsets[idx(t)];
  return energy;
}

std::int64_t labelingEnergy(const LabelEnergy& energy, std::span<const AxisLabel> labels,
                            std::span<const std::int64_t> bias) {
  std::int64_t total = 0;
  for (int t = 0; t < energy.triangleCount; ++t) {
    const AxisLabel l = labels[idx(t)];
    total += energy.unary[idx(t * kLabelCount + labelIndex(l))] + biasOf(bias, t, l);
    const auto others = energy.neighbours(t);
    for (std::size_t k = 0; k < others.size(); ++k) {
      if (others[k] > t) total += pairCost(l, labels[idx(others[k])], energy.weight(t, static_cast<int>(k)));
    }
  }
  return total;
}

std::vector<AxisLabel> bestNormalLabels(const LabelEnergy& energy) {
  std::vector<AxisLabel> labels(idx(energy.triangleCount));
  for (int t = 0; t < energy.triangleCount; ++t) {
    int best = 0;
    for (int l = 1; l < kLabelCount; ++l) {
      if (energy.unary[idx(t * kLabelCount + l)] < energy.unary[idx(t * kLabelCount + best)]) best = l;
    }
    labels[idx(t)] = labelFromIndex(best);
  }
  return labels;
}

SwapStats runSwapSweeps(const LabelEnergy& energy, std::span<const std::int64_t> bias, std::span<const char> active,
                        std::uint64_t seed, int maxSweeps, std::vector<AxisLabel>& labels) {
  BTF_CHECK(static_cast<int>(labels.size()) == energy.triangleCount);
  BTF_CHECK(bias.empty() || bias.size() == labels.size() * kLabelCount);
  std::vector<std::pair<AxisLabel, AxisLabel>> labelPairs;
  for (int a = 0; a < kLabelCount; ++a) {
    for (int b = a + 1; b < kLabelCount; ++b) labelPairs.emplace_back(labelFromIndex(a), labelFromIndex(b));
  }
  std::mt19937_64 rng(seed);
  std::vector<int> nodeOf(labels.size(), -1);
  SwapStats stats;
  for (int sweep = 0; sweep < maxSweeps; ++sweep) {
    // Fisher–Yates with our own index draw: std::shuffle's sequence is not
    // specified by the standard, and results must not depend on the library.
    for (std::size_t i = labelPairs.size() - 1; i > 0; --i) std::swap(labelPairs[i], labelPairs[rng() % (i + 1)]);
    int applied = 0;
    for (const auto& [alpha, beta] : labelPairs) {
      if (swapMove(energy, bias, active, alpha, beta, nodeOf, labels)) ++applied;
    }
    ++stats.sweeps;
    stats.movesApplied += applied;
    if (applied == 0) break;
  }
  return stats;
}

}  // namespace btf::engine
