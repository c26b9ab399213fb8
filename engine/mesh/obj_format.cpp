// Wavefront OBJ: reader and writer.
//
// Reader scope: v (extra components such as w or vertex colours are ignored),
// vt, vn, f with "v", "v/vt", "v//vn", "v/vt/vn" corners, 1-based or negative
// (relative) indices, polygons triangulated as fans, '#' comments and all
// other statements of the OBJ spec skipped. A line that is no OBJ statement at
// all is an error: it is the cheapest sign that the file is not a mesh.
// UVs (normals) are kept only if every face has them, since a TriangleMesh
// attribute covers all triangles or none.
#include "engine/mesh/mesh_io.h"
#include "engine/mesh/text_scanner.h"
#include "engine/util/atomic_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>

namespace btf::engine {
namespace {

// Statements the reader accepts and ignores (free-form geometry, grouping,
// display attributes).
constexpr std::array<std::string_view, 36> kIgnoredStatements = {
    "vp", "l", "p", "o", "g", "s", "mg", "usemtl", "usemap", "mtllib", "maplib", "lod",
    "shadow_obj", "trace_obj", "bevel", "c_interp", "d_interp", "cstype", "deg", "bmat", "step", "curv",
    "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "con", "ctech", "stech", "call", "csh",
    "res"};

struct Corner {
  int v = -1, vt = -1, vn = -1;  // 0-based; -1 absent
};

// Resolves a 1-based or negative OBJ index against the count seen so far.
int resolveIndex(const detail::TextScanner& scan, std::string_view tok, std::size_t count, const char* what) {
  const long long raw = scan.parseInteger(tok, what);
  if (raw == 0) scan.error("{} 0 is invalid (OBJ indices start at 1)", what);
  const long long index = raw > 0 ? raw - 1 : static_cast<long long>(count) + raw;
  if (index < 0 || index >= static_cast<long long>(count))
    scan.error("{} {} out of range ({} defined so far)", what, raw, count);
  return static_cast<int>(index);
}

}  // namespace

TriangleMesh readObj(const std::string& text, const std::string& name) {
  TriangleMesh mesh;
  std::vector<Eigen::Vector2d> uvs;
  std::vector<Eigen::Vector3d> normals;
  std::vector<Triangle> uvTris, normalTris;
  bool allHaveUv = true, allHaveNormal = true;
  std::vector<Corner> corners;

  detail::TextScanner scan(text, name);
  while (scan.nextLine('#')) {
    const std::string_view keyword = scan.token();
    if (keyword.empty()) continue;
    if (keyword == "v") {
      const double x = scan.finiteDouble("vertex x");
      const double y = scan.finiteDouble("vertex y");
      const double z = scan.finiteDouble("vertex z");
      mesh.positions.emplace_back(x, y, z);
    } else if (keyword == "vt") {
      const double u = scan.finiteDouble("texture u");
      const std::string_view vTok = scan.token();  // v is optional in the spec (1D textures)
      const double v = vTok.empty() ? 0.0 : scan.parseDouble(vTok, "texture v");
      if (!std::isfinite(v)) scan.error("texture v is not finite");
      uvs.emplace_back(u, v);
    } else if (keyword == "vn") {
      const double x = scan.finiteDouble("normal x");
      const double y = scan.finiteDouble("normal y");
      const double z = scan.finiteDouble("normal z");
      normals.emplace_back(x, y, z);
    } else if (keyword == "f" || keyword == "fo") {
      corners.clear();
      for (std::string_view tok = scan.token(); !tok.empty(); tok = scan.token()) {
        Corner c;
        const std::size_t s1 = tok.find('/');
        c.v = resolveIndex(scan, tok.substr(0, s1), mesh.positions.size(), "vertex index");
        if (s1 != std::string_view::npos) {
          const std::string_view rest = tok.substr(s1 + 1);
          const std::size_t s2 = rest.find('/');
          const std::string_view vt = rest.substr(0, s2);
          if (!vt.empty()) c.vt = resolveIndex(scan, vt, uvs.size(), "texture index");
          if (s2 != std::string_view::npos) {
            const std::string_view vn = rest.substr(s2 + 1);
            if (!vn.empty()) c.vn = resolveIndex(scan, vn, normals.size(), "normal index");
          }
        }
        corners.push_back(c);
      }
      if (corners.size() < 3) scan.error("face with {} vertices (at least 3 needed)", corners.size());
      const bool faceUv = std::all_of(corners.begin(), corners.end(), [](const Corner& c) { return c.vt >= 0; });
      const bool faceNormal =
          std::all_of(corners.begin(), corners.end(), [](const Corner& c) { return c.vn >= 0; });
      allHaveUv = allHaveUv && faceUv;
      allHaveNormal = allHaveNormal && faceNormal;
      for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
        const Corner& a = corners[0];
        const Corner& b = corners[i];
        const Corner& c = corners[i + 1];
        mesh.triangles.push_back({a.v, b.v, c.v});
        if (allHaveUv) uvTris.push_back({a.vt, b.vt, c.vt});
        if (allHaveNormal) normalTris.push_back({a.vn, b.vn, c.vn});
      }
    } else if (std::find(kIgnoredStatements.begin(), kIgnoredStatements.end(), keyword) ==
               kIgnoredStatements.end()) {
      const std::string_view line = scan.line();
      scan.error("'{}' is not an OBJ statement (not an OBJ mesh?)", line.substr(0, std::min<std::size_t>(line.size(), 40)));
    }
  }
  if (mesh.positions.empty() && mesh.triangles.empty()) fail("{}: no vertices or faces: not an OBJ mesh", name);
  if (allHaveUv && !uvs.empty()) {
    mesh.uvs = std::move(uvs);
    mesh.uvTriangles = std::move(uvTris);
  }
  if (allHaveNormal && !normals.empty()) {
    mesh.normals = std::move(normals);
    mesh.normalTriangles = std::move(normalTris);
  }
  return mesh;
}

void saveObj(const std::filesystem::path& path, const TriangleMesh& mesh) {
  checkMeshIndices(mesh, path.string());
  AtomicFile file(path);
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "# btftile mesh: {} vertices, {} triangles\n", mesh.vertexCount(),
                 mesh.triangleCount());
  // "{}" is the shortest representation that round-trips the double exactly.
  for (const Eigen::Vector3d& p : mesh.positions) fmt::format_to(std::back_inserter(out), "v {} {} {}\n", p.x(), p.y(), p.z());
  for (const Eigen::Vector2d& uv : mesh.uvs) fmt::format_to(std::back_inserter(out), "vt {} {}\n", uv.x(), uv.y());
  for (const Eigen::Vector3d& n : mesh.normals) fmt::format_to(std::back_inserter(out), "vn {} {} {}\n", n.x(), n.y(), n.z());
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    out.push_back('f');
    for (int k = 0; k < 3; ++k) {
      fmt::format_to(std::back_inserter(out), " {}", mesh.triangles[t][k] + 1);
      if (mesh.hasUvs() || mesh.hasNormals()) out.push_back('/');
      if (mesh.hasUvs()) fmt::format_to(std::back_inserter(out), "{}", mesh.uvTriangles[t][k] + 1);
      if (mesh.hasNormals()) fmt::format_to(std::back_inserter(out), "/{}", mesh.normalTriangles[t][k] + 1);
    }
    out.push_back('\n');
    if (out.size() > (1u << 20)) {
      file.write(out.data(), out.size());
      out.clear();
    }
  }
  file.write(out.data(), out.size());
  file.commit();
}

}  // namespace btf::engine
