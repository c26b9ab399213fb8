// glTF 2.0 (.gltf, .glb) reader on top of tinygltf.
//
// Reads every triangle primitive (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN)
// reachable from the default scene (scene 0 if none is marked; every mesh
// once if the file has no scenes), applying the node transforms (matrix or
// T·R·S). Attributes: POSITION, NORMAL (transformed by the inverse transpose
// and renormalised), TEXCOORD_0 (v flipped into the OBJ convention). A mirroring
// node (negative determinant) gets its winding reversed, as the spec asks.
// Images are never decoded: a mesh load must not fail on a missing texture.
#include "engine/mesh/mesh_io.h"
#include "engine/util/error.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cstring>
#include <functional>

namespace btf::engine {
namespace {

bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

Eigen::Matrix4d nodeTransform(const tinygltf::Node& node) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (node.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[static_cast<std::size_t>(4 * c + r)];  // column-major
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (node.translation.size() == 3) t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4)
    t.rotate(Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]).normalized());
  if (node.scale.size() == 3) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  return t.matrix();
}

class GltfMeshBuilder {
public:
  GltfMeshBuilder(const tinygltf::Model& model, std::string name) : model_(model), name_(std::move(name)) {}

  void addMesh(int meshIndex, const Eigen::Matrix4d& transform) {
    if (meshIndex < 0 || meshIndex >= static_cast<int>(model_.meshes.size()))
      fail("{}: node references mesh {} of {}", name_, meshIndex, model_.meshes.size());
    const tinygltf::Mesh& mesh = model_.meshes[static_cast<std::size_t>(meshIndex)];
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) addPrimitive(mesh, p, transform);
  }

  void addNode(int nodeIndex, const Eigen::Matrix4d& parent, int depth) {
    if (nodeIndex < 0 || nodeIndex >= static_cast<int>(model_.nodes.size()))
      fail("{}: reference to node {} of {}", name_, nodeIndex, model_.nodes.size());
    // The node hierarchy must be a forest; a cycle would recurse forever.
    if (depth > static_cast<int>(model_.nodes.size())) fail("{}: the node hierarchy has a cycle", name_);
    const tinygltf::Node& node = model_.nodes[static_cast<std::size_t>(nodeIndex)];
    const Eigen::Matrix4d transform = parent * nodeTransform(node);
    if (node.mesh >= 0) addMesh(node.mesh, transform);
    for (int child : node.children) addNode(child, transform, depth + 1);
  }

  TriangleMesh finish() {
    if (!allUvs_ || out_.uvs.empty()) {
      out_.uvs.clear();
      out_.uvTriangles.clear();
    }
    if (!allNormals_ || out_.normals.empty()) {
      out_.normals.clear();
      out_.normalTriangles.clear();
    }
    return std::move(out_);
  }

