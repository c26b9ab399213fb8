#include "engine/mesh/weld.h"

#include "engine/util/error.h"

#include <cmath>
#include <cstdint>
#include <map>
#include <tuple>
#include <unordered_map>

namespace btf::engine {
namespace {

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};

struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

void remapIndices(std::vector<Triangle>& list, const std::vector<int>& map) {
  for (Triangle& tri : list)
    for (int& index : tri) index = map[static_cast<std::size_t>(index)];
}

// Exact-value dedup of a value list referenced by `list`.
template <typename Vec>
void mergeEqualValues(std::vector<Vec>& values, std::vector<Triangle>& list) {
  if (list.empty()) return;
  auto less = [](const Vec& a, const Vec& b) {
    for (int i = 0; i < a.size(); ++i)
      if (a[i] != b[i]) return a[i] < b[i];
    return false;
  };
  std::map<Vec, int, decltype(less)> seen(less);
  std::vector<int> map(values.size());
  std::vector<Vec> kept;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto [it, inserted] = seen.try_emplace(values[i], static_cast<int>(kept.size()));
    if (inserted) kept.push_back(values[i]);
    map[i] = it->second;
  }
  values = std::move(kept);
  remapIndices(list, map);
}

}  // namespace

int weldVertices(TriangleMesh& mesh, double relativeTolerance) {
  BTF_CHECK(relativeTolerance >= 0.0);
  const int n = mesh.vertexCount();
  std::vector<int> map(static_cast<std::size_t>(n));
  int merged = 0;
  const double tolerance = relativeTolerance * boundingBox(mesh).diagonal();
  if (tolerance <= 0.0) {
    auto less = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
    };
    std::map<Eigen::Vector3d, int, decltype(less)> seen(less);
    for (int v = 0; v < n; ++v) {
      const auto [it, inserted] = seen.try_emplace(mesh.positions[v], v);
      map[v] = it->second;
      merged += inserted ? 0 : 1;
    }
  } else {
    // Grid of cell size = tolerance: a partner within tolerance is in one of
    // the 27 cells around a vertex's own.
    std::unordered_map<CellKey, std::vector<int>, CellHash> grid;
    grid.reserve(static_cast<std::size_t>(n));
    const double tol2 = tolerance * tolerance;
    for (int v = 0; v < n; ++v) {
      const Eigen::Vector3d& p = mesh.positions[v];
      const CellKey cell{static_cast<std::int64_t>(std::floor(p.x() / tolerance)),
                         static_cast<std::int64_t>(std::floor(p.y() / tolerance)),
                         static_cast<std::int64_t>(std::floor(p.z() / tolerance))};
      int target = v;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const auto it = grid.find({cell.x + dx, cell.y + dy, cell.z + dz});
            if (it == grid.end()) continue;
            for (int other : it->second)
              if (other < target && (mesh.positions[other] - p).squaredNorm() <= tol2) target = other;
          }
      map[v] = target;
      if (target == v) grid[cell].push_back(v);
      else ++merged;
    }
  }
  remapIndices(mesh.triangles, map);
  mergeEqualValues(mesh.uvs, mesh.uvTriangles);
  return merged;
}

int removeUnreferencedVertices(TriangleMesh& mesh) {
  auto compact = [](auto& values, std::vector<Triangle>& list) {
    std::vector<int> map(values.size(), -1);
    for (const Triangle& tri : list)
      for (int index : tri) map[static_cast<std::size_t>(index)] = 0;
    int next = 0;
    for (std::size_t i = 0; i < values.size(); ++i)
      if (map[i] == 0) {
        values[static_cast<std::size_t>(next)] = values[i];
        map[i] = next++;
      }
    const int removed = static_cast<int>(values.size()) - next;
    values.resize(static_cast<std::size_t>(next));
    remapIndices(list, map);
    return removed;
  };
  const int removed = compact(mesh.positions, mesh.triangles);
  compact(mesh.uvs, mesh.uvTriangles);
  compact(mesh.normals, mesh.normalTriangles);
  return removed;
}

}  // namespace btf::engine
