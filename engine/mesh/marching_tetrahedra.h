#pragma once
// Iso-surface extraction by marching tetrahedra (Doi & Koide 1991, "An
// efficient method of triangulating equi-valued surfaces by using tetrahedral
// cells"), on a regular grid whose cubes are split into six tetrahedra around
// the main diagonal (the Freudenthal/Kuhn subdivision). Unlike marching cubes
// it has no ambiguous cases, and because the subdivision is the same in every
// cube, neighbouring cubes agree on shared faces: the output is a closed
// 2-manifold wherever the surface stays inside the box.
#include "engine/mesh/triangle_mesh.h"

#include <functional>

namespace btf::engine {

using ScalarField = std::function<double(const Eigen::Vector3d&)>;

// The surface f = 0 of `field` sampled on `cells` cubes spanning [lo, hi].
// Inside is f < 0 (a grid value of exactly 0 counts as outside); triangles
// are oriented towards f > 0. Precondition: cells ≥ 1 on every axis. For a
// closed result f must be > 0 on the box boundary. Grid values closer to 0
// than 5% of their largest difference to an axis neighbour are pushed to ±5%
// of it (the surface moves by a few percent of a cell instead of folding
// around the node), and crossings are interpolated linearly, clamped to
// [0.02, 0.98] of the grid edge, which bounds how thin a triangle can get.
// Deterministic.
TriangleMesh marchingTetrahedra(const ScalarField& field, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                const Eigen::Vector3i& cells);

}  // namespace btf::engine
