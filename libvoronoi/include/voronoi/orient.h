// Consistent orientation of closed solids whose faces are not all oriented alike, so that their
// signed distances take the exact pseudonormal path (docs/defects.md, "Orientation").
#pragma once

#include <cstdint>

#include "voronoi/scene.h"
#include "voronoi/status.h"

namespace voronoi {

struct OrientResult {
  Error error;  ///< kInternal if CGAL failed (then nothing below is set)
  /// The input with the reoriented objects' triangles flipped as needed (every other triangle,
  /// vertex, object and source as given); empty when no triangle flipped.
  Scene scene;
  std::uint32_t reoriented_objects = 0;  ///< objects made consistent or turned inside out
  std::uint64_t flipped_triangles = 0;
  /// Closed, edge-manifold, inconsistently oriented objects that no orientation makes
  /// consistent (a one-sided surface immersed with self-intersections): kept as given, so their
  /// signs come from the winding number.
  std::uint32_t unorientable_objects = 0;
};

/// Orients every closed object (each edge bounds exactly two of its triangles) that is
/// inconsistently oriented or inside out:
/// - inconsistent: first consistently (CGAL orient_polygon_soup), then so that it bounds a
///   volume (CGAL orient_to_bound_a_volume: outermost shells outward, shells nested inside them
///   inward, and so on), or, when it self-intersects, each component outward (CGAL orient);
/// - consistent with a negative signed volume (an inverted solid, CGAL's `beam`; a lone void)
///   and not within another object's bounding box (there it may be that object's void, given
///   as an object of its own): every triangle flipped.
/// Other consistent objects are kept as given (a hollow part's inward-facing void; a shell
/// nested in another, to be merged with it); open and edge-non-manifold objects too. Triangles
/// with a repeated corner stay as they are. Cost: one topology pass per object, O(n log n) more
/// per inconsistent one.
OrientResult orient_solids(const Scene& scene);

}  // namespace voronoi
