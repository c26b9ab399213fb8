#include "engine/mesh/marching_tetrahedra.h"

#include "engine/util/error.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace btf::engine {
namespace {

constexpr double kMinEdgeFraction = 0.02;
constexpr double kNodePush = 0.05;

// The six tetrahedra of a unit cube, as corner bits (x = 1, y = 2, z = 4):
// each walks from corner 0 to corner 7 along one permutation of the axes.
constexpr std::array<std::array<int, 4>, 6> kKuhnTets = {{
    {0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7},
}};

}  // namespace

TriangleMesh marchingTetrahedra(const ScalarField& field, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                const Eigen::Vector3i& cells) {
  BTF_CHECK(cells.minCoeff() >= 1);
  const std::int64_t nx = cells.x() + 1, ny = cells.y() + 1, nz = cells.z() + 1;
  const Eigen::Vector3d step = (hi - lo).cwiseQuotient(cells.cast<double>());
  auto gridPoint = [&](std::int64_t id) {
    const std::int64_t i = id % nx, j = (id / nx) % ny, k = id / (nx * ny);
    return Eigen::Vector3d(lo + Eigen::Vector3d(double(i), double(j), double(k)).cwiseProduct(step));
  };
  std::vector<double> values(static_cast<std::size_t>(nx * ny * nz));
  for (std::int64_t id = 0; id < nx * ny * nz; ++id) values[static_cast<std::size_t>(id)] = field(gridPoint(id));
  // A grid value almost on the surface would put crossings next to that node
  // on all its edges, making tiny triangles that fold across each other. Push
  // such values off the surface by a fraction of the local variation (all
  // tetrahedra around the node agree, so the surface moves, without folds, by
  // at most ~kNodePush of a cell).
  const std::vector<double> raw = values;
  const std::array<std::int64_t, 3> strides = {1, nx, nx * ny};
  const std::array<std::int64_t, 3> extent = {nx, ny, nz};
  for (std::int64_t id = 0; id < nx * ny * nz; ++id) {
    const std::array<std::int64_t, 3> ijk = {id % nx, (id / nx) % ny, id / (nx * ny)};
    double variation = 0.0;
    for (int a = 0; a < 3; ++a) {
      if (ijk[static_cast<std::size_t>(a)] > 0)
        variation = std::max(variation, std::abs(raw[static_cast<std::size_t>(id - strides[static_cast<std::size_t>(a)])] - raw[static_cast<std::size_t>(id)]));
      if (ijk[static_cast<std::size_t>(a)] + 1 < extent[static_cast<std::size_t>(a)])
        variation = std::max(variation, std::abs(raw[static_cast<std::size_t>(id + strides[static_cast<std::size_t>(a)])] - raw[static_cast<std::size_t>(id)]));
    }
    double& f = values[static_cast<std::size_t>(id)];
    if (std::abs(f) < kNodePush * variation) f = f < 0.0 ? -kNodePush * variation : kNodePush * variation;
  }
  auto inside = [&values](std::int64_t id) { return values[static_cast<std::size_t>(id)] < 0.0; };

  TriangleMesh mesh;
  std::unordered_map<std::uint64_t, int> edgeVertex;
  const std::uint64_t idCount = static_cast<std::uint64_t>(nx * ny * nz);
  // The crossing on grid edge (a, b), shared by every tetrahedron using that edge.
  auto crossing = [&](std::int64_t a, std::int64_t b) {
    if (a > b) std::swap(a, b);
    const std::uint64_t key = static_cast<std::uint64_t>(a) * idCount + static_cast<std::uint64_t>(b);
    const auto [it, inserted] = edgeVertex.try_emplace(key, mesh.vertexCount());
    if (inserted) {
      const double fa = values[static_cast<std::size_t>(a)], fb = values[static_cast<std::size_t>(b)];
      const double t = std::clamp(fa / (fa - fb), kMinEdgeFraction, 1.0 - kMinEdgeFraction);
      mesh.positions.push_back((1.0 - t) * gridPoint(a) + t * gridPoint(b));
    }
    return it->second;
  };
  // Orientation is decided on the midpoints of the cut edges, where each piece
  // is planar and strictly separates inside from outside corners; the cyclic
  // order stays valid for any crossing inside the edges.
  auto emit = [&](std::array<std::pair<std::int64_t, std::int64_t>, 3> cut, const Eigen::Vector3d& outward) {
    std::array<Eigen::Vector3d, 3> mid;
    for (int i = 0; i < 3; ++i) mid[static_cast<std::size_t>(i)] = 0.5 * (gridPoint(cut[static_cast<std::size_t>(i)].first) + gridPoint(cut[static_cast<std::size_t>(i)].second));
    if ((mid[1] - mid[0]).cross(mid[2] - mid[0]).dot(outward) < 0.0) std::swap(cut[1], cut[2]);
    mesh.triangles.push_back({crossing(cut[0].first, cut[0].second), crossing(cut[1].first, cut[1].second),
                              crossing(cut[2].first, cut[2].second)});
  };

  for (std::int64_t k = 0; k + 1 < nz; ++k)
    for (std::int64_t j = 0; j + 1 < ny; ++j)
      for (std::int64_t i = 0; i + 1 < nx; ++i) {
        std::array<std::int64_t, 8> corner;
        for (int c = 0; c < 8; ++c)
          corner[static_cast<std::size_t>(c)] = (i + (c & 1)) + nx * ((j + ((c >> 1) & 1)) + ny * (k + ((c >> 2) & 1)));
        for (const auto& tet : kKuhnTets) {
          std::array<std::int64_t, 4> in{}, out{};
          int nin = 0, nout = 0;
          for (int c : tet) {
            const std::int64_t id = corner[static_cast<std::size_t>(c)];
            if (inside(id)) in[static_cast<std::size_t>(nin++)] = id;
            else out[static_cast<std::size_t>(nout++)] = id;
          }
          if (nin == 0 || nout == 0) continue;
          Eigen::Vector3d outward = Eigen::Vector3d::Zero();
          for (int a = 0; a < nout; ++a) outward += gridPoint(out[static_cast<std::size_t>(a)]) / nout;
          for (int a = 0; a < nin; ++a) outward -= gridPoint(in[static_cast<std::size_t>(a)]) / nin;
          if (nin == 1) {
            emit({{{in[0], out[0]}, {in[0], out[1]}, {in[0], out[2]}}}, outward);
          } else if (nout == 1) {
            emit({{{in[0], out[0]}, {in[1], out[0]}, {in[2], out[0]}}}, outward);
          } else {
            // Quad ac, ad, bd, bc (a, b inside; c, d outside), split along ac–bd.
            const auto a = in[0], b = in[1], c = out[0], d = out[1];
            emit({{{a, c}, {a, d}, {b, d}}}, outward);
            emit({{{a, c}, {b, d}, {b, c}}}, outward);
          }
        }
      }
  return mesh;
}

}  // namespace btf::engine
