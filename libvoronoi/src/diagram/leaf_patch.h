// A leaf's sheets estimated from what its faces hold (internal to libvoronoi's diagram/). Where
// neither a leaf's corner labels nor its in-cell complex polygonize it but a neighbour across a
// face uses its complex, and that neighbour's sheets differ there from what corner labels put on
// the face, the neighbour could only fall back to its corner labels too, and its neighbours
// after it: one refused complex dropped hundreds (docs/polygonize.md, "Patches"). A patch takes
// on each face what the leaf across it puts there (its complex's sheets, else the corner
// labels'), joins each kept pair's traces into loops, closes those that end on Voronoi edges
// through the leaf (one segment between the two ends of a triple, else all ends to one Voronoi
// vertex) and fans them. Every point inside the leaf is an estimate; every point on its faces is
// the neighbour's, so the sheets stay watertight and the neighbours keep their complexes.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "diagram/cell_analysis.h"

namespace voronoi::diagram {

/// A boundary edge of a kept sheet (sites a < b) that lies on one face of a leaf.
struct TraceEdge {
  CellPoint p, q;
  SiteId a = kNoSite, b = kNoSite;
};

/// Appends the boundary edges of the sheets `triangles` (over `points`) that lie on the face
/// whose corner keys are `face`: an edge of one triangle of its pair only, both ends on the face.
void face_traces(std::span<const CellPoint> points, std::span<const LocalTriangle> triangles,
                 const std::array<CornerKey, 3>& face, std::vector<TraceEdge>& out);

struct LeafPatch {
  struct Segment {
    std::uint32_t a = 0, b = 0;
    std::array<SiteId, 3> sites{};
  };
  struct Vertex {
    std::uint32_t v = 0;
    std::array<SiteId, 4> sites{};
  };
  std::vector<CellPoint> points;
  std::vector<LocalTriangle> triangles;  // oriented from site a to site b (a < b)
  std::vector<Segment> segments;         // with a kept pair
  std::vector<Vertex> vertices;
};

/// The patch of the leaf with corners `corners` (any order; their labels are representatives in
/// `labels`, the same order) from the traces on its four faces. False, with `out` unspecified,
/// when a pair's traces branch or their ends do not pair up as the rules above join them.
bool build_patch(const Solver& solver, const PairFilter& filter,
                 const std::array<const Corner*, 4>& corners, const std::array<SiteId, 4>& labels,
                 std::span<const TraceEdge> traces, LeafPatch& out);

}  // namespace voronoi::diagram
