// A dressed mesh flattened for rendering, and the point lookup both renderers
// share (render_surface.h).
#include "engine/render/render_surface.h"

#include "engine/param/untangle.h"
#include "engine/synth/seam_metrics.h"
#include "engine/tiling/polycube_cells.h"
#include "engine/util/error.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

constexpr int kMaxTilesPerCell = 64;
constexpr std::int64_t kMaxTableEntries = std::int64_t{1} << 26;

// Quarter turns k of x̂ = (cos k·90°, sin k·90°) for the 2×2 integer matrix
// M = Rz(−rotation) · [cu; cv] (rows = tile axes in chart coordinates).
int frameTurns(const RenderCell& c, int cell, const std::string& what) {
  static constexpr std::array<std::array<int, 2>, 4> kCosSin{{{1, 0}, {0, 1}, {-1, 0}, {0, -1}}};
  const auto [cr, sr] = kCosSin[idx(wrapQuarterTurns(-c.rotation))];
  const int m00 = cr * c.cu[0] - sr * c.cv[0], m01 = cr * c.cu[1] - sr * c.cv[1];
  const int m10 = sr * c.cu[0] + cr * c.cv[0], m11 = sr * c.cu[1] + cr * c.cv[1];
  if (m10 != -m01 || m11 != m00)
    fail("{}: cell {} has a frame mirrored against its chart (cu ({}, {}), cv ({}, {}))", what, cell, c.cu[0], c.cu[1],
         c.cv[0], c.cv[1]);
  for (int k = 0; k < 4; ++k)
    if (kCosSin[idx(k)][0] == m00 && kCosSin[idx(k)][1] == m01) return k;
  fail("{}: cell {} has a frame that is not a quarter turn of its chart's", what, cell);
}

RenderCell renderCell(const Dressing& d, int c, const std::string& what) {
  RenderCell out{};
  const LatticeCell& cell = d.cells[idx(c)];
  if (d.param == DressParam::Uv) {
    out.origin[0] = cell.origin.x();
    out.origin[1] = cell.origin.y();
    out.cu[0] = 1;
    out.cv[1] = 1;
  } else {
    const auto [ua, va] = inPlaneAxes(latticeCellLabel(cell));
    out.origin[0] = cell.origin[ua];
    out.origin[1] = cell.origin[va];
    out.cu[0] = cell.u[ua];
    out.cu[1] = cell.u[va];
    out.cv[0] = cell.v[ua];
    out.cv[1] = cell.v[va];
  }
  out.tileId = d.cellTiles[idx(c)].tileId;
  out.rotation = wrapQuarterTurns(d.cellTiles[idx(c)].rotation);
  out.frameTurns = frameTurns(out, c, what);
  return out;
}

void addVertices(const Dressing& d, RenderSurface& s) {
  const TriangleMesh& mesh = d.mesh;
  std::map<std::pair<int, int>, std::uint32_t> vertexOf;  // (vertex, wedge) → render vertex
  s.indices.reserve(3 * mesh.triangles.size());
  for (int t = 0; t < mesh.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[idx(t)][idx(k)], w = mesh.uvTriangles[idx(t)][idx(k)];
      const auto [it, added] = vertexOf.emplace(std::pair{v, w}, static_cast<std::uint32_t>(s.vertices.size()));
      if (added) {
        RenderVertex rv{};
        for (int a = 0; a < 3; ++a) {
          rv.position[a] = static_cast<float>(mesh.positions[idx(v)][a]);
          rv.tangent[a] = static_cast<float>(d.frames.tangent[idx(w)][a]);
          rv.bitangent[a] = static_cast<float>(d.frames.bitangent[idx(w)][a]);
          rv.normal[a] = static_cast<float>(d.frames.normal[idx(w)][a]);
        }
        rv.uv[0] = static_cast<float>(mesh.uvs[idx(w)].x());
        rv.uv[1] = static_cast<float>(mesh.uvs[idx(w)].y());
        s.vertices.push_back(rv);
      }
      s.indices.push_back(it->second);
    }
}

// The cell at the triangle's centroid, else at a corner, else 0.
int fallbackCell(const Dressing& d, int t) {
  const Triangle& w = d.mesh.uvTriangles[idx(t)];
  const Eigen::Vector2d a = d.mesh.uvs[idx(w[0])], b = d.mesh.uvs[idx(w[1])], c = d.mesh.uvs[idx(w[2])];
  for (const Eigen::Vector2d& p : {Eigen::Vector2d((a + b + c) / 3), a, b, c}) {
    const int cell = d.cellAt(t, p);
    if (cell >= 0) return cell;
  }
  return 0;
}

