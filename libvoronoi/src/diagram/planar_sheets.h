// Planar sheets as few triangles (internal to libvoronoi's diagram/). The bisector of two face
// sites (of two flat facets) and of two vertex sites is a plane, so the grid's many triangles of
// such a sheet are one planar region; this pass retriangulates each such region from its
// boundary alone (a constrained Delaunay triangulation), drops the vertices inside it and the
// boundary vertices of straight runs, and keeps every remaining vertex where the grid solved it.
// docs/polygonize.md ("Planar sheets") has the rules and why the output stays watertight.
#pragma once

#include <cstdint>

#include "voronoi/polygonize.h"
#include "voronoi/sites.h"

namespace voronoi::diagram {

/// True when the bisector of sites a and b is a plane: two faces (or facets) or two vertices.
inline bool planar_bisector(const SiteSet& sites, SiteId a, SiteId b) {
  return sites.kind(a) == sites.kind(b) && sites.kind(a) != SiteKind::kEdge;
}

struct PlanarMergeStats {
  std::uint64_t sheets = 0;         ///< planar regions (pair, plane) retriangulated
  std::uint64_t refused = 0;        ///< regions kept as the grid gave them (see the .cpp)
  std::uint64_t triangles_in = 0;   ///< triangles of the merged regions before
  std::uint64_t triangles_out = 0;  ///< and after
  std::uint64_t points_removed = 0;
};

/// Merges the planar sheets of `s` in place. Only triangles that are not fallback and whose
/// three points are exact take part; every point is kept where anything else (a fallback or
/// curved-sheet triangle, a Voronoi vertex, an end of a Voronoi-edge chain, a corner of a
/// region's boundary) uses it, so neighbouring sheets and segments stay welded. Boundary runs
/// are simplified to within `tol` (absolute, a length) of their points. Deterministic: the
/// output depends only on `s`.
PlanarMergeStats merge_planar_sheets(VoronoiSurface& s, const SiteSet& sites, double tol);

/// Removes the points no triangle, segment or vertex uses, keeping the order of the others.
void drop_unused_points(VoronoiSurface& s);

}  // namespace voronoi::diagram
