// Stanford PLY: reader (ascii, binary little and big endian) and binary writer.
//
// Reader scope: element "vertex" with x y z, optional u v (also s t,
// texture_u texture_v, texture_s texture_t) and nx ny nz; element "face" with a
// list vertex_indices (or vertex_index), optional per-corner list "texcoord"
// (u0 v0 u1 v1 ...). Every other element and property is read and discarded,
// so files with colours, edges or custom data load. Polygons become fans.
#include "engine/mesh/mesh_io.h"
#include "engine/mesh/text_scanner.h"
#include "engine/util/atomic_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>

namespace btf::engine {
namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<PlyType> parsePlyType(std::string_view name) {
  static constexpr std::pair<std::string_view, PlyType> kNames[] = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& [key, type] : kNames)
    if (key == name) return type;
  return std::nullopt;
}

std::size_t plyTypeSize(PlyType type) {
  switch (type) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

enum class Role { Ignore, X, Y, Z, U, V, NX, NY, NZ, FaceIndices, FaceTexcoords };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;
  bool isList = false;
  PlyType countType = PlyType::UInt8;
  Role role = Role::Ignore;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyEncoding { Ascii, BinaryLittle, BinaryBig };

Role roleOf(const std::string& element, const PlyProperty& p) {
  if (element == "vertex" && !p.isList) {
    static const std::map<std::string, Role, std::less<>> kVertex = {
        {"x", Role::X},          {"y", Role::Y},          {"z", Role::Z},
        {"u", Role::U},          {"v", Role::V},          {"s", Role::U},
        {"t", Role::V},          {"texture_u", Role::U},  {"texture_v", Role::V},
        {"texture_s", Role::U},  {"texture_t", Role::V},  {"nx", Role::NX},
        {"ny", Role::NY},        {"nz", Role::NZ}};
    const auto it = kVertex.find(p.name);
    return it == kVertex.end() ? Role::Ignore : it->second;
  }
  if (element == "face" && p.isList) {
    if (p.name == "vertex_indices" || p.name == "vertex_index") return Role::FaceIndices;
    if (p.name == "texcoord") return Role::FaceTexcoords;
  }
  return Role::Ignore;
}

// The body of the file as a stream of numbers, in either encoding.
class PlyBody {
public:
  PlyBody(PlyEncoding encoding, detail::TextScanner& scan, std::string_view bytes, std::size_t start)
      : encoding_(encoding), scan_(scan), bytes_(bytes), pos_(start) {}

  void setPlace(const PlyElement* element, long long row) {
    element_ = element;
    row_ = row;
  }

  double read(PlyType type) {
    if (encoding_ == PlyEncoding::Ascii) return readAscii(type);
    const std::size_t size = plyTypeSize(type);
    if (pos_ + size > bytes_.size())
      fail("{}: truncated binary PLY: data ends in {} {} of {}", scan_.name(), element_->name, row_,
           element_->count);
    std::array<unsigned char, 8> raw{};
    std::memcpy(raw.data(), bytes_.data() + pos_, size);
    pos_ += size;
    if ((encoding_ == PlyEncoding::BinaryBig) == (std::endian::native == std::endian::little))
      std::reverse(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(size));
    switch (type) {
      case PlyType::Int8: return static_cast<std::int8_t>(raw[0]);
      case PlyType::UInt8: return raw[0];
      case PlyType::Int16: return bitsAs<std::int16_t>(raw);
      case PlyType::UInt16: return bitsAs<std::uint16_t>(raw);
      case PlyType::Int32: return bitsAs<std::int32_t>(raw);
      case PlyType::UInt32: return bitsAs<std::uint32_t>(raw);
      case PlyType::Float32: return bitsAs<float>(raw);
      case PlyType::Float64: return bitsAs<double>(raw);
    }
    return 0.0;
  }

  // "file:12: " for ascii, "file: face 7: " for binary.
  template <typename... Args>
  [[noreturn]] void error(fmt::format_string<Args...> format, Args&&... args) const {
    const std::string message = fmt::format(format, std::forward<Args>(args)...);
    if (encoding_ == PlyEncoding::Ascii) scan_.error("{} {}: {}", element_->name, row_, message);
    fail("{}: {} {}: {}", scan_.name(), element_->name, row_, message);
  }


private:
  template <typename T>
  static double bitsAs(const std::array<unsigned char, 8>& raw) {
    T value;
    std::memcpy(&value, raw.data(), sizeof(T));
    return static_cast<double>(value);
  }

  double readAscii(PlyType type) {
    std::string_view tok = scan_.token();
    while (tok.empty()) {
      if (!scan_.nextLine(0))
        fail("{}: ascii PLY ends early: data ends in {} {} of {}", scan_.name(), element_->name, row_,
             element_->count);
      tok = scan_.token();
    }
    if (type == PlyType::Float32 || type == PlyType::Float64) return scan_.parseDouble(tok, "value");
    return static_cast<double>(scan_.parseInteger(tok, "integer value"));
  }

  PlyEncoding encoding_;
  detail::TextScanner& scan_;
  std::string_view bytes_;
  std::size_t pos_;
  const PlyElement* element_ = nullptr;
  long long row_ = 0;
};

}  // namespace