private:
  // count × components doubles; normalized integer types are mapped to [0,1] / [-1,1].
  std::vector<double> readAccessor(int index, int components, const char* what) const {
    if (index < 0 || index >= static_cast<int>(model_.accessors.size()))
      fail("{}: {} accessor {} does not exist", name_, what, index);
    const tinygltf::Accessor& acc = model_.accessors[static_cast<std::size_t>(index)];
    if (acc.sparse.isSparse) fail("{}: {} accessor {} is sparse (not supported)", name_, what, index);
    if (tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(acc.type)) != components)
      fail("{}: {} accessor {} has {} components, expected {}", name_, what, index,
           tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(acc.type)), components);
    std::vector<double> values(acc.count * static_cast<std::size_t>(components), 0.0);
    if (acc.bufferView < 0) return values;  // spec: all zeros
    const tinygltf::BufferView& view = model_.bufferViews.at(static_cast<std::size_t>(acc.bufferView));
    const tinygltf::Buffer& buffer = model_.buffers.at(static_cast<std::size_t>(view.buffer));
    const std::size_t componentSize =
        static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(acc.componentType)));
    const std::size_t elementSize = componentSize * static_cast<std::size_t>(components);
    const std::size_t stride = view.byteStride != 0 ? view.byteStride : elementSize;
    const std::size_t start = view.byteOffset + acc.byteOffset;
    if (acc.count > 0 && (start + stride * (acc.count - 1) + elementSize > view.byteOffset + view.byteLength ||
                          view.byteOffset + view.byteLength > buffer.data.size()))
      fail("{}: {} accessor {} reads past the end of its buffer (truncated file?)", name_, what, index);
    const unsigned char* base = buffer.data.data() + start;
    for (std::size_t i = 0; i < acc.count; ++i)
      for (int c = 0; c < components; ++c) {
        const unsigned char* src = base + i * stride + static_cast<std::size_t>(c) * componentSize;
        values[i * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] =
            component(src, acc.componentType, acc.normalized, what);
      }
    return values;
  }

  double component(const unsigned char* src, int type, bool normalized, const char* what) const {
    auto load = [src]<typename T>(T) {
      T v;
      std::memcpy(&v, src, sizeof(T));
      return v;
    };
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: return load(float{});
      case TINYGLTF_COMPONENT_TYPE_DOUBLE: return load(double{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? load(std::uint8_t{}) / 255.0 : load(std::uint8_t{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return normalized ? load(std::uint16_t{}) / 65535.0 : load(std::uint16_t{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load(std::uint32_t{});
      case TINYGLTF_COMPONENT_TYPE_BYTE: return normalized ? std::max(load(std::int8_t{}) / 127.0, -1.0) : load(std::int8_t{});
      case TINYGLTF_COMPONENT_TYPE_SHORT: return normalized ? std::max(load(std::int16_t{}) / 32767.0, -1.0) : load(std::int16_t{});
      case TINYGLTF_COMPONENT_TYPE_INT: return load(std::int32_t{});
      default: fail("{}: {} has unknown component type {}", name_, what, type);
    }
  }

  void addPrimitive(const tinygltf::Mesh& mesh, std::size_t p, const Eigen::Matrix4d& transform) {
    const tinygltf::Primitive& prim = mesh.primitives[p];
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        prim.mode != TINYGLTF_MODE_TRIANGLE_FAN)
      return;  // points and lines carry no surface
    const auto position = prim.attributes.find("POSITION");
    if (position == prim.attributes.end())
      fail("{}: mesh '{}' primitive {} has no POSITION", name_, mesh.name, p);
    const std::vector<double> pos = readAccessor(position->second, 3, "POSITION");
    const std::size_t n = pos.size() / 3;

    std::vector<int> indices;
    if (prim.indices >= 0) {
      for (double v : readAccessor(prim.indices, 1, "indices")) {
        if (v < 0 || v >= static_cast<double>(n))
          fail("{}: mesh '{}' primitive {}: index {} out of range ({} vertices)", name_, mesh.name, p, v, n);
        indices.push_back(static_cast<int>(v));
      }
    } else {
      for (std::size_t i = 0; i < n; ++i) indices.push_back(static_cast<int>(i));
    }

    const Eigen::Matrix3d linear = transform.topLeftCorner<3, 3>();
    const Eigen::Vector3d translation = transform.topRightCorner<3, 1>();
    const Eigen::Matrix3d normalMatrix = linear.inverse().transpose();
    const bool mirrored = linear.determinant() < 0;
    const int base = out_.vertexCount();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d x(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
      if (!x.allFinite()) fail("{}: mesh '{}' primitive {}: vertex {} is not finite", name_, mesh.name, p, i);
      out_.positions.push_back(linear * x + translation);
    }
    const auto texcoord = prim.attributes.find("TEXCOORD_0");
    allUvs_ = allUvs_ && texcoord != prim.attributes.end();
    if (allUvs_) {
      const std::vector<double> uv = readAccessor(texcoord->second, 2, "TEXCOORD_0");
      if (uv.size() != 2 * n) fail("{}: TEXCOORD_0 and POSITION counts differ", name_);
      for (std::size_t i = 0; i < n; ++i) out_.uvs.emplace_back(uv[2 * i], 1.0 - uv[2 * i + 1]);
    }
    const auto normal = prim.attributes.find("NORMAL");
    allNormals_ = allNormals_ && normal != prim.attributes.end();
    if (allNormals_) {
      const std::vector<double> nrm = readAccessor(normal->second, 3, "NORMAL");
      if (nrm.size() != 3 * n) fail("{}: NORMAL and POSITION counts differ", name_);
      for (std::size_t i = 0; i < n; ++i)
        out_.normals.push_back((normalMatrix * Eigen::Vector3d(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2])).normalized());
    }

    auto emit = [&](int a, int b, int c) {
      if (mirrored) std::swap(b, c);
      const Triangle tri{base + a, base + b, base + c};
      out_.triangles.push_back(tri);
      // Per-vertex attributes of a primitive share the position numbering.
      if (allUvs_) out_.uvTriangles.push_back(tri);
      if (allNormals_) out_.normalTriangles.push_back(tri);
    };
    const std::size_t m = indices.size();
    if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
      if (m % 3 != 0) fail("{}: mesh '{}' primitive {}: {} indices is not a multiple of 3", name_, mesh.name, p, m);
      for (std::size_t i = 0; i + 2 < m; i += 3) emit(indices[i], indices[i + 1], indices[i + 2]);
    } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (std::size_t i = 0; i + 2 < m; ++i)
        if (i % 2 == 0) emit(indices[i], indices[i + 1], indices[i + 2]);
        else emit(indices[i + 1], indices[i], indices[i + 2]);
    } else {
      for (std::size_t i = 1; i + 1 < m; ++i) emit(indices[0], indices[i], indices[i + 1]);
    }
  }

  const tinygltf::Model& model_;
  std::string name_;
  TriangleMesh out_;
  bool allUvs_ = true, allNormals_ = true;
};

}  // namespace

TriangleMesh readGltf(const std::filesystem::path& path) {
  const std::string name = path.string();
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skipImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  // GLB by magic, not by extension: some tools write binary glTF as .gltf.
  bool binary = false;
  if (std::FILE* f = std::fopen(name.c_str(), "rb")) {
    char magic[4] = {};
    binary = std::fread(magic, 1, 4, f) == 4 && std::memcmp(magic, "glTF", 4) == 0;
    std::fclose(f);
  } else {
    fail("{}: cannot open file", name);
  }
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, name)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, name);
  if (!ok) fail("{}: not a valid glTF file: {}", name, err.empty() ? warn : err);

  GltfMeshBuilder builder(model, name);
  if (model.scenes.empty()) {
    for (std::size_t m = 0; m < model.meshes.size(); ++m) builder.addMesh(static_cast<int>(m), Eigen::Matrix4d::Identity());
  } else {
    const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (scene >= static_cast<int>(model.scenes.size())) fail("{}: default scene {} does not exist", name, scene);
    for (int node : model.scenes[static_cast<std::size_t>(scene)].nodes) builder.addNode(node, Eigen::Matrix4d::Identity(), 0);
  }
  return builder.finish();
}

}  // namespace btf::engine
