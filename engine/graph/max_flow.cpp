// MaxFlowGraph over Boost.Graph's Boykov–Kolmogorov max-flow (max_flow.h).
#include "engine/graph/max_flow.h"

#include "engine/util/error.h"

// GCC 12+ reports a false maybe-uninitialized inside Boost.Graph's edge
// iterators (default-constructed optional<pair<iterator>>); silence it for the
// Boost headers only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#pragma GCC diagnostic pop

#include <vector>

namespace btf::engine {

namespace {
using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
using EdgeDescriptor = Traits::edge_descriptor;
template <typename Capacity>
struct EdgeData {
  Capacity capacity = 0;
  Capacity residual = 0;
  EdgeDescriptor reverse;
};
template <typename Capacity>
using Graph =
    boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property, EdgeData<Capacity>>;
}  // namespace

template <typename Capacity>
struct MaxFlowGraph<Capacity>::Impl {
  explicit Impl(std::size_t vertices) : graph(vertices), color(vertices) {}
  Graph<Capacity> graph;
  std::vector<boost::default_color_type> color;
  bool solved = false;
};

template <typename Capacity>
MaxFlowGraph<Capacity>::MaxFlowGraph(std::size_t nodes) : nodes_(nodes), impl_(std::make_unique<Impl>(nodes + 2)) {}
template <typename Capacity>
MaxFlowGraph<Capacity>::~MaxFlowGraph() = default;

template <typename Capacity>
void MaxFlowGraph<Capacity>::addEdgePair(std::size_t a, std::size_t b, Capacity forward, Capacity backward) {
  BTF_CHECK(a < nodes_ + 2 && b < nodes_ + 2 && !impl_->solved);
  Graph<Capacity>& g = impl_->graph;
  // Each edge the other's reverse: Boost's BK contract.
  const EdgeDescriptor ab = boost::add_edge(a, b, g).first;
  const EdgeDescriptor ba = boost::add_edge(b, a, g).first;
  g[ab].capacity = forward;
  g[ba].capacity = backward;
  g[ab].reverse = ba;
  g[ba].reverse = ab;
}

template <typename Capacity>
Capacity MaxFlowGraph<Capacity>::solve() {
  BTF_CHECK(!impl_->solved);
  Graph<Capacity>& g = impl_->graph;
  const std::size_t n = nodes_ + 2;
  std::vector<long> distance(n);
  std::vector<EdgeDescriptor> predecessor(n);
  const auto index = boost::get(boost::vertex_index, g);
  const Capacity flow = boost::boykov_kolmogorov_max_flow(
      g, boost::get(&EdgeData<Capacity>::capacity, g), boost::get(&EdgeData<Capacity>::residual, g),
      boost::get(&EdgeData<Capacity>::reverse, g),
      boost::make_iterator_property_map(predecessor.begin(), index),
      boost::make_iterator_property_map(impl_->color.begin(), index),
      boost::make_iterator_property_map(distance.begin(), index), index, source(), sink());
  impl_->solved = true;
  return flow;
}

template <typename Capacity>
FlowSide MaxFlowGraph<Capacity>::side(std::size_t node) const {
  BTF_CHECK(impl_->solved && node < nodes_ + 2);
  using Colors = boost::color_traits<boost::default_color_type>;
  const auto c = impl_->color[node];
  return c == Colors::black() ? FlowSide::kSource : c == Colors::white() ? FlowSide::kSink : FlowSide::kFree;
}

template class MaxFlowGraph<double>;
template class MaxFlowGraph<std::int64_t>;

}  // namespace btf::engine
