// Delaunay edge flips on a triangle mesh, each allowed by the caller: no vertex moves. Shared by
// the refinement of medial/refine.h (coplanar diamonds) and the offsets (diamonds whose new
// faces stay within the tolerance of the exact offset; docs/offset.md). Internal.
#pragma once

#include <cstdint>
#include <functional>

#include "medial/mesh.h"

namespace medial::detail {

/// The two triangles of an interior edge a b: (b, a, c) and (a, b, d); a flip replaces them
/// with (c, d, a) and (d, c, b).
struct Diamond {
  TriMesh::Point a, b, c, d;
  TriMesh::VertexHandle va, vb, vc, vd;
};

/// Flips, in passes over the edges (at most `passes`), every interior edge whose diamond is not
/// locally Delaunay (the angles at c and d sum to more than pi), whose flip keeps both
/// triangles' orientation and raises the pair's smallest angle, and that `accept` allows.
/// Returns the flips.
std::uint64_t delaunay_flips(TriMesh& mesh, const std::function<bool(const Diamond&)>& accept,
                             int passes = 16);

/// The smallest angle of the triangle p q r (radians).
double smallest_angle(const TriMesh::Point& p, const TriMesh::Point& q, const TriMesh::Point& r);

/// Each far corner of the diamond within `share` of the edge's length of the other triangle's
/// plane: a nearly flat diamond.
bool nearly_flat(const Diamond& d, double share);

}  // namespace medial::detail
