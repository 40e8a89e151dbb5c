// Distance kernels: the closest point of a vertex, an open segment and an open triangle.
// Every kernel answers two questions for a query point p: the squared distance to the site's
// closure, and whether the closest point of the closure lies in the site's relative interior.
// The nearest feature is then the interior candidate of least distance (vertex before edge
// before face on exact ties), which is how DESIGN.md defines the label of a point.
#pragma once

#include <cstdint>
#include <string_view>

#include "voronoi/scene.h"

namespace voronoi {

/// The three kinds of Voronoi sites. The order is the tie-break order: vertex before edge
/// before face.
enum class SiteKind : std::uint8_t { kVertex = 0, kEdge = 1, kFace = 2 };
std::string_view to_string(SiteKind k);

/// Squared distance from p to the closed segment [a, b]; `t` receives the parameter of the
/// closest point clamped to [0, 1]. A zero-length segment behaves as the point a.
double squared_distance_segment(const Vec3& p, const Vec3& a, const Vec3& b, double* t = nullptr);

/// Open-segment candidate: true when the orthogonal projection of p onto the line ab falls
/// strictly inside (0, 1); then `sq` and `point` receive its squared distance and position.
/// Precondition: a != b. Callers pass the endpoints in a canonical order (lower vertex id
/// first) so every caller computes bitwise the same value.
bool open_segment_candidate(const Vec3& p, const Vec3& a, const Vec3& b, double& sq, Vec3& point);

/// Open-triangle candidate: true when the orthogonal projection of p onto the plane abc falls
/// strictly inside the triangle; then `sq` and `point` receive it. A degenerate (zero-area)
/// triangle never has an interior candidate.
bool open_triangle_candidate(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double& sq,
                             Vec3& point);

/// Where on a triangle abc its closest point to p lies.
enum class TriangleRegion : std::uint8_t {
  kVertexA, kVertexB, kVertexC, kEdgeAB, kEdgeBC, kEdgeCA, kFace
};

struct TriangleClosest {
  Vec3 point;            ///< closest point of the closed triangle
  double sq_distance;    ///< squared distance to it
  TriangleRegion region; ///< relative interior that holds it (vertex before edge before face)
};

/// Closest point of the closed triangle abc to p, classified by the feature whose relative
/// interior holds it. Works for degenerate triangles (then only vertex and edge regions).
TriangleClosest closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Solid angle subtended by triangle abc at p (signed, by the orientation of abc), in
/// steradians (Van Oosterom & Strackee). Summed over a closed outward-oriented surface and
/// divided by 4 pi it gives the winding number: 1 inside, 0 outside.
double solid_angle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace voronoi
