// Refining a triangle mesh to a largest edge length with every new vertex placed by the caller
// (for a shell: on the part, or projected onto the exact offset), for meshers that keep a
// boundary as given (TetGen -Y; docs/MESHING.md).
#pragma once

#include <cstdint>
#include <functional>

#include "medial/mesh.h"
#include "voronoi/geometry.h"

namespace medial {

/// Where a new vertex goes: given the midpoint of the edge being split, the point of the
/// surface to use (set `exact` false when it is only an estimate, e.g. the midpoint itself).
using PlaceVertex = std::function<voronoi::Vec3(const voronoi::Vec3& midpoint, bool& exact)>;

struct RefineStats {
  std::uint64_t splits = 0;   ///< edges split (new vertices)
  std::uint64_t inexact = 0;  ///< of those, placed where `place` said it could not be exact
  std::uint64_t flips = 0;    ///< Delaunay flips on coplanar diamonds
};

/// Splits every edge longer than `max_edge` (> 0), longest first in passes, at the point
/// `place` gives for its midpoint, until none is longer (at most 64 passes); then flips the
/// edges of coplanar diamonds (each far corner within 1e-9 of the edge's length of the other
/// triangle's plane) that are not locally Delaunay, which raises their smallest angle and moves
/// nothing: a flat face's long thin triangles become well shaped. Returns what it did.
RefineStats refine_edges(TriMesh& mesh, double max_edge, const PlaceVertex& place);

}  // namespace medial
