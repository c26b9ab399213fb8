#pragma once
// The labeling energy of the polycube graph cut and its minimiser by
// alpha-beta swap moves (Boykov, Veksler, Zabih 2001, "Fast approximate
// energy minimization via graph cuts", §3 and §5: each move is one s-t min
// cut; the swap needs V to be a semi-metric only, which our energy is while
// alpha-expansion would need a metric, and the opposite-label cost breaks the
// triangle inequality).
//
//   E(L) = Σ_t U_t(L_t) + B_t(L_t) + Σ_{t,u share an edge} V_e(L_t, L_u)
//          + Σ_{t,u share only a vertex} V_v(L_t, L_u)
//
// U_t(l) = area_t / A · (1 − n_t · d_l) (A = total area, d_l the label axis),
// V_e(a, b) = λ · length / √A for different labels, V_v = 0 for different
// labels; both are kHardCost for opposite labels, which makes "opposite
// labels never touch, at edges or vertices" part of the optimisation rather
// than a repair afterwards. Areas over A and lengths over √A make E
// scale-free. B_t is a per-triangle bias the fixing passes raise on regions
// that break a chart rule. Costs are fixed-point integers (kCostScale per unit)
// so the max flows are exact and the result is bit-identical across scales.
#include "engine/mesh/topology.h"
#include "engine/mesh/triangle_mesh.h"
#include "engine/param/axis_label.h"

#include <cstdint>
#include <span>
#include <vector>

namespace btf::engine {

inline constexpr double kCostScale = 1073741824.0;  // 2^30 integer units per unit of E
// Larger than any sum of fidelity, boundary and bias terms a move can change
// (fidelity ≤ 2, boundary λ·perimeter/√A, biases capped far below it in
// polycube_labeling.cpp).
inline constexpr std::int64_t kHardCost = static_cast<std::int64_t>(1.0e4 * kCostScale);

struct LabelEnergy {
  int triangleCount = 0;
  double totalArea = 0.0;                 // file units squared
  std::vector<std::int64_t> unary;        // [t * 6 + label]
  std::vector<std::int64_t> unitArea;     // area_t / A in cost units (≥ 1)
  // Neighbours of each triangle (CSR): those sharing an edge carry their
  // boundary cost λ·length/√A (> 0), those sharing only a vertex carry 0.
  std::vector<int> offsets;
  std::vector<int> others;
  std::vector<std::int64_t> weights;

  std::span<const int> neighbours(int t) const;
  std::int64_t weight(int t, int k) const { return weights[static_cast<std::size_t>(offsets[static_cast<std::size_t>(t)] + k)]; }
};

// Precondition: topology built from mesh, total area > 0, lambda ≥ 0.
LabelEnergy buildLabelEnergy(const TriangleMesh& mesh, const MeshTopology& topology, double lambda);

// Pairwise cost of labels a, b on neighbours whose edge weight is w (0 for a
// vertex-only contact).
constexpr std::int64_t pairCost(AxisLabel a, AxisLabel b, std::int64_t w) {
  if (a == b) return 0;
  return areOpposite(a, b) ? kHardCost : w;
}

// E(labels) in cost units; bias is empty or [t * 6 + label].
std::int64_t labelingEnergy(const LabelEnergy& energy, std::span<const AxisLabel> labels,
                            std::span<const std::int64_t> bias);

// The label of least unary cost per triangle (ties: lowest label index).
std::vector<AxisLabel> bestNormalLabels(const LabelEnergy& energy);

struct SwapStats {
  int sweeps = 0;
  int movesApplied = 0;
};

// Alpha-beta swap sweeps over all 15 label pairs, in an order shuffled per
// sweep by `seed`, until a sweep improves nothing or maxSweeps is reached.
// Only triangles with active[t] (all when empty) may change. Never raises E.
SwapStats runSwapSweeps(const LabelEnergy& energy, std::span<const std::int64_t> bias, std::span<const char> active,
                        std::uint64_t seed, int maxSweeps, std::vector<AxisLabel>& labels);

}  // namespace btf::engine
