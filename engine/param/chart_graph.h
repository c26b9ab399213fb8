#pragma once
// Charts of a polycube labeling and the rules a labeling must satisfy before
// the polycube map can be solved (Livesu et al. 2013, "PolyCut", §3;
// Gregson et al. 2011, "All-hex mesh generation via volumetric polycube
// deformation", §4).
//
// A chart is a connected set of equally labelled triangles (connected through
// edges). The rules checked by validateLabeling, each one a way the later
// linear solve degenerates or folds:
// - opposite labels (±X, ±Y or ±Z) never touch at an edge: the polycube would
//   need a zero-thickness fold there;
// - nor at a vertex shared without an edge, for the same reason;
// - a chart away from the mesh boundary has at least 4 edge-neighbour charts
//   and those cover both in-plane axes (a ±X chart borders ±Y and ±Z
//   charts): its boundary must be a rectilinear polygon, and a chart with two
//   neighbours maps to zero area;
// - two different charts with the same label never share a vertex: they would
//   have to lie in one plane while separated by other charts around that
//   vertex, which pinches the polycube.
#include "engine/mesh/topology.h"
#include "engine/mesh/triangle_mesh.h"
#include "engine/param/axis_label.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace btf::engine {

struct ChartInfo {
  AxisLabel label = AxisLabel::PosX;
  int triangleCount = 0;
  double area = 0.0;            // file units squared
  bool touchesBoundary = false;  // has a mesh boundary edge (triangleCount == 1)
  int firstTriangle = -1;        // lowest triangle index in the chart
  // Charts sharing at least one edge, increasing ids, with the shared length
  // (file units) at the same index.
  std::vector<int> edgeNeighbours;
  std::vector<double> sharedLength;
  // Charts sharing a vertex but no edge, increasing ids.
  std::vector<int> vertexNeighbours;
  // Bit a (0 = X, 1 = Y, 2 = Z) set when some edge neighbour has that axis.
  std::uint8_t neighbourAxes = 0;
};

struct ChartGraph {
  std::vector<int> chartOfTriangle;  // one per triangle
  std::vector<ChartInfo> charts;     // numbered by lowest triangle index
  int chartCount() const { return static_cast<int>(charts.size()); }
};

// Precondition: labels.size() == mesh.triangleCount(), topology built from mesh.
// Deterministic: chart ids follow the triangle order.
ChartGraph buildChartGraph(const TriangleMesh& mesh, const MeshTopology& topology, std::span<const AxisLabel> labels);

enum class ViolationKind : std::uint8_t {
  OppositeAtEdge,      // `edge` has two triangles with opposite labels
  OppositeAtVertex,    // `vertex` has opposite labels around it, on no shared edge
  TooFewNeighbours,    // `chartA` (not on the boundary) has < 4 edge neighbours
  MissingInPlaneAxis,  // `chartA` (not on the boundary) lacks a neighbour of an in-plane axis
  SameLabelAtVertex,   // `chartA` != `chartB` share `vertex` and a label
};

const char* violationKindName(ViolationKind kind);

struct LabelingViolation {
  ViolationKind kind = ViolationKind::OppositeAtEdge;
  int chartA = -1, chartB = -1;
  int edge = -1;    // topology edge id, OppositeAtEdge only
  int vertex = -1;  // OppositeAtVertex / SameLabelAtVertex (also an end of `edge`)
  int neighbourCount = 0;  // TooFewNeighbours / MissingInPlaneAxis
};

struct LabelingReport {
  std::vector<LabelingViolation> violations;
  int chartCount = 0;

  bool valid() const { return violations.empty(); }
  int count(ViolationKind kind) const;
  // "valid (12 charts)" or one line per violated rule with the count and up
  // to maxPerKind examples naming charts, labels, edges and vertices.
  std::string summary(const ChartGraph& graph, std::size_t maxPerKind = 5) const;
};

// Every rule violation of `labels` (see the file comment), deterministic order:
// edges, vertices, then charts, each by increasing id.
LabelingReport validateLabeling(const TriangleMesh& mesh, const MeshTopology& topology,
                                std::span<const AxisLabel> labels, const ChartGraph& graph);
LabelingReport validateLabeling(const TriangleMesh& mesh, const MeshTopology& topology,
                                std::span<const AxisLabel> labels);

}  // namespace btf::engine
