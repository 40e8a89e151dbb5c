// Consistent orientation of closed solids whose faces are not all oriented alike, so that their
// signed distances take the exact pseudonormal path (docs/defects.md, "Orientation").
#pragma once

#include <cstdint>

#include "voronoi/scene.h"

namespace voronoi {

struct OrientResult {
  /// The input with the reoriented objects' triangles flipped as needed (every other triangle,
  /// vertex, object and source as given); empty when no triangle flipped.
  Scene scene;
  std::uint32_t reoriented_objects = 0;  ///< objects whose orientation was made consistent
  std::uint64_t flipped_triangles = 0;
  /// Closed, edge-manifold, inconsistently oriented objects that no orientation makes
  /// consistent (a one-sided surface immersed with self-intersections): kept as given, so their
  /// signs come from the winding number.
  std::uint32_t unorientable_objects = 0;
};

/// Orients every object that is closed (each edge bounds exactly two of its triangles) and
/// inconsistently oriented: first consistently (CGAL orient_polygon_soup), then so that it
/// bounds a volume (CGAL orient_to_bound_a_volume: outermost shells outward, shells nested
/// inside them inward, and so on), or, when it self-intersects, each component outward (CGAL
/// orient). Consistently oriented objects are kept as given, even inward-facing ones, since
/// their orientation says what the user meant (a void, a shell nested in a solid to be merged
/// with it); open and non-manifold objects too. Triangles with a repeated corner stay as they
/// are. Cost: O(n log n) per reoriented object, nothing for the others beyond one topology pass.
OrientResult orient_solids(const Scene& scene);

}  // namespace voronoi
