// Geomview OFF: reader.
//
// Header keyword [ST][C][N]OFF (texture coordinates, colours, normals per
// vertex, in that order on a vertex line after x y z), optionally followed on
// the same line by the counts "nv nf [ne]". One vertex or face per line; '#'
// starts a comment; face colours after the indices are ignored. The 4D and
// n-dimensional variants (4OFF, nOFF) are rejected.
#include "engine/mesh/mesh_io.h"
#include "engine/mesh/text_scanner.h"

#include <vector>

namespace btf::engine {
namespace {

struct OffVariant {
  bool texture = false, colour = false, normal = false;
};

bool parseOffKeyword(std::string_view keyword, OffVariant& variant) {
  if (keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF") return false;
  std::string_view prefix = keyword.substr(0, keyword.size() - 3);
  if (prefix.starts_with("ST")) {
    variant.texture = true;
    prefix.remove_prefix(2);
  }
  if (prefix.starts_with("C")) {
    variant.colour = true;
    prefix.remove_prefix(1);
  }
  if (prefix.starts_with("N")) {
    variant.normal = true;
    prefix.remove_prefix(1);
  }
  return prefix.empty();
}

// Next line with content; false at the end of the text.
bool nextContentLine(detail::TextScanner& scan) {
  while (scan.nextLine('#'))
    if (!scan.atLineEnd()) return true;
  return false;
}

}  // namespace

TriangleMesh readOff(const std::string& text, const std::string& name) {
  detail::TextScanner scan(text, name);
  if (!nextContentLine(scan)) fail("{}: empty file", name);
  OffVariant variant;
  const std::string_view keyword = scan.token();
  if (!parseOffKeyword(keyword, variant))
    scan.error("'{}' is not an OFF header (4OFF and nOFF are not supported)", keyword);

  if (scan.atLineEnd() && !nextContentLine(scan)) fail("{}: OFF file ends before the counts", name);
  const long long vertexCount = scan.integer("vertex count");
  const long long faceCount = scan.integer("face count");
  if (vertexCount < 0 || faceCount < 0) scan.error("negative counts");

  TriangleMesh mesh;
  std::vector<Eigen::Vector2d> uvs;
  std::vector<Eigen::Vector3d> normals;
  std::vector<std::string_view> tokens;
  for (long long i = 0; i < vertexCount; ++i) {
    if (!nextContentLine(scan)) fail("{}: OFF file ends after {} of {} vertices", name, i, vertexCount);
    const double x = scan.finiteDouble("vertex x");
    const double y = scan.finiteDouble("vertex y");
    const double z = scan.finiteDouble("vertex z");
    mesh.positions.emplace_back(x, y, z);
    if (variant.normal) {
      const double nx = scan.finiteDouble("normal x");
      const double ny = scan.finiteDouble("normal y");
      const double nz = scan.finiteDouble("normal z");
      normals.emplace_back(nx, ny, nz);
    }
    if (variant.texture) {
      // Colours (3 or 4 components, ints or floats) sit between the normal and the
      // texture coordinates, so s t are the last two tokens of the line.
      tokens.clear();
      for (std::string_view tok = scan.token(); !tok.empty(); tok = scan.token()) tokens.push_back(tok);
      if (tokens.size() < 2) scan.error("vertex without texture coordinates in an STOFF file");
      const double s = scan.parseDouble(tokens[tokens.size() - 2], "texture s");
      const double t = scan.parseDouble(tokens[tokens.size() - 1], "texture t");
      uvs.emplace_back(s, t);
    }
  }
  std::vector<int> polygon;
  for (long long f = 0; f < faceCount; ++f) {
    if (!nextContentLine(scan)) fail("{}: OFF file ends after {} of {} faces", name, f, faceCount);
    const long long n = scan.integer("face vertex count");
    if (n < 3) scan.error("face with {} vertices (at least 3 needed)", n);
    polygon.clear();
    for (long long k = 0; k < n; ++k) {
      const long long index = scan.integer("face index");
      if (index < 0 || index >= vertexCount) scan.error("face index {} out of range ({} vertices)", index, vertexCount);
      polygon.push_back(static_cast<int>(index));
    }
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) mesh.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }
  if (variant.texture) {
    mesh.uvs = std::move(uvs);
    mesh.uvTriangles = mesh.triangles;
  }
  if (variant.normal) {
    mesh.normals = std::move(normals);
    mesh.normalTriangles = mesh.triangles;
  }
  return mesh;
}

}  // namespace btf::engine
