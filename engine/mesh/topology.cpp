#include "engine/mesh/topology.h"

#include "engine/util/error.h"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace btf::engine {
namespace {

int findRoot(std::vector<int>& parent, int x) {
  while (parent[static_cast<std::size_t>(x)] != x) {
    parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    x = parent[static_cast<std::size_t>(x)];
  }
  return x;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = findRoot(parent, a);
  b = findRoot(parent, b);
  // The smaller root wins so component numbering follows triangle order.
  if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
}

}  // namespace

bool sideRunsForward(const TriangleMesh& mesh, int t, int k, int a, int b) {
  const Triangle& tri = mesh.triangles[static_cast<std::size_t>(t)];
  return tri[static_cast<std::size_t>(k)] == a && tri[static_cast<std::size_t>((k + 1) % 3)] == b;
}

MeshTopology::MeshTopology(const TriangleMesh& mesh) : vertexCount_(mesh.vertexCount()) {
  buildEdges(mesh);
  buildVertexTriangles(mesh);
  buildComponents(mesh);
  buildBoundaryLoops(mesh);
  for (std::size_t l = 0; l < boundaryLoops_.size(); ++l)
    ++components_[static_cast<std::size_t>(loopComponents_[l])].boundaryLoops;
  for (ComponentInfo& c : components_) {
    c.eulerCharacteristic = c.vertexCount - c.edgeCount + c.triangleCount;
    const int twiceGenus = 2 - c.eulerCharacteristic - c.boundaryLoops;
    c.genus = twiceGenus >= 0 ? twiceGenus / 2 : -((1 - twiceGenus) / 2);
  }
}

void MeshTopology::buildEdges(const TriangleMesh& mesh) {
  struct HalfEdge {
    int lo, hi, t, k;
  };
  const int n = mesh.triangleCount();
  std::vector<HalfEdge> halves;
  halves.reserve(static_cast<std::size_t>(3 * n));
  for (int t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)];
      const int b = mesh.triangles[static_cast<std::size_t>(t)][static_cast<std::size_t>((k + 1) % 3)];
      halves.push_back({std::min(a, b), std::max(a, b), t, k});
    }
  std::sort(halves.begin(), halves.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.lo, x.hi, x.t, x.k) < std::tie(y.lo, y.hi, y.t, y.k);
  });
  triangleEdges_.assign(static_cast<std::size_t>(n), {-1, -1, -1});
  neighbours_.assign(static_cast<std::size_t>(n), {-1, -1, -1});
  edgeTriangleOffsets_.assign(1, 0);
  for (std::size_t i = 0; i < halves.size();) {
    std::size_t j = i;
    MeshEdge edge;
    edge.v0 = halves[i].lo;
    edge.v1 = halves[i].hi;
    const int id = static_cast<int>(edges_.size());
    for (; j < halves.size() && halves[j].lo == edge.v0 && halves[j].hi == edge.v1; ++j) {
      if (edge.triangleCount < 2) {
        edge.triangles[static_cast<std::size_t>(edge.triangleCount)] = halves[j].t;
        edge.sides[static_cast<std::size_t>(edge.triangleCount)] = halves[j].k;
      }
      ++edge.triangleCount;
      edgeTriangleList_.push_back(halves[j].t);
      triangleEdges_[static_cast<std::size_t>(halves[j].t)][static_cast<std::size_t>(halves[j].k)] = id;
    }
    if (edge.triangleCount == 2) {
      neighbours_[static_cast<std::size_t>(edge.triangles[0])][static_cast<std::size_t>(edge.sides[0])] = edge.triangles[1];
      neighbours_[static_cast<std::size_t>(edge.triangles[1])][static_cast<std::size_t>(edge.sides[1])] = edge.triangles[0];
    }
    if (edge.triangleCount == 1) ++boundaryEdgeCount_;
    edges_.push_back(edge);
    edgeTriangleOffsets_.push_back(static_cast<int>(edgeTriangleList_.size()));
    i = j;
  }
}

