// The stages of an offset after the leaves: sliver flips, the simplification, and the exact
// validity check (docs/offset.md). Internal to the offsets.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "medial/mesh.h"
#include "voronoi/defects.h"
#include "voronoi/sites.h"

namespace medial::detail {

/// The exact outward unit normal of the surface the mesh approximates at a point near it (for an
/// offset: the distance gradient there); false when it cannot tell. Empty: the mesh is the
/// surface itself.
using ExactNormal = std::function<bool(const voronoi::Vec3& c, voronoi::Vec3& normal)>;

struct FoldRepairs {
  std::size_t found = 0;  ///< suspects turned over
  std::size_t left = 0;   ///< of those, not repaired
};

/// Repairs triangles turned over against the `exact` normal at their centroid (from
/// `suspects`; the others are not looked at): each is removed by the first edge flip, else
/// the first half-edge collapse of a vertex off the boundary (shortest edge first), after which
/// every triangle it makes faces within 90 deg of the exact normal at its centroid, and no edge
/// it makes or removes is longer than `max_edge`, so the surface moves by at most that. No vertex
/// moves; removed ones were exact as the kept ones are. Garbage-collects after a collapse (the
/// suspects' handles then die).
FoldRepairs unfold(TriMesh& mesh, std::span<const TriMesh::FaceHandle> suspects,
                   const ExactNormal& exact, double max_edge);

/// What the simplification may not blur (vertex property `feature`): 0 for a smooth vertex, else
/// the crease pair (A, B) a sharp crease point lies on (A < B, packed), or kLocked (a crease
/// junction or a crease point whose pair is unknown).
inline constexpr std::uint64_t kLocked = ~std::uint64_t(0);

/// The simplification's one question about the surface beyond the mesh: the exact outward unit
/// normal at point `c` on the side of the nearest of `candidates` (the two halves of the
/// crease features of a new face's corners: sites for an offset, regions for a mesh); false
/// when it cannot tell (the face is then refused).
using SideNormal = std::function<bool(
    const voronoi::Vec3& c, std::span<const std::uint32_t> candidates, voronoi::Vec3& normal)>;

/// Needles removed by half-edge collapses: for each triangle with an angle under `min_angle`
/// (radians) whose shortest edge is at most `max_move` long, that edge collapsed (either way)
/// when the removed vertex is smooth or on the kept one's own sharp crease, and every triangle
/// left faces within 90 deg of the exact normal at its centroid with no angle smaller than the
/// needle's. The kept vertex is exact; the surface moves by at most the edge's length.
/// Garbage-collects. Returns the collapses.
std::uint64_t collapse_needles(TriMesh& mesh, OpenMesh::VPropHandleT<std::uint64_t> feature,
                               const ExactNormal& exact, double max_move, double min_angle);

/// Delaunay flips for shape (delaunay_flips: each raises its pair's smallest angle), each
/// only where the edge is not on a sharp crease (its two ends' `feature`s), both new triangles
/// face within acos(min_cos) of the exact normal at their centroids, and the surface's `error`
/// (|d - |r||) is at most `deviation` at the new edge's midpoint and the new centroids. No
/// vertex moves. Returns the flips.
std::uint64_t flip_for_shape(TriMesh& mesh, OpenMesh::VPropHandleT<std::uint64_t> feature,
                             const ExactNormal& exact,
                             const std::function<double(const voronoi::Vec3&)>& error,
                             double deviation, double min_cos);

/// Half-edge collapses that keep every remaining vertex exact: each removed vertex stays within
/// `deviation` of the result, faces within acos(min_cos) of the exact normals (`normal`: the
/// offset solid's outward normals at each vertex, two at a crease point), sharp creases lose
/// vertices only along themselves; a new face whose corners are all but one sharp crease points
/// must follow `side`. Vertices whose entry in `frozen` is set are kept (an empty `frozen` keeps
/// none). Then merge_flat with `exact`. Garbage-collects the mesh.
void simplify(TriMesh& mesh, double deviation, double min_cos,
              OpenMesh::VPropHandleT<std::uint64_t> feature,
              OpenMesh::VPropHandleT<std::array<OpenMesh::Vec3d, 2>> normal, const SideNormal& side,
              const ExactNormal& exact, const std::vector<char>& frozen);

/// Flat regions from their corners: the mesh's maximal planar regions re-triangulated
/// (constrained Delaunay) without their inner vertices and the vertices on straight creases
/// between two of them; no new vertex, the same surface. A region keeps its faces when the new
/// ones would be worse (smallest angle below both its old one and 20 deg, more under 5 or 20
/// deg) or one would face otherwise than the `exact` normal at its centroid (farther than
/// acos(min_cos), at least 90 deg). A region's smooth corners must have the plane's normal as
/// theirs (`normal`). Locked vertices stay. Needs vertex, edge, halfedge and face status;
/// garbage-collects. Returns the vertices removed.
std::size_t merge_flat(TriMesh& mesh, OpenMesh::VPropHandleT<std::array<OpenMesh::Vec3d, 2>> normal,
                       const ExactNormal& exact, double min_cos);

/// The exact validity check of an offset mesh (closed, manifold, oriented, no self-intersection),
/// keeping every intersecting triangle pair (face indices; up to 2^22).
voronoi::MeshCheck check_mesh(const TriMesh& mesh);

/// simplify(), checked: where the result self-intersects, the simplification runs again from the
/// given mesh with the vertices around the intersecting pairs frozen (boxes grown by twice the
/// deviation, doubling each round; `retries` counts the rounds), and after three rounds the
/// given mesh is kept as it is. Returns the check of the mesh it leaves.
voronoi::MeshCheck simplify_checked(TriMesh& mesh, double deviation, double min_cos,
                                    OpenMesh::VPropHandleT<std::uint64_t> feature,
                                    OpenMesh::VPropHandleT<std::array<OpenMesh::Vec3d, 2>> normal,
                                    const SideNormal& side, const ExactNormal& exact,
                                    std::uint32_t& retries);

}  // namespace medial::detail
