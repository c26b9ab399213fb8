#include "engine/mesh/procedural.h"

#include "engine/mesh/marching_tetrahedra.h"
#include "engine/util/error.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>

namespace btf::engine {
namespace {

// A quad (a, b, c, d) counter-clockwise; split along the shorter diagonal so
// the triangles stay well shaped on curved surfaces.
void addQuad(TriangleMesh& mesh, int a, int b, int c, int d) {
  const auto& p = mesh.positions;
  if ((p[static_cast<std::size_t>(a)] - p[static_cast<std::size_t>(c)]).squaredNorm() <=
      (p[static_cast<std::size_t>(b)] - p[static_cast<std::size_t>(d)]).squaredNorm()) {
    mesh.triangles.push_back({a, b, c});
    mesh.triangles.push_back({a, c, d});
  } else {
    mesh.triangles.push_back({a, b, d});
    mesh.triangles.push_back({b, c, d});
  }
}

void setPerVertexNormals(TriangleMesh& mesh, std::vector<Eigen::Vector3d> normals) {
  mesh.normals = std::move(normals);
  mesh.normalTriangles = mesh.triangles;
}

// The surface of the cube [-1, 1]³ as a welded grid, resolution cells per
// edge; vertices shared between faces are merged through their integer
// lattice coordinates, so the result is closed by construction.
TriangleMesh cubeGrid(int resolution) {
  // Face normal axis and tangent axes (a × b = n), sign of the normal.
  struct Face {
    int n, a, b;
    bool positive;
  };
  constexpr std::array<Face, 6> kFaces = {{
      {0, 1, 2, true}, {0, 2, 1, false}, {1, 2, 0, true}, {1, 0, 2, false}, {2, 0, 1, true}, {2, 1, 0, false},
  }};
  TriangleMesh mesh;
  std::map<std::array<int, 3>, int> lattice;
  std::vector<int> ids(static_cast<std::size_t>((resolution + 1) * (resolution + 1)));
  for (const Face& face : kFaces) {
    for (int j = 0; j <= resolution; ++j)
      for (int i = 0; i <= resolution; ++i) {
        std::array<int, 3> key{};
        key[static_cast<std::size_t>(face.n)] = face.positive ? resolution : 0;
        key[static_cast<std::size_t>(face.a)] = i;
        key[static_cast<std::size_t>(face.b)] = j;
        const auto [it, inserted] = lattice.try_emplace(key, mesh.vertexCount());
        if (inserted)
          mesh.positions.emplace_back(2.0 * key[0] / resolution - 1.0, 2.0 * key[1] / resolution - 1.0,
                                      2.0 * key[2] / resolution - 1.0);
        ids[static_cast<std::size_t>(j * (resolution + 1) + i)] = it->second;
      }
    for (int j = 0; j < resolution; ++j)
      for (int i = 0; i < resolution; ++i) {
        const auto at = [&](int u, int v) { return ids[static_cast<std::size_t>(v * (resolution + 1) + u)]; };
        // Counter-clockwise in (a, b); the diagonal is fixed here and chosen
        // again by the caller's geometry via addQuad.
        mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  return mesh;
}

// Re-splits every quad of a cubeGrid along its shorter diagonal after the
// vertices were moved (triangles 2q and 2q+1 form quad q).
void resplitQuads(TriangleMesh& mesh) {
  std::vector<Triangle> old = std::move(mesh.triangles);
  mesh.triangles.clear();
  for (std::size_t q = 0; q + 1 < old.size(); q += 2)
    addQuad(mesh, old[q][0], old[q][1], old[q][2], old[q + 1][2]);
}

void requireResolution(int value, int minimum, const char* what) {
  if (value < minimum) fail("procedural mesh: {} must be at least {}, got {}", what, minimum, value);
}

double smoothMax(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::max(a, b) + 0.25 * h * h * k;
}

Eigen::Vector3d fieldGradient(const ScalarField& field, const Eigen::Vector3d& p, double h) {
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(a);
    g[a] = (field(p + d) - field(p - d)) / (2.0 * h);
  }
  return g;
}

// Marching tetrahedra leaves slivers (angles down to ~2°). A few rounds of
// "move to the neighbours' centroid, then Newton-project back onto f = 0"
// even them out without leaving the surface; the connectivity is untouched.
void relaxOnSurface(TriangleMesh& mesh, const ScalarField& field, double h) {
  constexpr int kRounds = 4;
  std::vector<std::vector<int>> neighbours(mesh.positions.size());
  for (const Triangle& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      neighbours[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])].push_back(tri[static_cast<std::size_t>((k + 1) % 3)]);
    }
  for (int round = 0; round < kRounds; ++round) {
    std::vector<Eigen::Vector3d> next(mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (int w : neighbours[v]) centroid += mesh.positions[static_cast<std::size_t>(w)];
      Eigen::Vector3d p = centroid / static_cast<double>(neighbours[v].size());
      for (int newton = 0; newton < 3; ++newton) {
        const Eigen::Vector3d g = fieldGradient(field, p, h);
        p -= field(p) / g.squaredNorm() * g;
      }
      next[v] = p;
    }
    mesh.positions = std::move(next);
  }
}

}  // namespace

