#include "engine/mesh/repair.h"

#include "engine/mesh/topology.h"
#include "engine/mesh/validation.h"
#include "engine/mesh/weld.h"

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <deque>
#include <map>

namespace btf::engine {
namespace {

// Propagates a consistent winding over each component; flips[t] says whether
// triangle t must be reversed. Returns the number of components where the
// propagation found a contradiction.
int orientComponents(const TriangleMesh& mesh, const MeshTopology& topology, std::vector<bool>& flips) {
  const int n = mesh.triangleCount();
  flips.assign(static_cast<std::size_t>(n), false);
  std::vector<bool> visited(static_cast<std::size_t>(n), false);
  std::vector<bool> conflicted(static_cast<std::size_t>(topology.componentCount()), false);
  std::deque<int> queue;
  for (int seed = 0; seed < n; ++seed) {
    if (visited[static_cast<std::size_t>(seed)]) continue;
    visited[static_cast<std::size_t>(seed)] = true;
    queue.push_back(seed);
    while (!queue.empty()) {
      const int t = queue.front();
      queue.pop_front();
      for (int k = 0; k < 3; ++k) {
        const int u = topology.neighbour(t, k);
        if (u < 0) continue;
        const MeshEdge& edge = topology.edges()[static_cast<std::size_t>(topology.triangleEdge(t, k))];
        const int su = edge.triangles[0] == t ? edge.sides[1] : edge.sides[0];
        // Same start vertex on the shared edge = same direction = inconsistent in the input.
        const bool sameDirection = mesh.triangles[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)] ==
                                   mesh.triangles[static_cast<std::size_t>(u)][static_cast<std::size_t>(su)];
        const bool wantFlip = flips[static_cast<std::size_t>(t)] != sameDirection;
        if (!visited[static_cast<std::size_t>(u)]) {
          visited[static_cast<std::size_t>(u)] = true;
          flips[static_cast<std::size_t>(u)] = wantFlip;
          queue.push_back(u);
        } else if (flips[static_cast<std::size_t>(u)] != wantFlip) {
          conflicted[static_cast<std::size_t>(topology.componentOf(t))] = true;
        }
      }
    }
  }
  return static_cast<int>(std::count(conflicted.begin(), conflicted.end(), true));
}

}  // namespace

std::string RepairReport::describe() const {
  std::vector<std::string> parts;
  auto add = [&parts](int count, const char* singular, const char* plural) {
    if (count > 0) parts.push_back(fmt::format("{} {}", count, count == 1 ? singular : plural));
  };
  add(weldedVertices, "vertex welded", "vertices welded");
  add(degenerateRemoved, "degenerate triangle removed", "degenerate triangles removed");
  add(duplicatesRemoved, "duplicate triangle removed", "duplicate triangles removed");
  add(trianglesFlipped, "triangle flipped", "triangles flipped");
  add(unreferencedRemoved, "unreferenced vertex removed", "unreferenced vertices removed");
  add(nonOrientableComponents, "non-orientable component left as is", "non-orientable components left as is");
  add(nonManifoldEdgesLeft, "non-manifold edge left", "non-manifold edges left");
  add(nonManifoldVerticesLeft, "non-manifold vertex left", "non-manifold vertices left");
  if (parts.empty()) return "nothing to repair";
  return fmt::format("{}", fmt::join(parts, ", "));
}

RepairReport repairMesh(TriangleMesh& mesh, const RepairOptions& options) {
  RepairReport report;
  if (options.weldTolerance >= 0.0) report.weldedVertices = weldVertices(mesh, options.weldTolerance);

  // Degenerate and duplicate triangles in one pass, so a duplicate of a
  // degenerate triangle is counted once.
  const double diagonal = boundingBox(mesh).diagonal();
  const double areaLimit = options.areaTolerance * diagonal * diagonal;
  std::vector<bool> keep(mesh.triangles.size(), true);
  std::map<Triangle, int> seen;
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    const Triangle& tri = mesh.triangles[static_cast<std::size_t>(t)];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] || doubleArea(mesh, t) <= areaLimit) {
      keep[static_cast<std::size_t>(t)] = false;
      ++report.degenerateRemoved;
      continue;
    }
    Triangle key = tri;
    std::sort(key.begin(), key.end());
    if (!seen.try_emplace(key, t).second) {
      keep[static_cast<std::size_t>(t)] = false;
      ++report.duplicatesRemoved;
    }
  }
  if (report.degenerateRemoved + report.duplicatesRemoved > 0) mesh.keepTriangles(keep);

  if (options.fixOrientation && mesh.triangleCount() > 0) {
    const MeshTopology topology(mesh);
    std::vector<bool> flips;
    report.nonOrientableComponents = orientComponents(mesh, topology, flips);
    // Choose each component's global sign: outward if closed, else the
    // majority of the input triangles (the fewest changes).
    std::vector<int> flipped(static_cast<std::size_t>(topology.componentCount()), 0);
    for (int t = 0; t < mesh.triangleCount(); ++t)
      if (flips[static_cast<std::size_t>(t)]) ++flipped[static_cast<std::size_t>(topology.componentOf(t))];
    // Enclosed volume per component after propagation (about the box centre:
    // translation-invariant for a closed surface, and precise).
    const BoundingBox box = boundingBox(mesh);
    const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
    std::vector<double> volume(static_cast<std::size_t>(topology.componentCount()), 0.0);
    for (int t = 0; t < mesh.triangleCount(); ++t) {
      const Triangle& tri = mesh.triangles[static_cast<std::size_t>(t)];
      const Eigen::Vector3d a = mesh.positions[static_cast<std::size_t>(tri[0])] - centre;
      const Eigen::Vector3d b = mesh.positions[static_cast<std::size_t>(tri[1])] - centre;
      const Eigen::Vector3d c = mesh.positions[static_cast<std::size_t>(tri[2])] - centre;
      const double det = a.dot(b.cross(c));
      volume[static_cast<std::size_t>(topology.componentOf(t))] += flips[static_cast<std::size_t>(t)] ? -det : det;
    }
    std::vector<bool> invert(static_cast<std::size_t>(topology.componentCount()), false);
    for (int c = 0; c < topology.componentCount(); ++c) {
      const ComponentInfo& info = topology.components()[static_cast<std::size_t>(c)];
      invert[static_cast<std::size_t>(c)] = info.closed && info.manifold
                                                 ? volume[static_cast<std::size_t>(c)] < 0.0
                                                 : 2 * flipped[static_cast<std::size_t>(c)] > info.triangleCount;
    }
    for (int t = 0; t < mesh.triangleCount(); ++t)
      if (invert[static_cast<std::size_t>(topology.componentOf(t))]) flips[static_cast<std::size_t>(t)] = !flips[static_cast<std::size_t>(t)];
    for (int t = 0; t < mesh.triangleCount(); ++t)
      if (flips[static_cast<std::size_t>(t)]) {
        mesh.flipTriangle(t);
        ++report.trianglesFlipped;
      }
  }
  report.unreferencedRemoved = removeUnreferencedVertices(mesh);
  const ValidationReport left = validateMesh(mesh, ValidationOptions{options.areaTolerance});
  report.nonManifoldEdgesLeft = static_cast<int>(left.nonManifoldEdges.size());
  report.nonManifoldVerticesLeft = static_cast<int>(left.nonManifoldVertices.size());
  return report;
}

}  // namespace btf::engine
