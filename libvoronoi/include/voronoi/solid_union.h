// The union of a scene's overlapping solids, for jobs that read "several objects are one union"
// (offsets, shells): where two closed solids overlap, the parts of their surfaces inside the
// other are no part of the union's boundary, yet every distance to the input's triangles sees
// them (an inward offset would wrap those inner walls too). docs/offset.md, "Overlapping solids".
#pragma once

#include <cstdint>

#include "voronoi/scene.h"
#include "voronoi/status.h"

namespace voronoi {

struct SolidUnionResult {
  Error error;  ///< kOk unless a union that was due failed
  /// The unions, then the objects' other shells as they were; empty when nothing merged.
  Scene scene;
  /// Shells replaced by the boundary of their union (0: none overlapped, `scene` is empty).
  std::uint32_t merged_objects = 0;
  std::uint32_t groups = 0;  ///< unions made (each of 2 or more shells)
};

/// Shells (an object's vertex-connected triangles) that are closed solids (closed, manifold,
/// outward oriented, bounding a volume, not self-intersecting) and overlap another such shell,
/// of any object (their surfaces cross, or one lies inside the other), are replaced, group by
/// group, by the boundary of their union (CGAL corefinement with exact constructions; new
/// vertices rounded to doubles). Every other shell stays in its object, in file order, after
/// the unions. A union is named after its members' objects ("a+b"); its triangles' sources are
/// the first member's file with face -1. On failure (CGAL refuses a union) error names the two
/// objects. A void (an inward-facing shell) is no solid and stays; a group with a shell that is
/// no solid (a void, an open surface) near one of its members stays as given, since that shell
/// may separate them (a ball inside a hollow part's void).
/// Cost: O(n log n) for the overlap tests, plus the corefinement of the overlapping groups.
SolidUnionResult solid_union(const Scene& scene);

}  // namespace voronoi