TriangleMesh makePlane(int cellsU, int cellsV, int subdivisions, double cellSize) {
  requireResolution(cellsU, 1, "cellsU");
  requireResolution(cellsV, 1, "cellsV");
  requireResolution(subdivisions, 1, "subdivisions");
  if (!(cellSize > 0.0)) fail("procedural mesh: cellSize must be positive, got {}", cellSize);
  const int nu = cellsU * subdivisions, nv = cellsV * subdivisions;
  TriangleMesh mesh;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const double u = static_cast<double>(i) / subdivisions, v = static_cast<double>(j) / subdivisions;
      mesh.positions.emplace_back(u * cellSize, v * cellSize, 0.0);
      mesh.uvs.emplace_back(u, v);
    }
  const auto id = [nu](int i, int j) { return j * (nu + 1) + i; };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) addQuad(mesh, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  mesh.uvTriangles = mesh.triangles;
  setPerVertexNormals(mesh, std::vector<Eigen::Vector3d>(mesh.positions.size(), Eigen::Vector3d::UnitZ()));
  return mesh;
}

TriangleMesh makeCubeSphere(int resolution, double radius) {
  requireResolution(resolution, 1, "resolution");
  if (!(radius > 0.0)) fail("procedural mesh: radius must be positive, got {}", radius);
  TriangleMesh mesh = cubeGrid(resolution);
  std::vector<Eigen::Vector3d> normals;
  for (Eigen::Vector3d& p : mesh.positions) {
    // tan warp: equal angles instead of equal cube steps, so cells near the
    // cube corners are not squeezed.
    const Eigen::Vector3d q(std::tan(std::numbers::pi / 4 * p.x()), std::tan(std::numbers::pi / 4 * p.y()),
                            std::tan(std::numbers::pi / 4 * p.z()));
    normals.push_back(q.normalized());
    p = radius * normals.back();
  }
  resplitQuads(mesh);
  setPerVertexNormals(mesh, std::move(normals));
  return mesh;
}

TriangleMesh makeRoundedCube(int resolution, double halfExtent, double cornerRadius) {
  requireResolution(resolution, 1, "resolution");
  if (!(halfExtent > 0.0) || !(cornerRadius > 0.0) || cornerRadius > halfExtent)
    fail("procedural mesh: rounded cube needs 0 < cornerRadius ({}) <= halfExtent ({})", cornerRadius, halfExtent);
  TriangleMesh mesh = cubeGrid(resolution);
  std::vector<Eigen::Vector3d> normals;
  const double core = halfExtent - cornerRadius;
  for (Eigen::Vector3d& p : mesh.positions) {
    // Nearest point of the inner box, then out by the radius along the
    // direction to the cube point: continuous and one-to-one from the cube.
    const Eigen::Vector3d q = halfExtent * p;
    const Eigen::Vector3d inner = q.cwiseMax(-core).cwiseMin(core);
    normals.push_back((q - inner).normalized());
    p = inner + cornerRadius * normals.back();
  }
  resplitQuads(mesh);
  setPerVertexNormals(mesh, std::move(normals));
  return mesh;
}