TriangleMesh readPly(const std::string& bytes, const std::string& name) {
  detail::TextScanner scan(bytes, name);
  if (!scan.nextLine(0) || scan.token() != "ply" || !scan.atLineEnd()) fail("{}: not a PLY file (no 'ply' magic line)", name);

  std::vector<PlyElement> elements;
  PlyEncoding encoding = PlyEncoding::Ascii;
  bool haveFormat = false, haveEnd = false;
  while (!haveEnd && scan.nextLine(0)) {
    const std::string_view keyword = scan.token();
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      const std::string_view kind = scan.token();
      if (kind == "ascii") encoding = PlyEncoding::Ascii;
      else if (kind == "binary_little_endian") encoding = PlyEncoding::BinaryLittle;
      else if (kind == "binary_big_endian") encoding = PlyEncoding::BinaryBig;
      else scan.error("unknown PLY format '{}'", kind);
      haveFormat = true;
    } else if (keyword == "element") {
      PlyElement element;
      element.name = std::string(scan.token());
      element.count = scan.integer("element count");
      if (element.name.empty() || element.count < 0) scan.error("malformed element line");
      elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (elements.empty()) scan.error("property before any element");
      PlyProperty property;
      std::string_view typeName = scan.token();
      if (typeName == "list") {
        property.isList = true;
        const auto countType = parsePlyType(scan.token());
        if (!countType || *countType == PlyType::Float32 || *countType == PlyType::Float64)
          scan.error("list count type must be an integer type");
        property.countType = *countType;
        typeName = scan.token();
      }
      const auto type = parsePlyType(typeName);
      if (!type) scan.error("unknown PLY property type '{}'", typeName);
      property.type = *type;
      property.name = std::string(scan.token());
      if (property.name.empty()) scan.error("property without a name");
      property.role = roleOf(elements.back().name, property);
      elements.back().properties.push_back(std::move(property));
    } else if (keyword == "end_header") {
      haveEnd = true;
    } else {
      scan.error("unknown PLY header line '{}'", scan.line());
    }
  }
  if (!haveEnd) fail("{}: PLY header has no end_header", name);
  if (!haveFormat) fail("{}: PLY header has no format line", name);

  TriangleMesh mesh;
  std::vector<Eigen::Vector2d> vertexUvs;
  std::vector<Eigen::Vector3d> vertexNormals;
  std::vector<Eigen::Vector2d> wedgeUvs;  // from face texcoord lists
  bool haveVertexUv = false, haveVertexNormal = false, haveWedgeUv = false, allWedgeUv = true;
  long long vertexCount = -1;
  PlyBody body(encoding, scan, bytes, scan.offset());
  std::vector<int> polygon;
  std::vector<double> texcoords;

  for (const PlyElement& element : elements) {
    const bool isVertex = element.name == "vertex";
    if (isVertex) {
      const auto has = [&](Role r) {
        return std::any_of(element.properties.begin(), element.properties.end(),
                           [r](const PlyProperty& p) { return p.role == r; });
      };
      if (!has(Role::X) || !has(Role::Y) || !has(Role::Z)) fail("{}: PLY vertex element lacks x, y or z", name);
      haveVertexUv = has(Role::U) && has(Role::V);
      haveVertexNormal = has(Role::NX) && has(Role::NY) && has(Role::NZ);
      vertexCount = element.count;
      // Bounded reserve: a corrupt count must not allocate gigabytes before the data runs out.
      mesh.positions.reserve(static_cast<std::size_t>(std::min<long long>(element.count, bytes.size() / 3 + 1)));
    }
    for (long long row = 0; row < element.count; ++row) {
      body.setPlace(&element, row);
      Eigen::Vector3d p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
      Eigen::Vector2d uv = Eigen::Vector2d::Zero();
      polygon.clear();
      texcoords.clear();
      bool rowHasTexcoords = false;
      for (const PlyProperty& property : element.properties) {
        if (property.isList) {
          const double countValue = body.read(property.countType);
          if (countValue < 0 || countValue > 1e6) body.error("list '{}' has invalid length {}", property.name, countValue);
          const int count = static_cast<int>(countValue);
          for (int i = 0; i < count; ++i) {
            const double value = body.read(property.type);
            if (property.role == Role::FaceIndices) {
              if (value < 0 || (vertexCount >= 0 && value >= static_cast<double>(vertexCount)))
                body.error("vertex index {} out of range ({} vertices)", value, std::max(vertexCount, 0LL));
              polygon.push_back(static_cast<int>(value));
            } else if (property.role == Role::FaceTexcoords) {
              texcoords.push_back(value);
            }
          }
          if (property.role == Role::FaceTexcoords) rowHasTexcoords = true;
          continue;
        }
        const double value = body.read(property.type);
        switch (property.role) {
          case Role::X: p.x() = value; break;
          case Role::Y: p.y() = value; break;
          case Role::Z: p.z() = value; break;
          case Role::U: uv.x() = value; break;
          case Role::V: uv.y() = value; break;
          case Role::NX: n.x() = value; break;
          case Role::NY: n.y() = value; break;
          case Role::NZ: n.z() = value; break;
          default: break;
        }
      }
      if (isVertex) {
        if (!p.allFinite()) body.error("non-finite coordinate ({}, {}, {})", p.x(), p.y(), p.z());
        mesh.positions.push_back(p);
        if (haveVertexUv) vertexUvs.push_back(uv);
        if (haveVertexNormal) vertexNormals.push_back(n);
      } else if (element.name == "face") {
        if (polygon.size() < 3) body.error("face with {} vertices (at least 3 needed)", polygon.size());
        const bool wedge = rowHasTexcoords && texcoords.size() == 2 * polygon.size();
        allWedgeUv = allWedgeUv && wedge;
        haveWedgeUv = haveWedgeUv || wedge;
        const int wedgeBase = static_cast<int>(wedgeUvs.size());
        if (wedge)
          for (std::size_t i = 0; i < polygon.size(); ++i) wedgeUvs.emplace_back(texcoords[2 * i], texcoords[2 * i + 1]);
        for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
          mesh.triangles.push_back({polygon[0], polygon[i], polygon[i + 1]});
          if (wedge) mesh.uvTriangles.push_back({wedgeBase, wedgeBase + static_cast<int>(i), wedgeBase + static_cast<int>(i) + 1});
        }
      }
    }
  }
  if (vertexCount < 0) fail("{}: PLY file has no vertex element", name);

  if (haveWedgeUv && allWedgeUv) {
    mesh.uvs = std::move(wedgeUvs);
  } else if (haveVertexUv) {
    mesh.uvs = std::move(vertexUvs);
    mesh.uvTriangles = mesh.triangles;
  } else {
    mesh.uvTriangles.clear();
  }
  if (haveVertexNormal) {
    mesh.normals = std::move(vertexNormals);
    mesh.normalTriangles = mesh.triangles;
  }
  return mesh;
}

