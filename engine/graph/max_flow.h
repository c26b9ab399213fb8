#pragma once
// An s-t minimum cut on a small graph (Boykov & Kolmogorov 2004, "An
// experimental comparison of min-cut/max-flow algorithms", through
// Boost.Graph's boykov_kolmogorov_max_flow), shared by the polycube labeling's
// swap moves (engine/param, integer costs), the seam cuts of
// engine/synth/graph_cut.h and the segmentation of engine/edit/segmentation.h
// (real costs). Nodes are
// 0..nodes−1 plus the two terminals source() and sink(); edges are added in
// pairs (each direction its own capacity), in the order the caller adds them,
// so the same calls give the same cut.
#include <cstddef>
#include <cstdint>
#include <memory>

namespace btf::engine {

// The search tree a node ends in after a max-flow (MaxFlowGraph::side).
enum class FlowSide { kSource, kSink, kFree };

// Capacity: double or std::int64_t (explicitly instantiated).
template <typename Capacity>
class MaxFlowGraph {
public:
  explicit MaxFlowGraph(std::size_t nodes);
  ~MaxFlowGraph();
  MaxFlowGraph(const MaxFlowGraph&) = delete;
  MaxFlowGraph& operator=(const MaxFlowGraph&) = delete;

  std::size_t source() const { return nodes_; }
  std::size_t sink() const { return nodes_ + 1; }
  // Capacity `forward` from a to b and `backward` from b to a (≥ 0, finite);
  // a and b may be terminals.
  void addEdgePair(std::size_t a, std::size_t b, Capacity forward, Capacity backward);

  // Runs the max-flow once; returns the flow (= the minimum cut's capacity).
  Capacity solve();
  // After solve(): which search tree a node ended in. kFree nodes are reached
  // from neither terminal; either label gives a minimum cut.
  using Side = FlowSide;
  Side side(std::size_t node) const;

private:
  struct Impl;
  std::size_t nodes_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace btf::engine
