#pragma once
// A dressed mesh flattened for rendering (paper §4.2; DESIGN.md "Rendering"):
// the arrays a GPU raster pipeline uploads as they are, and the one function,
// locate(), that turns a surface point into what shading needs — cell, tile,
// tile texel and the tile frame. The CPU reference renderer calls locate() on
// Embree hits; the fragment shader does the same arithmetic on the same arrays
// (shaders/render_surface.glsl mirrors locate() line by line), so the two
// paths agree texel for texel.
//
// Vertices are wedges (one mesh vertex as seen from one chart, grid_frames.h):
// position, lattice (u, v) of the wedge's chart in cells, and the grid frame
// (tangent along +u, bitangent along +v, normal). Attributes are interpolated
// linearly over a triangle.
//
// Cell lookup. A point with chart coordinates (u, v) on triangle t lies in the
// chart square (i, j) = (⌊u⌋, ⌊v⌋); per triangle a small table over the
// bounding box of its corners' squares gives the cell id (i, j clamped into
// the box, so rounding at a corner never leaves it). A square of the box
// without a cell (outside the surface) holds the cell of the triangle's
// centroid. For a UV dressing every triangle has exactly one cell.
//
// Cell coordinates. Cell c has, in its chart's (u, v) plane, an origin o and
// unit axes cu, cv (±(1,0) or ±(0,1): the cell frame of cell_layout.h seen
// from the chart); the point's cell coordinates are s = (uv − o)·cu,
// t = (uv − o)·cv in [0, 1]. With n = tilesPerCell repeats per cell side the
// cell texel is (⌊frac(n·s)·w⌋, ⌊frac(n·t)·w⌋), clamped to 0..w−1, and the tile
// texel is tileTexelOfCellTexel(w, rotation, ...) (seam_metrics.h).
//
// Tile frame. The interpolated grid frame (re-orthonormalised: n normalised,
// t Gram–Schmidt against n, b = n × t) is the chart frame; the tile frame is
// it turned about n by frameTurns quarter turns counter-clockwise: the chart →
// cell turn composed with the tile's −rotation (tile_preview.h). A world
// direction d has tile coordinates (d·x̂, d·ŷ, d·n̂) with x̂ = cos·t + sin·b,
// ŷ = −sin·t + cos·b, (cos, sin) of frameTurns·90°.
#include "engine/tiling/dressing.h"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace btf::engine {

// std430-compatible layouts (shaders/render_surface.glsl).
struct RenderVertex {
  float position[3];
  float uv[2];  // chart lattice coordinates, cells
  float tangent[3];
  float bitangent[3];
  float normal[3];
};
static_assert(sizeof(RenderVertex) == 14 * sizeof(float));

struct RenderCell {
  std::int32_t origin[2];  // chart (u, v) of the cell's corner
  std::int32_t cu[2];      // the cell's u axis in chart (u, v), a unit axis vector
  std::int32_t cv[2];      // the cell's v axis
  std::int32_t tileId;     // canonical tile id
  std::int32_t rotation;   // tile rotation in the cell, quarter turns (wang_tiling.h)
  std::int32_t frameTurns; // chart frame → tile frame, quarter turns counter-clockwise, 0..3
  std::int32_t pad[3];
};
static_assert(sizeof(RenderCell) == 12 * sizeof(std::int32_t));

struct RenderTriangle {
  std::int32_t tableOffset;  // into cellTable
  std::int32_t i0, j0;       // first chart square of the box
  std::int32_t width, height;
  std::int32_t pad[3];
};
static_assert(sizeof(RenderTriangle) == 8 * sizeof(std::int32_t));

// What shading needs at one surface point.
struct SurfacePoint {
  int cell = -1;
  int tileId = 0;
  int texelX = 0, texelY = 0;   // tile texel, tile frame, 0..tileSize−1
  Eigen::Vector3d position;     // world (file units)
  Eigen::Matrix3d worldToTile;  // rows: tile x̂, ŷ, n̂ in world coordinates
  Eigen::Vector3d normal() const { return worldToTile.row(2).transpose(); }
};

struct RenderSurface {
  std::vector<RenderVertex> vertices;    // one per (vertex, wedge) pair in use
  std::vector<std::uint32_t> indices;    // 3 per triangle, mesh triangle order
  std::vector<RenderTriangle> triangles;  // per mesh triangle
  std::vector<std::int32_t> cellTable;
  std::vector<RenderCell> cells;          // per dressing cell
  int tilesPerCell = 1;

  int triangleCount() const { return static_cast<int>(triangles.size()); }
  // Cell of chart coordinates uv on triangle t (the table lookup of the header).
  int cellAt(int t, float u, float v) const;
  // The point of triangle t at barycentrics (1 − b1 − b2, b1, b2) (Embree's u, v),
  // for tiles of tileSize texels. Arithmetic in float, like the shader.
  SurfacePoint locate(int t, double b1, double b2, int tileSize) const;
};

// Builds the arrays. tilesPerCell ≥ 1 (≤ 64). Throws btf::Error naming `what`
// if the dressing is inconsistent (checkDressing) or a cell's frame is a
// reflection of its chart's.
RenderSurface buildRenderSurface(const Dressing& dressing, int tilesPerCell, const std::string& what);

}  // namespace btf::engine
