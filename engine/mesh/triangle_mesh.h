#pragma once
// The indexed triangle mesh every mesh reader produces and every later stage
// (topology, parameterization, dressing) consumes.
//
// Units: positions are in the units of the source file (glTF: metres by its
// spec; OBJ/PLY/OFF: whatever the author used). Nothing is rescaled unless a
// caller asks for it; tolerances in this module are relative to the bounding
// box diagonal for that reason.
//
// Attributes keep their own index triples ("wedges", as OBJ does), so a UV seam
// or a hard normal edge survives position welding: triangle t has corners
// positions[triangles[t][k]], uvs[uvTriangles[t][k]], normals[normalTriangles[t][k]].
// A seam is an edge whose two triangles disagree on the UV indices of its ends.
// Formats with per-vertex attributes (PLY, OFF, glTF) load with
// uvTriangles == triangles.
#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace btf::engine {

// Three corner indices, counter-clockwise seen from outside (right-hand rule
// gives the outward normal).
using Triangle = std::array<int, 3>;

struct TriangleMesh {
  std::vector<Eigen::Vector3d> positions;  // file units
  std::vector<Triangle> triangles;         // indices into positions

  // Optional. uvTriangles is empty or has one entry per triangle. UVs follow the
  // OBJ/OpenGL convention: origin bottom-left, v up (glTF's v is flipped on load).
  std::vector<Eigen::Vector2d> uvs;
  std::vector<Triangle> uvTriangles;

  // Optional unit normals; normalTriangles is empty or one entry per triangle.
  std::vector<Eigen::Vector3d> normals;
  std::vector<Triangle> normalTriangles;

  int vertexCount() const { return static_cast<int>(positions.size()); }
  int triangleCount() const { return static_cast<int>(triangles.size()); }
  bool hasUvs() const { return !uvTriangles.empty(); }
  bool hasNormals() const { return !normalTriangles.empty(); }

  // Reverses the winding of triangle t in all index sets (corner 0 stays).
  void flipTriangle(int t);
  // Keeps the triangles whose keep[t] is true, in order, with their attributes.
  void keepTriangles(const std::vector<bool>& keep);
  // Appends `other`, offsetting its indices. Attributes are kept only when both
  // meshes have them (or this one is empty).
  void append(const TriangleMesh& other);
};

struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(0.0);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(0.0);
  double diagonal() const { return (max - min).norm(); }
};

// Box of all positions (referenced or not); a zero box for an empty mesh.
BoundingBox boundingBox(const TriangleMesh& mesh);

// Twice the area of triangle t (|cross product|), in file units squared.
double doubleArea(const TriangleMesh& mesh, int t);

// Unnormalized face normal (cross product of the edges), outward for CCW.
Eigen::Vector3d faceNormal(const TriangleMesh& mesh, int t);

// Signed volume enclosed by the triangles (positive when a closed surface is
// oriented outward), file units cubed. Computed about the box centre so large
// offsets do not cost precision.
double signedVolume(const TriangleMesh& mesh);

// Structural checks every reader runs before returning: index triples in
// range for every index set, attribute triples per triangle, finite values.
// Throws btf::Error "<name>: ..." naming the first offending element.
void checkMeshIndices(const TriangleMesh& mesh, const std::string& name);

}  // namespace btf::engine