namespace {

// One output vertex per distinct (position, uv, normal) corner, so a PLY
// reader without wedge support still sees the seams.
struct CornerKey {
  int p, uv, n;
  auto operator<=>(const CornerKey&) const = default;
};

template <typename T>
void appendLittle(std::string& out, T value) {
  static_assert(std::endian::native == std::endian::little, "savePly assumes a little-endian host");
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  out.append(raw, sizeof(T));
}

}  // namespace

void savePly(const std::filesystem::path& path, const TriangleMesh& mesh) {
  checkMeshIndices(mesh, path.string());
  std::map<CornerKey, int> cornerIndex;
  std::vector<CornerKey> corners;
  std::vector<Triangle> faces(mesh.triangles.size());
  const bool splitNeeded = mesh.hasUvs() || mesh.hasNormals();
  if (splitNeeded) {
    for (int t = 0; t < mesh.triangleCount(); ++t)
      for (int k = 0; k < 3; ++k) {
        const CornerKey key{mesh.triangles[t][k], mesh.hasUvs() ? mesh.uvTriangles[t][k] : -1,
                            mesh.hasNormals() ? mesh.normalTriangles[t][k] : -1};
        const auto [it, inserted] = cornerIndex.try_emplace(key, static_cast<int>(corners.size()));
        if (inserted) corners.push_back(key);
        faces[t][k] = it->second;
      }
  } else {
    for (int v = 0; v < mesh.vertexCount(); ++v) corners.push_back({v, -1, -1});
    faces = mesh.triangles;
  }

  std::string out = fmt::format("ply\nformat binary_little_endian 1.0\ncomment btftile mesh\nelement vertex {}\n"
                                "property double x\nproperty double y\nproperty double z\n",
                                corners.size());
  if (mesh.hasNormals()) out += "property double nx\nproperty double ny\nproperty double nz\n";
  if (mesh.hasUvs()) out += "property double u\nproperty double v\n";
  out += fmt::format("element face {}\nproperty list uchar int vertex_indices\nend_header\n", faces.size());
  for (const CornerKey& c : corners) {
    for (int i = 0; i < 3; ++i) appendLittle(out, mesh.positions[c.p][i]);
    if (mesh.hasNormals())
      for (int i = 0; i < 3; ++i) appendLittle(out, mesh.normals[c.n][i]);
    if (mesh.hasUvs())
      for (int i = 0; i < 2; ++i) appendLittle(out, mesh.uvs[c.uv][i]);
  }
  for (const Triangle& f : faces) {
    appendLittle(out, std::uint8_t{3});
    for (int index : f) appendLittle(out, std::int32_t{index});
  }
  writeFileAtomically(path, out);
}

}  // namespace btf::engine
