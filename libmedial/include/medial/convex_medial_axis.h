// The exact medial axis of a convex polytope, through a 4D convex hull (the paper's section 8).
// Derivation, exactness argument and the handling of the unit normals' square root:
// docs/convex-medial-axis.md.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "voronoi/ply_writer.h"
#include "voronoi/scene.h"
#include "voronoi/status.h"

namespace medial {

/// Options of convex_medial_axis.
struct ConvexMedialAxisOptions {
  /// Called now and then with the fraction done in [0, 1]; return false to cancel (the result
  /// then has status kCancelled). Empty: no progress reports.
  std::function<bool(double fraction)> progress;
};

/// A medial sheet: the projection of a 2-face of Q off t = 0. A convex planar polygon in the
/// bisector plane of two polytope facets, made of points equidistant to both and farther from
/// every other facet (in its relative interior).
struct ConvexMedialSheet {
  std::uint32_t facet_a = 0;  ///< the two facets it separates, facet_a < facet_b
  std::uint32_t facet_b = 0;
  /// Corners (indices into ConvexMedialAxisResult::vertices) in cyclic order, counter-clockwise
  /// seen from the side of facet_b, i.e. the polygon normal points along u_b - u_a (u = unit
  /// outward facet normal). Corner count >= 3. Starts at its smallest index.
  std::vector<std::uint32_t> corners;
};

/// A medial seam: the projection of a 1-face of Q off t = 0. A segment whose points are
/// equidistant to three or more facets (three unless the polytope is degenerate there).
struct ConvexMedialSeam {
  std::uint32_t v0 = 0;  ///< end points (indices into vertices), v0 < v1
  std::uint32_t v1 = 0;
  std::vector<std::uint32_t> facets;  ///< the facets at distance radius along it, ascending
};

/// Counts and timings of one call.
struct ConvexMedialAxisStats {
  std::uint64_t input_triangles = 0;
  std::uint64_t facets = 0;             ///< polytope facets after exact coplanar merging
  std::uint64_t polytope_vertices = 0;  ///< medial vertices with radius 0 (corners of the polytope)
  std::uint64_t polytope_edges = 0;     ///< 1-faces of Q on t = 0
  std::uint64_t sheets = 0;
  std::uint64_t seams = 0;
  std::uint64_t junctions = 0;                ///< medial vertices with radius > 0
  std::uint64_t degenerate_junctions = 0;     ///< junctions equidistant to more than four facets
  std::uint64_t hull_boundary_simplices = 0;  ///< 3-simplices on the boundary of the dual hull
  std::uint64_t square_root_classes = 0;      ///< distinct square classes of |n|^2 (see the docs)
  double seconds_check = 0.0;                 ///< validation, convexity test and facet merging
  double seconds_hull = 0.0;                  ///< the 4D convex hull
  double seconds_faces = 0.0;  ///< merging simplices into faces, vertices, sheets and seams
  double seconds_total = 0.0;
};

/// The medial axis of a convex polytope with its radius function, exact up to the rounding of the
/// facets' unit normals (see docs/convex-medial-axis.md: the combinatorics are exact for every
/// input whose medial axis has no near-tie closer than about 1e-16 relative; every exact tie,
/// such as the centre of a cube lying on six facet bisectors, is preserved).
struct ConvexMedialAxisResult {
  voronoi::Error error;  ///< error.status != kOk: everything below except stats is empty

  // The polytope. Facet f is a maximal edge-connected set of exactly coplanar triangles.
  std::vector<std::uint32_t> triangle_facet;  ///< #T: facet of each scene triangle
  std::vector<Eigen::Vector3d> facet_normal;  ///< #F unit outward normals u_f (rounded)
  std::vector<double> facet_offset;           ///< #F: the facet plane is u_f . x = facet_offset[f]

  // The medial vertices: every 0-face of Q. Radius 0: a corner of the polytope (where seams and
  // sheets end on the boundary); radius > 0: a junction.
  std::vector<Eigen::Vector3d> vertices;  ///< #V positions (exact vertex of Q, rounded)
  std::vector<double> radius;             ///< #V distance to the nearest facet (the t of Q)
  /// #V: the facets at distance radius from each vertex, ascending (>= 3 at a corner, >= 4 at a
  /// junction).
  std::vector<std::vector<std::uint32_t>> vertex_facets;

  std::vector<ConvexMedialSheet> sheets;  ///< sorted by (facet_a, facet_b)
  std::vector<ConvexMedialSeam> seams;    ///< sorted by (v0, v1)
  std::vector<std::uint32_t> junctions;   ///< indices of the vertices with radius > 0, ascending

  ConvexMedialAxisStats stats;
};

/// Computes the exact medial axis of the convex polytope bounded by the scene's triangles.
///
/// scene: one closed, consistently outward-oriented, edge-manifold, edge-connected triangle
///   surface whose every vertex lies on or below every triangle's plane (tested with exact
///   predicates), bounding a solid of non-zero volume. Triangles may be split arbitrarily inside
///   the polytope's faces (fans, diagonals, vertices inside faces or on edges); exactly coplanar
///   edge-adjacent triangles are merged into one facet.
/// Cost: O(F V) for the convexity test (F facets, V vertices), the 4D hull of F + 1 points
///   (expected O(F log F + K) for K faces of Q; K is O(F^2) at worst, linear on random polytopes),
///   O(K log K) to extract the faces. 0.15 s for 1000 facets (docs/BENCHMARKS.md).
/// Returns in error.status: kNoTriangles (empty scene), kBadIndex, kNonFiniteCoordinate,
///   kNotConvex (with the triangle or vertex that shows it, when there is one: degenerate
///   triangle, open or non-manifold edge, inconsistent orientation, several components, a vertex
///   above a facet plane, no volume, a surface wrapping twice), kInvalidArgument (more than 2^30
///   triangles), kCancelled, kInternal, or kOk. The stats hold what was done before a failure.
ConvexMedialAxisResult convex_medial_axis(const voronoi::Scene& scene,
                                          const ConvexMedialAxisOptions& options = {});

/// The sheets as a labeled polygon soup: all medial vertices (double xyz) with a double `radius`
/// and an int `junction` flag (1 for radius > 0); one polygon per sheet with uint `facet_a`,
/// `facet_b` and `sheet`. Seams are not in it (see seams_to_ply).
voronoi::PlySoup sheets_to_ply(const ConvexMedialAxisResult& result);

/// The seams as a PLY of edges over the same vertices as sheets_to_ply (same indices): per edge
/// uint `seam`, `facet_count` and `facet_0`, `facet_1`, `facet_2` (the three lowest facet ids;
/// the rest are in the result only).
voronoi::PlySoup seams_to_ply(const ConvexMedialAxisResult& result);

}  // namespace medial
