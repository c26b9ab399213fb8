// loadMesh: format detection, reading, the checks every format shares, and
// the optional clean-up pipeline (weld → compact → repair → manifold check).
#include "engine/mesh/mesh_io.h"

#include "engine/mesh/validation.h"
#include "engine/mesh/weld.h"
#include "engine/util/error.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace btf::engine {
namespace {

std::string readWholeFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail("{}: no such file", path.string());
  if (std::filesystem::is_directory(path, ec)) fail("{}: is a directory, not a mesh file", path.string());
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("{}: cannot open for reading", path.string());
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) fail("{}: read error", path.string());
  return std::move(buffer).str();
}

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Magic bytes first (they survive renamed files), then the extension.
MeshFormat sniff(const std::string& head, const std::filesystem::path& path) {
  if (head.size() >= 4 && std::memcmp(head.data(), "glTF", 4) == 0) return MeshFormat::Glb;
  if (head.starts_with("ply\n") || head.starts_with("ply\r")) return MeshFormat::Ply;
  std::size_t i = 0;
  while (i < head.size() && std::isspace(static_cast<unsigned char>(head[i]))) ++i;
  if (i < head.size() && head[i] == '{') return MeshFormat::Gltf;
  // OFF: the first token (after comments) ends in "OFF" ([ST][C][N]OFF).
  std::size_t p = 0;
  while (p < head.size()) {
    while (p < head.size() && std::isspace(static_cast<unsigned char>(head[p]))) ++p;
    if (p < head.size() && head[p] == '#') {
      p = head.find('\n', p);
      if (p == std::string::npos) break;
      continue;
    }
    std::size_t end = p;
    while (end < head.size() && !std::isspace(static_cast<unsigned char>(head[end])) && head[end] != '#') ++end;
    const std::string_view token(head.data() + p, end - p);
    if (token.size() >= 3 && token.size() <= 7 && token.ends_with("OFF")) return MeshFormat::Off;
    break;
  }
  const std::string ext = lowerExtension(path);
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".off") return MeshFormat::Off;
  if (ext == ".gltf") return MeshFormat::Gltf;
  if (ext == ".glb") return MeshFormat::Glb;
  return MeshFormat::Auto;
}

}  // namespace

const char* meshFormatName(MeshFormat format) {
  switch (format) {
    case MeshFormat::Auto: return "auto";
    case MeshFormat::Obj: return "OBJ";
    case MeshFormat::Ply: return "PLY";
    case MeshFormat::Off: return "OFF";
    case MeshFormat::Gltf: return "glTF";
    case MeshFormat::Glb: return "GLB";
  }
  return "?";
}

MeshFormat detectMeshFormat(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("{}: cannot open for reading", name);
  std::string head(512, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.empty()) fail("{}: empty file", name);
  const MeshFormat format = sniff(head, path);
  if (format == MeshFormat::Auto)
    fail("{}: not a mesh file: unrecognised content and extension '{}' (supported: OBJ, PLY, OFF, glTF, GLB)", name,
         path.extension().string());
  return format;
}

TriangleMesh loadMesh(const std::filesystem::path& path, const LoadOptions& options, LoadReport* report) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail("{}: no such file", name);
  const MeshFormat format = options.format == MeshFormat::Auto ? detectMeshFormat(path) : options.format;

  TriangleMesh mesh;
  if (format == MeshFormat::Gltf || format == MeshFormat::Glb) {
    mesh = readGltf(path);
  } else {
    const std::string bytes = readWholeFile(path);
    if (bytes.empty()) fail("{}: empty file", name);
    if (format == MeshFormat::Obj) mesh = readObj(bytes, name);
    else if (format == MeshFormat::Ply) mesh = readPly(bytes, name);
    else mesh = readOff(bytes, name);
  }
  checkMeshIndices(mesh, name);
  if (mesh.triangles.empty()) fail("{}: empty mesh: {} vertices and no triangles", name, mesh.vertexCount());

  LoadReport local;
  local.format = format;
  local.verticesRead = mesh.vertexCount();
  local.trianglesRead = mesh.triangleCount();
  if (options.weld) local.weldedVertices = weldVertices(mesh, options.weldTolerance);
  if (options.removeUnreferenced) local.unreferencedRemoved = removeUnreferencedVertices(mesh);
  if (options.repair) {
    local.repair = repairMesh(mesh, options.repairOptions);
    if (mesh.triangles.empty()) fail("{}: no triangles left after removing degenerate ones", name);
  }
  if (options.requireManifold) requireManifold(mesh, name, ValidationOptions{options.repairOptions.areaTolerance});
  if (report) *report = local;
  return mesh;
}

void saveMeshAny(const std::filesystem::path& path, const TriangleMesh& mesh) {
  const std::string ext = lowerExtension(path);
  if (ext == ".obj") return saveObj(path, mesh);
  if (ext == ".ply") return savePly(path, mesh);
  fail("{}: cannot write meshes as '{}' (use .obj or .ply)", path.string(), ext);
}

}  // namespace btf::engine
