// Shapes generated in code, demo-mesh paths and seeds, shared by every test suite.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "voronoi/scene.h"

namespace vorotet_test {

using voronoi::Scene;
using voronoi::Tri;
using voronoi::Vec3;

/// A one-object scene from raw arrays (no welding; vertices must all be used).
Scene make_scene(std::vector<Vec3> vertices, std::vector<Tri> triangles,
                 const std::string& name = "object");
/// Concatenates scenes; each input object stays its own object.
Scene combine(const std::vector<Scene>& parts);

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

/// The shapes that stress the labeler: thin slivers, coplanar and touching triangles, a nearly
/// flat fan, an open grid, interpenetrating objects, a tiny sphere at 1e7 coordinates, a box.
std::vector<std::pair<std::string, Scene>> property_shapes();

/// Absolute paths of the CGAL demo meshes that are present (data/cgal/NAME.off), in order.
std::vector<std::string> demo_meshes(const std::vector<std::string>& names);

/// Seed for a random test: $VOROTET_SEED if set, else a fixed default; printed to stdout.
std::uint64_t seed_for(const std::string& test_name, std::uint64_t fallback = 20261213);

/// Random points in the box grown by `margin` times its diagonal.
std::vector<Vec3> random_points(const Scene& s, std::size_t n, double margin, std::mt19937_64& rng);

/// The paper's Figure 6 input: three triangles loosely forming a cone. They share the apex
/// (0, 0, 1); their bases lie on the unit circle at different heights (tilted), with angular gaps
/// between the triangles. Not closed, not coplanar anywhere.
Scene cone_triangles();

/// Four thin triangles around the z axis whose inner vertices (+-1, 0, 0), (0, +-1, 0) lie on one
/// circle: the z axis is a degenerate Voronoi edge (four vertex sites equidistant along it).
Scene cocircular_triangles();

}  // namespace vorotet_test
