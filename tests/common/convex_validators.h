// Validators for the exact convex medial axis (medial::convex_medial_axis): every check is made
// against direct distance computations on the scene's own triangles, independent of the 4D hull.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "medial/convex_medial_axis.h"
#include "voronoi/scene.h"

namespace vorotet_test {

/// A plane u . x = b with unit outward normal u; b - u . p is the depth of p below it.
struct Plane {
  Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  double b = 0.0;
  double depth(const Eigen::Vector3d& p) const { return b - u.dot(p); }
};

/// Builds a one-object scene named `name` (used as its file name) from vertices and triangles.
voronoi::Scene make_scene(const std::vector<Eigen::Vector3d>& vertices,
                          const std::vector<voronoi::Tri>& triangles,
                          const std::string& name = "polytope.off");

/// The plane of each scene triangle, in double precision from its corners (the triangle's own
/// cross product, normalized). #T planes.
std::vector<Plane> triangle_planes(const voronoi::Scene& scene);

/// The plane of each facet of `result`, computed from the facet's largest-area triangle.
std::vector<Plane> facet_planes(const voronoi::Scene& scene,
                                const medial::ConvexMedialAxisResult& result);

/// Counts the distinct planes among the triangles (normals within 1e-9, offsets within 1e-9 L):
/// an independent count of the facets of a polytope whose distinct facets are not nearly
/// coplanar.
std::size_t count_distinct_planes(const voronoi::Scene& scene);

/// Signed volume enclosed by the scene's triangles.
double enclosed_volume(const voronoi::Scene& scene);

/// Full check of a convex medial axis against direct computation, with tolerance tol * L
/// (L = bbox diagonal) on every distance:
/// - each medial vertex: radius = distance to the nearest facet, >= 2 facets at that distance,
///   its listed facets at that distance, its ball inside the polytope;
/// - each sheet: >= 3 corners, `samples` random points in it equidistant to its two facets with no
///   facet nearer, its edges seams or polytope edges, oriented along u_b - u_a;
/// - each seam: sampled points equidistant to its >= 3 facets, no facet nearer;
/// - junctions = the vertices with radius > 0; Euler: junctions - seams + sheets = facets - 1;
/// - the sheets bound the facets' regions: sum of cone volumes = polytope volume (rel. 1e-9);
/// - completeness: from `rays` random interior points, the first point on the ray away from the
///   nearest facet where a second facet is as near lies on the sheet of those two facets.
::testing::AssertionResult check_convex_medial_axis(const voronoi::Scene& scene,
                                                    const medial::ConvexMedialAxisResult& result,
                                                    std::uint64_t seed, double tol = 1e-12,
                                                    int samples = 6, int rays = 100);

/// Length of the shortest seam and the smallest sheet area relative to L and L^2 (to catch tiny
/// features made by a broken degeneracy).
double shortest_seam(const medial::ConvexMedialAxisResult& result);
double smallest_sheet_area(const medial::ConvexMedialAxisResult& result);

}  // namespace vorotet_test
