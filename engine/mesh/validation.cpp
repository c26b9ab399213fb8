#include "engine/mesh/validation.h"

#include "engine/util/error.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <numeric>

namespace btf::engine {
namespace {

std::string pointText(const TriangleMesh& mesh, int v) {
  const Eigen::Vector3d& p = mesh.positions[static_cast<std::size_t>(v)];
  return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x(), p.y(), p.z());
}

int countFans(const MeshTopology& topology, int v) {
  const std::span<const int> tris = topology.vertexTriangles(v);
  if (tris.size() <= 1) return static_cast<int>(tris.size());
  std::vector<int> parent(tris.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&parent](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)];
    return x;
  };
  auto local = [&tris](int t) {
    return static_cast<int>(std::lower_bound(tris.begin(), tris.end(), t) - tris.begin());
  };
  for (std::size_t i = 0; i < tris.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const int e = topology.triangleEdge(tris[i], k);
      const MeshEdge& edge = topology.edges()[static_cast<std::size_t>(e)];
      if ((edge.v0 != v && edge.v1 != v) || edge.v0 == edge.v1) continue;
      for (int other : topology.edgeTriangles(e)) {
        const int a = root(static_cast<int>(i)), b = root(local(other));
        if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
      }
    }
  int fans = 0;
  for (std::size_t i = 0; i < parent.size(); ++i) fans += parent[i] == static_cast<int>(i) ? 1 : 0;
  return fans;
}

}  // namespace

bool ValidationReport::ok() const {
  return nonManifoldEdges.empty() && nonManifoldVertices.empty() && degenerateTriangles.empty() &&
         duplicateTriangles.empty() && inconsistentEdges.empty();
}

ValidationReport validateMesh(const TriangleMesh& mesh, const ValidationOptions& options) {
  const MeshTopology topology(mesh);
  return validateMesh(mesh, topology, options);
}

ValidationReport validateMesh(const TriangleMesh& mesh, const MeshTopology& topology,
                              const ValidationOptions& options) {
  ValidationReport report;
  report.boundaryEdges = topology.boundaryEdgeCount();
  report.boundaryLoops = static_cast<int>(topology.boundaryLoops().size());
  report.components = topology.componentCount();

  for (int e = 0; e < topology.edgeCount(); ++e) {
    const MeshEdge& edge = topology.edges()[static_cast<std::size_t>(e)];
    if (edge.v0 == edge.v1) continue;  // inside a degenerate triangle, reported there
    if (edge.triangleCount > 2) {
      const std::span<const int> tris = topology.edgeTriangles(e);
      report.nonManifoldEdges.push_back({edge.v0, edge.v1, std::vector<int>(tris.begin(), tris.end())});
    } else if (edge.triangleCount == 2) {
      const int a = mesh.triangles[static_cast<std::size_t>(edge.triangles[0])][static_cast<std::size_t>(edge.sides[0])];
      const int b = mesh.triangles[static_cast<std::size_t>(edge.triangles[1])][static_cast<std::size_t>(edge.sides[1])];
      if (a == b) report.inconsistentEdges.push_back({edge.v0, edge.v1, edge.triangles[0], edge.triangles[1]});
    }
  }
  for (int v = 0; v < topology.vertexCount(); ++v) {
    const int fans = countFans(topology, v);
    if (fans > 1) report.nonManifoldVertices.push_back({v, fans});
  }
  const double diagonal = boundingBox(mesh).diagonal();
  const double areaLimit = options.areaTolerance * diagonal * diagonal;
  std::map<Triangle, int> seen;
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    const Triangle& tri = mesh.triangles[static_cast<std::size_t>(t)];
    const bool repeated = tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2];
    const double area2 = doubleArea(mesh, t);
    if (repeated || area2 <= areaLimit) report.degenerateTriangles.push_back({t, repeated, area2});
    Triangle key = tri;
    std::sort(key.begin(), key.end());
    const auto [it, inserted] = seen.try_emplace(key, t);
    if (!inserted && !repeated) report.duplicateTriangles.push_back({t, it->second});
  }
  return report;
}

std::string ValidationReport::summary(const TriangleMesh& mesh, std::size_t maxPerKind) const {
  if (ok()) return "ok";
  std::string text;
  auto section = [&](std::size_t count, const char* what, auto&& describe) {
    if (count == 0) return;
    if (!text.empty()) text += "; ";
    text += fmt::format("{} {}", count, what);
    for (std::size_t i = 0; i < std::min(count, maxPerKind); ++i) text += (i == 0 ? ": " : ", ") + describe(i);
    if (count > maxPerKind) text += ", ...";
  };
  section(nonManifoldEdges.size(), "non-manifold edges", [&](std::size_t i) {
    const NonManifoldEdge& e = nonManifoldEdges[i];
    return fmt::format("edge {}-{} at {} in {} triangles {}", e.v0, e.v1, pointText(mesh, e.v0), e.triangles.size(),
                       fmt::join(e.triangles, ","));
  });
  section(nonManifoldVertices.size(), "non-manifold vertices", [&](std::size_t i) {
    const NonManifoldVertex& v = nonManifoldVertices[i];
    return fmt::format("vertex {} at {} with {} fans", v.vertex, pointText(mesh, v.vertex), v.fans);
  });
  section(degenerateTriangles.size(), "degenerate triangles", [&](std::size_t i) {
    const DegenerateTriangle& d = degenerateTriangles[i];
    const Triangle& tri = mesh.triangles[static_cast<std::size_t>(d.triangle)];
    return fmt::format("triangle {} ({},{},{}) at {}{}", d.triangle, tri[0], tri[1], tri[2], pointText(mesh, tri[0]),
                       d.repeatedIndex ? " repeats a vertex" : " has zero area");
  });
  section(duplicateTriangles.size(), "duplicate triangles", [&](std::size_t i) {
    const DuplicateTriangle& d = duplicateTriangles[i];
    return fmt::format("triangle {} repeats triangle {} at {}", d.triangle, d.duplicateOf,
                       pointText(mesh, mesh.triangles[static_cast<std::size_t>(d.triangle)][0]));
  });
  section(inconsistentEdges.size(), "inconsistently oriented edges", [&](std::size_t i) {
    const InconsistentEdge& e = inconsistentEdges[i];
    return fmt::format("edge {}-{} at {} between triangles {} and {}", e.v0, e.v1, pointText(mesh, e.v0), e.triangle0,
                       e.triangle1);
  });
  return text;
}

void requireManifold(const TriangleMesh& mesh, std::string_view name, const ValidationOptions& options) {
  const ValidationReport report = validateMesh(mesh, options);
  if (!report.ok())
    fail("{}: not a valid manifold mesh: {} (LoadOptions::repair fixes degenerate, duplicate and misoriented "
         "triangles)",
         name, report.summary(mesh));
}

}  // namespace btf::engine
