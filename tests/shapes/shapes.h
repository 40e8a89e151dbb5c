// Shapes generated in code, shared by the test suites and the benchmark programs (library
// vorotet_shapes). Every generator is deterministic: the same arguments give the same scene, bit
// for bit, on every run. Closed shapes are outward oriented unless said otherwise.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "voronoi/scene.h"

namespace vorotet_shapes {

using voronoi::Scene;
using voronoi::Tri;
using voronoi::Vec3;

// ---------------------------------------------------------------------------------------------
// Building scenes (shapes.cpp).

/// A one-object scene from raw arrays (no welding; vertices must all be used). Its file is
/// "NAME.generated", its object NAME, triangle t comes from face t of that file.
Scene make_scene(std::vector<Vec3> vertices, std::vector<Tri> triangles,
                 const std::string& name = "object");
/// Concatenates scenes; each input object stays its own object (no vertex is shared).
Scene combine(const std::vector<Scene>& parts);

// ---------------------------------------------------------------------------------------------
// Primitives (shapes.cpp).

/// Axis-aligned box [lo, hi], 12 outward-oriented triangles.
Scene box(const Vec3& lo, const Vec3& hi);
/// Box with each face split into n x n quads (2 n^2 triangles per face), outward oriented.
Scene subdivided_box(const Vec3& lo, const Vec3& hi, int n);
/// Regular-ish tetrahedron, outward oriented.
Scene tetrahedron();
/// UV sphere of radius r around c (closed, outward oriented).
Scene uv_sphere(const Vec3& c, double r, int stacks, int slices);
/// A pipe elbow: a quarter torus (centre-line radius `bend` in the plane z = 0, from +x to +y)
/// between tubes of radii `outer` and `inner`, with annular ends; `along` segments along the
/// bend, `around` around the tube. Closed, outward oriented, wall thickness outer - inner.
Scene pipe_elbow(double bend, double outer, double inner, int along, int around);
/// Open square patch of n x n quads in the plane z = 0 (a flat fan-free grid).
Scene open_grid(int n, double size);
/// A closed torus (outward oriented) of major radius R, tube radius r, n x m quads (two
/// triangles each, 2 n m triangles), in the plane through `centre` spanned by the unit vectors
/// u, v (axis u x v); its object is `name`.
Scene torus(const std::string& name, double R, double r, int n, int m, const Vec3& centre,
            const Vec3& u, const Vec3& v);

// ---------------------------------------------------------------------------------------------
// The paper's inputs (paper.cpp; docs/voronoi.md, "Paper reproduction").

/// The paper's Figure 6 input as the tests build it: three triangles loosely forming a cone.
/// They share the apex (0, 0, 1); their bases lie on the unit circle at different heights
/// (tilted), with angular gaps between the triangles. Not closed, not coplanar anywhere.
Scene cone_triangles();
/// The paper's Figure 6 input as bench_voronoi builds it: three triangles loosely forming a cone
/// around the z axis (apex region near z = 0.9, base on the unit circle at z = 0). Triangle k
/// covers the angles 120 k +- 50 degrees (20-degree gaps between neighbours) and its top corner
/// is pulled 0.1 off the axis towards its own middle, so no two triangles touch. Normals point
/// outward. Object "cone3".
Scene cone3();
/// The paper's section 7 input: a closed torus of exactly 2,032 triangles (127 x 8 quads),
/// R = 1, r = 0.35, around the z axis. Object "torus2032".
Scene torus2032();
/// The paper's Figure 7 input: two linked tori (R = 1, r = 0.3, 32 x 12 quads = 768 triangles
/// each): "torus_a" in the xy plane around the origin, "torus_b" in the xz plane around
/// (1, 0, 0), so each passes through the other's hole with a clearance of 0.4.
Scene linked_tori();
/// Four thin triangles around the z axis whose inner vertices (+-1, 0, 0), (0, +-1, 0) lie on one
/// circle: the z axis is a degenerate Voronoi edge (four vertex sites equidistant along it).
Scene cocircular_triangles();

// ---------------------------------------------------------------------------------------------
// CAD-like parts (parts.cpp). Both are closed, manifold, outward oriented and free of
// self-intersections, and faceted the way CAD exports are: every flat face triangulated (fans
// and rings inside planar facets), holes as faceted cylinders. check_solid() checks all of it.

/// An L-shaped angle bracket (units: mm): a base plate 66 x 40 x 6 on z = 0 and an upright
/// 6 x 40 x 46 at x = 0, with four 10 mm holes through the base (along z) and two through the
/// upright (along x); hole circles have `segments_per_quarter` * 4 facets. Object "bracket".
Scene bracket(int segments_per_quarter = 12);
/// A flange (units: mm): plate of radius 50 and thickness 8 on z = 0, hub of radius 20 up to
/// z = 23, bore of radius 10 through both, and `bolts` holes of radius 5 on the bolt circle of
/// radius 35. Circles have bolts * segments facets; each bolt hole has 4 * segments.
/// Object "flange".
Scene flange(int bolts = 6, int segments = 8);
/// What keeps `scene` from being a valid solid: closed, manifold, consistently and outward
/// oriented (positive volume), one component, no degenerate or duplicate faces, no
/// self-intersections (voronoi::analyze_defects). Empty when it is one. Cost: that of
/// analyze_defects (a self-intersection sweep over the triangles).
std::string check_solid(const Scene& scene);

// ---------------------------------------------------------------------------------------------
// Convex polytopes (polytopes.cpp; CGAL's convex_hull_3).

/// The convex hull of `points` (#P >= 4, spanning 3D) as a one-object scene `name`: CGAL's
/// hull, each facet triangulated as a fan from its first vertex, outward oriented.
Scene convex_hull_scene(const std::vector<Vec3>& points, const std::string& name);
/// The convex hull of n random points on the unit sphere (normalized Gaussian triples drawn
/// with std::mt19937_64 from `seed`): every point is a vertex, 2n - 4 triangular facets.
/// Object "sphere_N".
Scene sphere_polytope(int n, std::uint64_t seed);

}  // namespace vorotet_shapes
