#include "engine/mesh/triangle_mesh.h"

#include "engine/util/error.h"

#include <Eigen/Geometry>

#include <cmath>
#include <utility>

namespace btf::engine {

void TriangleMesh::flipTriangle(int t) {
  std::swap(triangles[t][1], triangles[t][2]);
  if (hasUvs()) std::swap(uvTriangles[t][1], uvTriangles[t][2]);
  if (hasNormals()) std::swap(normalTriangles[t][1], normalTriangles[t][2]);
}

void TriangleMesh::keepTriangles(const std::vector<bool>& keep) {
  BTF_CHECK(keep.size() == triangles.size());
  auto filter = [&keep](std::vector<Triangle>& list) {
    if (list.empty()) return;
    std::size_t out = 0;
    for (std::size_t t = 0; t < list.size(); ++t)
      if (keep[t]) list[out++] = list[t];
    list.resize(out);
  };
  filter(uvTriangles);
  filter(normalTriangles);
  filter(triangles);
}

void TriangleMesh::append(const TriangleMesh& other) {
  const bool wasEmpty = triangles.empty() && positions.empty();
  const bool keepUvs = (wasEmpty || hasUvs()) && other.hasUvs();
  const bool keepNormals = (wasEmpty || hasNormals()) && other.hasNormals();
  auto offset = [](const Triangle& tri, int by) { return Triangle{tri[0] + by, tri[1] + by, tri[2] + by}; };

  const int positionBase = vertexCount();
  for (const Triangle& tri : other.triangles) triangles.push_back(offset(tri, positionBase));
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());

  if (keepUvs) {
    const int base = static_cast<int>(uvs.size());
    for (const Triangle& tri : other.uvTriangles) uvTriangles.push_back(offset(tri, base));
    uvs.insert(uvs.end(), other.uvs.begin(), other.uvs.end());
  } else {
    uvs.clear();
    uvTriangles.clear();
  }
  if (keepNormals) {
    const int base = static_cast<int>(normals.size());
    for (const Triangle& tri : other.normalTriangles) normalTriangles.push_back(offset(tri, base));
    normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  } else {
    normals.clear();
    normalTriangles.clear();
  }
}

BoundingBox boundingBox(const TriangleMesh& mesh) {
  BoundingBox box;
  if (mesh.positions.empty()) return box;
  box.min = box.max = mesh.positions.front();
  for (const Eigen::Vector3d& p : mesh.positions) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

Eigen::Vector3d faceNormal(const TriangleMesh& mesh, int t) {
  const Triangle& tri = mesh.triangles[t];
  const Eigen::Vector3d& a = mesh.positions[tri[0]];
  return (mesh.positions[tri[1]] - a).cross(mesh.positions[tri[2]] - a);
}

double doubleArea(const TriangleMesh& mesh, int t) { return faceNormal(mesh, t).norm(); }

double signedVolume(const TriangleMesh& mesh) {
  const BoundingBox box = boundingBox(mesh);
  const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
  double sum = 0.0;
  for (const Triangle& tri : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions[tri[0]] - centre;
    const Eigen::Vector3d b = mesh.positions[tri[1]] - centre;
    const Eigen::Vector3d c = mesh.positions[tri[2]] - centre;
    sum += a.dot(b.cross(c));
  }
  return sum / 6.0;
}

namespace {

void checkIndexSet(const std::vector<Triangle>& list, std::size_t valueCount, std::size_t triangleCount,
                   const char* what, const std::string& name) {
  if (list.empty()) return;
  if (list.size() != triangleCount)
    fail("{}: {} index triples for {} triangles", name, list.size(), triangleCount);
  for (std::size_t t = 0; t < list.size(); ++t)
    for (int index : list[t])
      if (index < 0 || static_cast<std::size_t>(index) >= valueCount)
        fail("{}: triangle {} has {} index {} out of range (0..{})", name, t, what, index,
             static_cast<long long>(valueCount) - 1);
}

}  // namespace

void checkMeshIndices(const TriangleMesh& mesh, const std::string& name) {
  const std::size_t n = mesh.triangles.size();
  checkIndexSet(mesh.triangles, mesh.positions.size(), n, "vertex", name);
  checkIndexSet(mesh.uvTriangles, mesh.uvs.size(), n, "uv", name);
  checkIndexSet(mesh.normalTriangles, mesh.normals.size(), n, "normal", name);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    if (!mesh.positions[i].allFinite())
      fail("{}: vertex {} has a non-finite coordinate ({}, {}, {})", name, i, mesh.positions[i].x(),
           mesh.positions[i].y(), mesh.positions[i].z());
  for (std::size_t i = 0; i < mesh.uvs.size(); ++i)
    if (!mesh.uvs[i].allFinite()) fail("{}: uv {} is not finite", name, i);
  for (std::size_t i = 0; i < mesh.normals.size(); ++i)
    if (!mesh.normals[i].allFinite()) fail("{}: normal {} is not finite", name, i);
}

}  // namespace btf::engine