void MeshTopology::buildVertexTriangles(const TriangleMesh& mesh) {
  vertexTriangleOffsets_.assign(static_cast<std::size_t>(vertexCount_) + 1, 0);
  for (const Triangle& tri : mesh.triangles)
    for (int v : tri) ++vertexTriangleOffsets_[static_cast<std::size_t>(v) + 1];
  std::partial_sum(vertexTriangleOffsets_.begin(), vertexTriangleOffsets_.end(), vertexTriangleOffsets_.begin());
  vertexTriangleList_.assign(static_cast<std::size_t>(vertexTriangleOffsets_.back()), -1);
  std::vector<int> fill(vertexTriangleOffsets_.begin(), vertexTriangleOffsets_.end() - 1);
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    const Triangle& tri = mesh.triangles[static_cast<std::size_t>(t)];
    for (int k = 0; k < 3; ++k) {
      // A repeated index (degenerate triangle) lists t once per vertex.
      if ((k > 0 && tri[static_cast<std::size_t>(k)] == tri[0]) || (k == 2 && tri[2] == tri[1])) continue;
      vertexTriangleList_[static_cast<std::size_t>(fill[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])]++)] = t;
    }
  }
  // Drop the slots left empty by repeated indices, keeping the CSR layout.
  std::vector<int> offsets(vertexTriangleOffsets_.size(), 0), list;
  list.reserve(vertexTriangleList_.size());
  for (int v = 0; v < vertexCount_; ++v) {
    for (int i = vertexTriangleOffsets_[static_cast<std::size_t>(v)]; i < fill[static_cast<std::size_t>(v)]; ++i)
      list.push_back(vertexTriangleList_[static_cast<std::size_t>(i)]);
    offsets[static_cast<std::size_t>(v) + 1] = static_cast<int>(list.size());
  }
  vertexTriangleOffsets_ = std::move(offsets);
  vertexTriangleList_ = std::move(list);
}

std::span<const int> MeshTopology::edgeTriangles(int e) const {
  const auto begin = static_cast<std::size_t>(edgeTriangleOffsets_[static_cast<std::size_t>(e)]);
  const auto end = static_cast<std::size_t>(edgeTriangleOffsets_[static_cast<std::size_t>(e) + 1]);
  return std::span<const int>(edgeTriangleList_).subspan(begin, end - begin);
}

std::span<const int> MeshTopology::vertexTriangles(int v) const {
  const auto begin = static_cast<std::size_t>(vertexTriangleOffsets_[static_cast<std::size_t>(v)]);
  const auto end = static_cast<std::size_t>(vertexTriangleOffsets_[static_cast<std::size_t>(v) + 1]);
  return std::span<const int>(vertexTriangleList_).subspan(begin, end - begin);
}

int MeshTopology::findEdge(int a, int b) const {
  if (a < 0 || b < 0 || a >= vertexCount_ || b >= vertexCount_) return -1;
  for (int t : vertexTriangles(a))
    for (int k = 0; k < 3; ++k) {
      const MeshEdge& e = edges_[static_cast<std::size_t>(triangleEdge(t, k))];
      if ((e.v0 == std::min(a, b)) && (e.v1 == std::max(a, b))) return triangleEdge(t, k);
    }
  return -1;
}

void MeshTopology::buildComponents(const TriangleMesh& mesh) {
  const int n = mesh.triangleCount();
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  for (int e = 0; e < edgeCount(); ++e) {
    const std::span<const int> tris = edgeTriangles(e);
    for (std::size_t i = 1; i < tris.size(); ++i) unite(parent, tris[0], tris[i]);
  }
  triangleComponent_.assign(static_cast<std::size_t>(n), -1);
  std::vector<int> rootComponent(static_cast<std::size_t>(n), -1);
  for (int t = 0; t < n; ++t) {
    const int root = findRoot(parent, t);
    int& c = rootComponent[static_cast<std::size_t>(root)];
    if (c < 0) {
      c = static_cast<int>(components_.size());
      components_.emplace_back();
      components_.back().firstTriangle = t;
    }
    triangleComponent_[static_cast<std::size_t>(t)] = c;
    ++components_[static_cast<std::size_t>(c)].triangleCount;
  }
  for (const MeshEdge& e : edges_) {
    ComponentInfo& c = components_[static_cast<std::size_t>(componentOf(e.triangles[0]))];
    ++c.edgeCount;
    if (e.triangleCount > 2) c.manifold = false;
    if (e.triangleCount == 2) {
      const int a = mesh.triangles[static_cast<std::size_t>(e.triangles[0])][static_cast<std::size_t>(e.sides[0])];
      const int b = mesh.triangles[static_cast<std::size_t>(e.triangles[1])][static_cast<std::size_t>(e.sides[1])];
      if (a == b) c.oriented = false;  // both triangles run the edge the same way
    }
  }
  for (ComponentInfo& c : components_) c.closed = true;
  for (const MeshEdge& e : edges_)
    if (e.triangleCount == 1) components_[static_cast<std::size_t>(componentOf(e.triangles[0]))].closed = false;
  // A vertex of a bowtie counts once in each component it belongs to.
  std::vector<std::pair<int, int>> pairs;
  for (int t = 0; t < n; ++t)
    for (int v : mesh.triangles[static_cast<std::size_t>(t)]) pairs.emplace_back(componentOf(t), v);
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& [c, v] : pairs) ++components_[static_cast<std::size_t>(c)].vertexCount;
}

