#pragma once
// Mesh files in and out: OBJ, PLY (ascii, binary little/big endian), OFF and
// glTF 2.0 (.gltf with embedded or external buffers, .glb).
//
// Every reader returns a TriangleMesh in the file's own units (see
// triangle_mesh.h), with polygons triangulated as fans (0, i, i+1) and indices
// checked. Errors are btf::Error messages that start with the file name and,
// for text formats, give the line: "bunny.obj:12: face index 9 out of range
// (5 vertices)".
#include "engine/mesh/repair.h"
#include "engine/mesh/triangle_mesh.h"

#include <filesystem>
#include <string>

namespace btf::engine {

enum class MeshFormat { Auto, Obj, Ply, Off, Gltf, Glb };

const char* meshFormatName(MeshFormat format);

struct LoadOptions {
  MeshFormat format = MeshFormat::Auto;  // Auto: magic bytes first, then the extension
  // Merge positions closer than weldTolerance × bounding-box diagonal. On by
  // default because glTF and PLY exporters split vertices at UV/normal seams,
  // which would otherwise read as boundaries; UVs keep their own index, so
  // seams survive (see triangle_mesh.h).
  bool weld = true;
  double weldTolerance = 1e-6;
  bool removeUnreferenced = true;
  // Run repairMesh() after welding (drop degenerate/duplicate triangles, fix
  // orientation); what it did goes to LoadReport::repair.
  bool repair = false;
  RepairOptions repairOptions;
  // Throw btf::Error naming the file if the result is not a consistently
  // oriented manifold without degenerate triangles (see requireManifold()).
  bool requireManifold = false;
};

struct LoadReport {
  MeshFormat format = MeshFormat::Auto;  // the format actually read
  int verticesRead = 0;
  int trianglesRead = 0;  // after fan triangulation
  int weldedVertices = 0;
  int unreferencedRemoved = 0;
  RepairReport repair;  // empty unless LoadOptions::repair
};

// Reads any supported file. Throws btf::Error naming the file: missing or
// unreadable, empty, not a mesh, malformed, index out of range, NaN/Inf, no
// triangles, truncated binary data.
TriangleMesh loadMesh(const std::filesystem::path& path, const LoadOptions& options = {},
                      LoadReport* report = nullptr);

// The format loadMesh would pick: magic bytes ("ply", "glTF", "OFF", '{'),
// then the extension. Throws when neither identifies a mesh format.
MeshFormat detectMeshFormat(const std::filesystem::path& path);

// The raw readers (no welding). `name` is used in error messages; the text
// readers take the file contents so tests and callers can parse from memory.
TriangleMesh readObj(const std::string& text, const std::string& name);
TriangleMesh readPly(const std::string& bytes, const std::string& name);
TriangleMesh readOff(const std::string& text, const std::string& name);
// glTF/GLB are read from a path because external buffers resolve relative to it.
// All triangle primitives (TRIANGLES, STRIP, FAN) of all nodes of the default
// scene (scene 0 if none is marked default; every mesh once if
// the file has no scenes) with node transforms applied; POSITION, NORMAL and
// TEXCOORD_0. Mirroring transforms flip the winding so normals stay outward.
TriangleMesh readGltf(const std::filesystem::path& path);

// Writes OBJ (v, vt, vn, f v/vt/vn) atomically; doubles round-trip exactly.
void saveObj(const std::filesystem::path& path, const TriangleMesh& mesh);
// Writes binary little-endian PLY atomically (vertex x y z [nx ny nz] [u v],
// face vertex_indices). Vertices are split where UVs or normals have seams.
void savePly(const std::filesystem::path& path, const TriangleMesh& mesh);
// By extension: .obj or .ply; anything else throws btf::Error.
void saveMeshAny(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace btf::engine