TriangleMesh makeTorus(int ringSegments, int tubeSegments, double majorRadius, double minorRadius) {
  requireResolution(ringSegments, 3, "ringSegments");
  requireResolution(tubeSegments, 3, "tubeSegments");
  if (!(minorRadius > 0.0) || !(majorRadius > minorRadius))
    fail("procedural mesh: torus needs 0 < minorRadius ({}) < majorRadius ({})", minorRadius, majorRadius);
  TriangleMesh mesh;
  std::vector<Eigen::Vector3d> normals;
  for (int j = 0; j < tubeSegments; ++j)
    for (int i = 0; i < ringSegments; ++i) {
      const double theta = 2.0 * std::numbers::pi * i / ringSegments;
      const double phi = 2.0 * std::numbers::pi * j / tubeSegments;
      const Eigen::Vector3d n(std::cos(phi) * std::cos(theta), std::cos(phi) * std::sin(theta), std::sin(phi));
      mesh.positions.push_back(majorRadius * Eigen::Vector3d(std::cos(theta), std::sin(theta), 0.0) + minorRadius * n);
      normals.push_back(n);
    }
  // UVs live on the unwrapped (ring+1) × (tube+1) grid: the last row/column
  // repeats the first with u or v = 1, which is where the seams are.
  for (int j = 0; j <= tubeSegments; ++j)
    for (int i = 0; i <= ringSegments; ++i)
      mesh.uvs.emplace_back(static_cast<double>(i) / ringSegments, static_cast<double>(j) / tubeSegments);
  const auto vid = [&](int i, int j) { return (j % tubeSegments) * ringSegments + (i % ringSegments); };
  const auto uid = [&](int i, int j) { return j * (ringSegments + 1) + i; };
  // ∂P/∂θ × ∂P/∂φ is the outward normal, so quads counter-clockwise in (i, j).
  for (int j = 0; j < tubeSegments; ++j)
    for (int i = 0; i < ringSegments; ++i) {
      mesh.triangles.push_back({vid(i, j), vid(i + 1, j), vid(i + 1, j + 1)});
      mesh.uvTriangles.push_back({uid(i, j), uid(i + 1, j), uid(i + 1, j + 1)});
      mesh.triangles.push_back({vid(i, j), vid(i + 1, j + 1), vid(i, j + 1)});
      mesh.uvTriangles.push_back({uid(i, j), uid(i + 1, j + 1), uid(i, j + 1)});
    }
  setPerVertexNormals(mesh, std::move(normals));
  return mesh;
}

TriangleMesh makeThreeHoles(int resolution) {
  requireResolution(resolution, 16, "resolution");
  const Eigen::Vector3d half(1.5, 0.6, 0.3);
  constexpr double kEdgeRadius = 0.15, kHoleRadius = 0.28, kRimRounding = 0.08;
  constexpr std::array<double, 3> kHoleX = {-0.9, 0.0, 0.9};
  // Signed distance of the rounded box, then the holes subtracted with a
  // smooth maximum that rounds the rims. Negative inside.
  const ScalarField field = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p.cwiseAbs() - half + Eigen::Vector3d::Constant(kEdgeRadius);
    double f = q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - kEdgeRadius;
    for (double hx : kHoleX)
      f = smoothMax(f, kHoleRadius - std::hypot(p.x() - hx, p.y()), kRimRounding);
    return f;
  };
  // Pad by two cells so the surface never touches the sampling box; the grid
  // is cubic so triangles are not stretched.
  const double spacing = 2.0 * half.x() / (resolution - 4);
  // The odd offsets keep grid planes off the flat faces of the slab, where
  // every node would sit on the surface.
  const Eigen::Vector3d lo = -half - spacing * Eigen::Vector3d(2.37, 2.29, 2.41);
  Eigen::Vector3i cells;
  for (int a = 0; a < 3; ++a) cells[a] = static_cast<int>(std::ceil((2.0 * half[a] + 4.0 * spacing) / spacing));
  const Eigen::Vector3d hi = lo + spacing * cells.cast<double>();
  TriangleMesh mesh = marchingTetrahedra(field, lo, hi, cells);
  relaxOnSurface(mesh, field, 1e-3 * spacing);
  std::vector<Eigen::Vector3d> normals;
  for (const Eigen::Vector3d& p : mesh.positions) normals.push_back(fieldGradient(field, p, 1e-3 * spacing).normalized());
  setPerVertexNormals(mesh, std::move(normals));
  return mesh;
}

}  // namespace btf::engine