void MeshTopology::buildBoundaryLoops(const TriangleMesh& mesh) {
  // Boundary edges per vertex, for starting walks and for the fallback at
  // vertices where the fan walk is blocked by a non-manifold edge.
  std::vector<std::vector<int>> vertexBoundary(static_cast<std::size_t>(vertexCount_));
  for (int e = 0; e < edgeCount(); ++e)
    if (edges_[static_cast<std::size_t>(e)].triangleCount == 1) {
      vertexBoundary[static_cast<std::size_t>(edges_[static_cast<std::size_t>(e)].v0)].push_back(e);
      vertexBoundary[static_cast<std::size_t>(edges_[static_cast<std::size_t>(e)].v1)].push_back(e);
    }
  std::vector<bool> used(edges_.size(), false);
  auto other = [this](int e, int v) {
    const MeshEdge& edge = edges_[static_cast<std::size_t>(e)];
    return edge.v0 == v ? edge.v1 : edge.v0;
  };
  // From boundary edge `arrive` (into vertex v), rotate around v through the
  // fan until the next boundary edge.
  auto nextBoundary = [&](int arrive, int v) {
    int t = edges_[static_cast<std::size_t>(arrive)].triangles[0];
    int entered = arrive;
    for (int guard = 0; guard <= static_cast<int>(vertexTriangles(v).size()); ++guard) {
      int exitEdge = -1;
      for (int k = 0; k < 3; ++k) {
        const int e = triangleEdge(t, k);
        const MeshEdge& edge = edges_[static_cast<std::size_t>(e)];
        if (e != entered && (edge.v0 == v || edge.v1 == v) && edge.v0 != edge.v1) exitEdge = e;
      }
      if (exitEdge < 0) break;
      const MeshEdge& edge = edges_[static_cast<std::size_t>(exitEdge)];
      if (edge.triangleCount == 1) return used[static_cast<std::size_t>(exitEdge)] ? -1 : exitEdge;
      if (edge.triangleCount > 2) break;
      t = edge.triangles[0] == t ? edge.triangles[1] : edge.triangles[0];
      entered = exitEdge;
    }
    for (int e : vertexBoundary[static_cast<std::size_t>(v)])
      if (!used[static_cast<std::size_t>(e)]) return e;
    return -1;
  };

  for (int start = 0; start < edgeCount(); ++start) {
    const MeshEdge& first = edges_[static_cast<std::size_t>(start)];
    if (first.triangleCount != 1 || used[static_cast<std::size_t>(start)] || first.v0 == first.v1) continue;
    const int t = first.triangles[0];
    const int k = first.sides[0];
    const int from = mesh.triangles[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)];
    std::vector<int> loop{from};
    int e = start, v = other(start, from);
    used[static_cast<std::size_t>(start)] = true;
    while (v != from) {
      loop.push_back(v);
      e = nextBoundary(e, v);
      if (e < 0) break;  // an open chain: only possible around non-manifold vertices
      used[static_cast<std::size_t>(e)] = true;
      v = other(e, v);
    }
    boundaryLoops_.push_back(std::move(loop));
    loopComponents_.push_back(componentOf(t));
  }
}

}  // namespace btf::engine
