#pragma once
// Procedural shapes for the built-in demo and for tests.
//
// All are in abstract units (a unit-ish object centred at the origin unless
// stated), outward-oriented, manifold and free of degenerate triangles; all
// but the plane are closed. Every resolution parameter must be ≥ 1 (the torus
// needs ≥ 3 around each circle); invalid values throw btf::Error.
#include "engine/mesh/triangle_mesh.h"

namespace btf::engine {

// Grid in the z = 0 plane, normal +z, covering [0, cellsU·cellSize] ×
// [0, cellsV·cellSize], `subdivisions` quads per cell and side. UVs are the
// integer grid: a cell corner has UV (i, j) ∈ ℤ², so the plane is its own
// integer-grid map with one tile per cell. One boundary loop.
TriangleMesh makePlane(int cellsU, int cellsV, int subdivisions = 1, double cellSize = 1.0);

// Cube-sphere: each cube face a resolution × resolution grid, warped by
// tan(π/4·s) for near-uniform cells, projected onto the sphere of `radius`.
// 12·resolution² triangles, genus 0. Normals = position / radius.
TriangleMesh makeCubeSphere(int resolution, double radius = 1.0);

// Torus around the z axis: ring radius `majorRadius`, tube radius
// `minorRadius` < majorRadius, `ringSegments` × `tubeSegments` quads. UVs are
// analytic with seams: u = θ/2π along the ring, v = φ/2π around the tube, both
// in [0, 1] (scale by integers for an integer-grid map with more tiles).
// Genus 1.
TriangleMesh makeTorus(int ringSegments, int tubeSegments, double majorRadius = 1.0, double minorRadius = 0.35);

// Box [-halfExtent, halfExtent]³ with edges and corners rounded to
// `cornerRadius` (0 < cornerRadius ≤ halfExtent; = halfExtent gives a sphere),
// built from the same cube grid as makeCubeSphere. 12·resolution² triangles.
TriangleMesh makeRoundedCube(int resolution, double halfExtent = 1.0, double cornerRadius = 0.25);

// A rounded slab (3.0 × 1.2 × 0.6) pierced by three round through-holes
// along z, hole rims rounded: genus 3. Extracted by marching tetrahedra from
// an implicit function, about `resolution` grid cells along the long side;
// 40 gives about 15k triangles (quadratic in resolution). Precondition:
// resolution ≥ 16, below which the walls between the holes are not resolved.
TriangleMesh makeThreeHoles(int resolution = 40);

}  // namespace btf::engine
