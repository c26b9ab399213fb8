#include "engine/mesh/mesh_io.h"
#include "engine/util/error.h"
#include "mesh_test_util.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

namespace btf::engine {
namespace {

using testing::testDir;
using testing::writeFile;

// The square pyramid every format test reads:
//
//          4 (0.5, 0.5, 1)           base z = 0, seen from above:
//         /|\                            3 ---- 2
//        / | \                           |      |
//       0--|--1 ...                      0 ---- 1
//
// The base quad is listed 0 3 2 1 (counter-clockwise seen from below, i.e.
// outward), so its fan is (0,3,2), (0,2,1).
const std::vector<Triangle> kPyramidTriangles = {{0, 3, 2}, {0, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
const std::vector<Eigen::Vector3d> kPyramidPositions = {
    {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}};

const char* kPyramidObj = R"(# a square pyramid
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0   # trailing comment
v 0.5 0.5 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vt 0.5 0.5
vn 0 0 -1
o pyramid
g sides
usemtl stone
f 1/1/1 4/4/1 3/3/1 2/2/1
s 1
f 1/1/1 2/2/1 5/5/1
f -4/-4/1 -3/-3/1 -1/-1/1
f 3/3/1 4/4/1 5/5/1
f 4/4/1 1/1/1 5/5/1
)";

void expectPyramid(const TriangleMesh& mesh) {
  ASSERT_EQ(mesh.positions.size(), kPyramidPositions.size());
  for (std::size_t i = 0; i < kPyramidPositions.size(); ++i) EXPECT_EQ(mesh.positions[i], kPyramidPositions[i]) << i;
  EXPECT_EQ(mesh.triangles, kPyramidTriangles);
  EXPECT_EQ(testing::genusOf(mesh), 0);
  EXPECT_GT(signedVolume(mesh), 0.0);
}

TEST(ReadObj, PolygonsNegativeIndicesAndAttributes) {
  const TriangleMesh mesh = readObj(kPyramidObj, "pyramid.obj");
  expectPyramid(mesh);
  ASSERT_TRUE(mesh.hasUvs());
  EXPECT_EQ(mesh.uvTriangles, kPyramidTriangles);  // vt numbering mirrors v here
  EXPECT_EQ(mesh.uvs[4], Eigen::Vector2d(0.5, 0.5));
  ASSERT_TRUE(mesh.hasNormals());
  EXPECT_EQ(mesh.normalTriangles[0], (Triangle{0, 0, 0}));
}

TEST(ReadObj, FaceFormsWithoutUvsDropThem) {
  // v, v//vn and v/vt mixed: not every face has a vt, so no UVs are kept.
  const char* text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\n"
                     "f 1//1 2//1 3//1\nf 2/1 4/1 3/1\n";
  const TriangleMesh mesh = readObj(text, "forms.obj");
  EXPECT_EQ(mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {1, 3, 2}}));
  EXPECT_FALSE(mesh.hasUvs());
  EXPECT_FALSE(mesh.hasNormals());  // the second face has none
}

TEST(ReadObj, ErrorsNameFileAndLine) {
  auto messageOf = [](const char* text) {
    try {
      readObj(text, "bad.obj");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(messageOf("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"),
            "bad.obj:4: vertex index 9 out of range (3 defined so far)");
  EXPECT_EQ(messageOf("v 0 0 0\nv nan 0 0\n"), "bad.obj:2: vertex x is not finite ('nan')");
  EXPECT_EQ(messageOf("v 0 0 0\nv 1e999 0 0\n"), "bad.obj:2: vertex x is not finite ('1e999')");
  EXPECT_EQ(messageOf("v 0 0 0\nv 1 0 0\nf 1 2\n"), "bad.obj:3: face with 2 vertices (at least 3 needed)");
  EXPECT_EQ(messageOf("Dear diary,\ntoday I wrote a mesh reader.\n"),
            "bad.obj:1: 'Dear diary,' is not an OBJ statement (not an OBJ mesh?)");
}

TEST(ReadPly, AsciiWithUvsAndExtraProperties) {
  const std::string text =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 5\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty float s\nproperty float t\n"
      "element face 5\nproperty list uchar int vertex_indices\nelement edge 1\nproperty int vertex1\n"
      "property int vertex2\nend_header\n"
      "0 0 0 255 0 0\n1 0 0 255 1 0\n1 1 0 255 1 1\n0 1 0 255 0 1\n0.5 0.5 1 255 0.5 0.5\n"
      "4 0 3 2 1\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n0 1\n";
  const TriangleMesh mesh = readPly(text, "pyramid.ply");
  expectPyramid(mesh);
  ASSERT_TRUE(mesh.hasUvs());
  EXPECT_EQ(mesh.uvs[2], Eigen::Vector2d(1, 1));
}

// Binary little-endian pyramid: float x y z, uchar/int face lists.
std::string binaryPyramidPly() {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
      "property float z\nelement face 5\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&bytes](const auto value) {
    char raw[sizeof(value)];
    std::memcpy(raw, &value, sizeof(value));
    bytes.append(raw, sizeof(value));
  };
  for (const Eigen::Vector3d& p : kPyramidPositions)
    for (int i = 0; i < 3; ++i) put(static_cast<float>(p[i]));
  const std::vector<std::vector<int>> faces = {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  for (const auto& face : faces) {
    put(static_cast<std::uint8_t>(face.size()));
    for (int index : face) put(static_cast<std::int32_t>(index));
  }
  return bytes;
}

TEST(ReadPly, BinaryLittleEndian) { expectPyramid(readPly(binaryPyramidPly(), "pyramid.ply")); }

TEST(ReadPly, BinaryBigEndianDoubles) {
  // One triangle (0,0,0) (1,0,0) (0,1,0), doubles and a ushort/uint list.
  std::string bytes =
      "ply\r\nformat binary_big_endian 1.0\r\nelement vertex 3\r\nproperty double x\r\nproperty double y\r\n"
      "property double z\r\nelement face 1\r\nproperty list ushort uint vertex_index\r\nend_header\r\n";
  auto putBig = [&bytes](const auto value) {
    char raw[sizeof(value)];
    std::memcpy(raw, &value, sizeof(value));
    for (std::size_t i = sizeof(value); i-- > 0;) bytes.push_back(raw[i]);
  };
  for (double c : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0}) putBig(c);
  putBig(std::uint16_t{3});
  for (std::uint32_t i : {0u, 1u, 2u}) putBig(i);
  const TriangleMesh mesh = readPly(bytes, "be.ply");
  EXPECT_EQ(mesh.triangles, (std::vector<Triangle>{{0, 1, 2}}));
  EXPECT_EQ(mesh.positions[1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(mesh.positions[2], Eigen::Vector3d(0, 1, 0));
}

TEST(ReadPly, TruncatedBinaryNamesFileAndPlace) {
  const std::string bytes = binaryPyramidPly();
  const auto path = writeFile(testDir() / "cut.ply", bytes.substr(0, bytes.size() - 6));
  try {
    loadMesh(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": truncated binary PLY: data ends in face 4 of 5");
  }
}

TEST(ReadOff, CommentsCountsAndPolygons) {
  const char* text = "OFF # header\n# vertices, faces, edges\n5 5 8\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n"
                     "4 0 3 2 1\n3 0 1 4 0.8 0.2 0.2\n3 1 2 4\n3 2 3 4\n\n3 3 0 4\n";
  expectPyramid(readOff(text, "pyramid.off"));
  EXPECT_THROW(readOff("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "bad.off"), Error);
}

std::string base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t chunk = 0;
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    for (std::size_t k = 0; k < 3; ++k)
      chunk = (chunk << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kAlphabet[(chunk >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

// The pyramid as glTF: float positions, TEXCOORD_0, uint16 indices, with the
// mesh under a node translated by (10, 0, 0) in a child of a scaled root.
std::string pyramidGltf() {
  std::string buffer;
  auto put = [&buffer](const auto value) {
    char raw[sizeof(value)];
    std::memcpy(raw, &value, sizeof(value));
    buffer.append(raw, sizeof(value));
  };
  for (const Eigen::Vector3d& p : kPyramidPositions)
    for (int i = 0; i < 3; ++i) put(static_cast<float>(p[i]));
  for (const Eigen::Vector3d& p : kPyramidPositions) {  // uv = (x, y) in OBJ convention, stored with v flipped
    put(static_cast<float>(p.x()));
    put(static_cast<float>(1.0 - p.y()));
  }
  for (const Triangle& tri : kPyramidTriangles)
    for (int index : tri) put(static_cast<std::uint16_t>(index));
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"scale": [2, 2, 2], "children": [1]}, {"translation": [5, 0, 0], "mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2}]}],
  "buffers": [{"byteLength": )" +
         std::to_string(buffer.size()) + R"(, "uri": "data:application/octet-stream;base64,)" + base64(buffer) +
         R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 60}, {"buffer": 0, "byteOffset": 60, "byteLength": 40},
                  {"buffer": 0, "byteOffset": 100, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 5, "type": "VEC3", "min": [0,0,0], "max": [1,1,1]},
                {"bufferView": 1, "componentType": 5126, "count": 5, "type": "VEC2"},
                {"bufferView": 2, "componentType": 5123, "count": 18, "type": "SCALAR"}]})";
}

TEST(ReadGltf, EmbeddedBufferWithNodeTransforms) {
  const auto path = writeFile(testDir() / "pyramid.gltf", pyramidGltf());
  TriangleMesh mesh = loadMesh(path);
  EXPECT_EQ(mesh.triangles, kPyramidTriangles);
  ASSERT_EQ(mesh.vertexCount(), 5);
  // world = scale 2 ∘ translate (5,0,0): x' = 2 (x + 5)
  for (int v = 0; v < 5; ++v)
    EXPECT_EQ(mesh.positions[v], (2.0 * (kPyramidPositions[v] + Eigen::Vector3d(5, 0, 0))).eval()) << v;
  ASSERT_TRUE(mesh.hasUvs());
  for (int t = 0; t < mesh.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k)  // v flipped back: uv = (x, y) of the untransformed vertex
      EXPECT_EQ(mesh.uvs[mesh.uvTriangles[t][k]], kPyramidPositions[mesh.triangles[t][k]].head<2>()) << t;
}

TEST(LoadMesh, SameShapeFromEveryFormat) {
  const auto dir = testDir();
  std::vector<std::filesystem::path> files = {
      writeFile(dir / "p.obj", kPyramidObj),
      writeFile(dir / "p.ply", binaryPyramidPly()),
      writeFile(dir / "p.off", "OFF\n5 5 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n4 0 3 2 1\n3 0 1 4\n3 1 2 4\n"
                               "3 2 3 4\n3 3 0 4\n"),
      writeFile(dir / "renamed.mesh", "OFF\n5 5 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n4 0 3 2 1\n3 0 1 4\n"
                                      "3 1 2 4\n3 2 3 4\n3 3 0 4\n")};
  const std::vector<MeshFormat> formats = {MeshFormat::Obj, MeshFormat::Ply, MeshFormat::Off, MeshFormat::Off};
  for (std::size_t i = 0; i < files.size(); ++i) {
    LoadReport report;
    const TriangleMesh mesh = loadMesh(files[i], {}, &report);
    EXPECT_EQ(report.format, formats[i]) << files[i];
    expectPyramid(mesh);
  }
}

TEST(LoadMesh, ErrorsContainTheFileName) {
  const auto dir = testDir();
  auto expectError = [](const std::filesystem::path& path, const std::string& part, const LoadOptions& options = {}) {
    try {
      loadMesh(path, options);
      ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(path.string()), std::string::npos) << message;
      EXPECT_NE(message.find(part), std::string::npos) << message;
    }
  };
  expectError(writeFile(dir / "empty.obj", ""), "empty file");
  expectError(writeFile(dir / "vertices.obj", "v 0 0 0\nv 1 0 0\n"), "empty mesh");
  expectError(writeFile(dir / "nan.obj", "v 0 0 0\nv NaN 1 0\nv 0 1 0\nf 1 2 3\n"), ":2: vertex x is not finite");
  expectError(writeFile(dir / "notes.txt", "Shopping list: milk, eggs.\n"), "not a mesh file");
  expectError(writeFile(dir / "notes.obj", "Shopping list: milk, eggs.\n"), "not an OBJ statement");
  expectError(dir / "missing.obj", "no such file");
  // Three triangles on edge 0-1 (a "book" of three pages):
  //        2   3   4
  //         \  |  /
  //          0---1
  LoadOptions strict;
  strict.requireManifold = true;
  expectError(writeFile(dir / "book.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0 -1 0\nf 1 2 3\nf 2 1 4\nf 1 2 5\n"),
              "non-manifold edge", strict);
  expectError(writeFile(dir / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n"),
              "lacks x, y or z");
  expectError(writeFile(dir / "broken.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [{"), "not a valid glTF");
}

}  // namespace
}  // namespace btf::engine