void addTriangleTables(const Dressing& d, RenderSurface& s, const std::string& what) {
  const TriangleMesh& mesh = d.mesh;
  s.triangles.resize(mesh.triangles.size());
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    RenderTriangle& rt = s.triangles[idx(t)];
    rt.tableOffset = static_cast<std::int32_t>(s.cellTable.size());
    if (d.param == DressParam::Uv) {
      rt.width = rt.height = 1;
      s.cellTable.push_back(d.triangleCell[idx(t)]);
      continue;
    }
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d& p = mesh.uvs[idx(mesh.uvTriangles[idx(t)][idx(k)])];
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    rt.i0 = static_cast<std::int32_t>(std::floor(lo.x()));
    rt.j0 = static_cast<std::int32_t>(std::floor(lo.y()));
    rt.width = static_cast<std::int32_t>(std::floor(hi.x())) - rt.i0 + 1;
    rt.height = static_cast<std::int32_t>(std::floor(hi.y())) - rt.j0 + 1;
    if (static_cast<std::int64_t>(s.cellTable.size()) + std::int64_t{rt.width} * rt.height > kMaxTableEntries)
      fail("{}: triangles span too many cells for the render lookup (more than {} table entries)", what,
           kMaxTableEntries);
    const int fallback = fallbackCell(d, t);
    for (int j = 0; j < rt.height; ++j)
      for (int i = 0; i < rt.width; ++i) {
        const int cell = d.cellAt(t, Eigen::Vector2d(rt.i0 + i + 0.5, rt.j0 + j + 0.5));
        s.cellTable.push_back(cell >= 0 ? cell : fallback);
      }
  }
}

float lerp3(const float* a, const float* b, const float* c, int k, float w0, float w1, float w2) {
  return w0 * a[k] + w1 * b[k] + w2 * c[k];
}

}  // namespace

RenderSurface buildRenderSurface(const Dressing& dressing, int tilesPerCell, const std::string& what) {
  if (tilesPerCell < 1 || tilesPerCell > kMaxTilesPerCell)
    fail("{}: {} tiles per cell, expected 1..{}", what, tilesPerCell, kMaxTilesPerCell);
  checkDressing(dressing, what);
  RenderSurface s;
  s.tilesPerCell = tilesPerCell;
  addVertices(dressing, s);
  s.cells.reserve(dressing.cells.size());
  for (int c = 0; c < dressing.cellCount(); ++c) s.cells.push_back(renderCell(dressing, c, what));
  addTriangleTables(dressing, s, what);
  return s;
}

int RenderSurface::cellAt(int t, float u, float v) const {
  const RenderTriangle& rt = triangles[idx(t)];
  const int i = std::clamp(static_cast<int>(std::floor(u)) - rt.i0, 0, rt.width - 1);
  const int j = std::clamp(static_cast<int>(std::floor(v)) - rt.j0, 0, rt.height - 1);
  return cellTable[idx(rt.tableOffset + j * rt.width + i)];
}

SurfacePoint RenderSurface::locate(int t, double b1, double b2, int tileSize) const {
  const RenderVertex& a = vertices[indices[3 * idx(t)]];
  const RenderVertex& b = vertices[indices[3 * idx(t) + 1]];
  const RenderVertex& c = vertices[indices[3 * idx(t) + 2]];
  const float w1 = static_cast<float>(b1), w2 = static_cast<float>(b2), w0 = 1.0f - w1 - w2;
  SurfacePoint p;
  const float u = lerp3(a.uv, b.uv, c.uv, 0, w0, w1, w2), v = lerp3(a.uv, b.uv, c.uv, 1, w0, w1, w2);
  Eigen::Vector3f tangent, bitangent, normal, position;
  for (int k = 0; k < 3; ++k) {
    position[k] = lerp3(a.position, b.position, c.position, k, w0, w1, w2);
    tangent[k] = lerp3(a.tangent, b.tangent, c.tangent, k, w0, w1, w2);
    bitangent[k] = lerp3(a.bitangent, b.bitangent, c.bitangent, k, w0, w1, w2);
    normal[k] = lerp3(a.normal, b.normal, c.normal, k, w0, w1, w2);
  }
  p.position = position.cast<double>();
  p.cell = cellAt(t, u, v);
  const RenderCell& cell = cells[idx(p.cell)];
  p.tileId = cell.tileId;
  // Cell coordinates and texel.
  const float du = u - static_cast<float>(cell.origin[0]), dv = v - static_cast<float>(cell.origin[1]);
  const float s = du * static_cast<float>(cell.cu[0]) + dv * static_cast<float>(cell.cu[1]);
  const float tt = du * static_cast<float>(cell.cv[0]) + dv * static_cast<float>(cell.cv[1]);
  const float n = static_cast<float>(tilesPerCell), w = static_cast<float>(tileSize);
  auto texel = [&](float x) {
    const float f = n * x - std::floor(n * x);
    return std::clamp(static_cast<int>(std::floor(f * w)), 0, tileSize - 1);
  };
  const auto [tx, ty] = tileTexelOfCellTexel(tileSize, cell.rotation, texel(s), texel(tt));
  p.texelX = tx;
  p.texelY = ty;
  // Tile frame.
  normal.normalize();
  tangent = (tangent - normal * normal.dot(tangent));
  if (tangent.squaredNorm() < 1e-20f) tangent = bitangent.cross(normal);
  tangent.normalize();
  bitangent = normal.cross(tangent);
  static constexpr std::array<std::array<float, 2>, 4> kCosSin{{{1, 0}, {0, 1}, {-1, 0}, {0, -1}}};
  const auto [cs, sn] = kCosSin[idx(cell.frameTurns)];
  const Eigen::Vector3f x = cs * tangent + sn * bitangent, y = -sn * tangent + cs * bitangent;
  p.worldToTile.row(0) = x.cast<double>().transpose();
  p.worldToTile.row(1) = y.cast<double>().transpose();
  p.worldToTile.row(2) = normal.cast<double>().transpose();
  return p;
}

}  // namespace btf::engine
