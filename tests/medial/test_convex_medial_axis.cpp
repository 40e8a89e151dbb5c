// Tests of medial::convex_medial_axis (the exact medial axis of a convex polytope) and of the
// shared binary PLY writer. Analytic answers where there are any; every test also runs the
// independent validator of tests/common/convex_validators.h.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

#include <unistd.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/PLY.h>
#include <gtest/gtest.h>

#include "common/convex_validators.h"
#include "medial/convex_medial_axis.h"
#include "shapes/shapes.h"
#include "voronoi/ply_writer.h"

namespace {

using Eigen::Vector3d;
using medial::convex_medial_axis;
using medial::ConvexMedialAxisResult;
using voronoi::Scene;
using voronoi::Status;
using voronoi::Tri;
using vorotet_shapes::make_scene;
using vorotet_test::check_convex_medial_axis;

// ---------------------------------------------------------------------------------------------
// Fixtures built in code.

// Orients every triangle of a convex solid outwards (away from the vertex centroid).
void orient_outward(std::vector<Vector3d>& v, std::vector<Tri>& tris) {
  Vector3d c = Vector3d::Zero();
  for (const Vector3d& p : v) c += p;
  c /= static_cast<double>(v.size());
  for (Tri& t : tris) {
    const Vector3d n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
    if (n.dot((v[t[0]] + v[t[1]] + v[t[2]]) / 3.0 - c) < 0) std::swap(t[1], t[2]);
  }
}

Scene convex_scene(std::vector<Vector3d> v, std::vector<Tri> tris, const std::string& name) {
  orient_outward(v, tris);
  return make_scene(v, tris, name);
}

// The box [lo, hi], 12 triangles.
Scene box(const Vector3d& lo, const Vector3d& hi, const std::string& name = "box.off") {
  std::vector<Vector3d> v;
  for (int i = 0; i < 8; ++i) {
    v.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  }
  const std::vector<std::array<std::uint32_t, 4>> quads = {
      {0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  std::vector<Tri> t;
  for (const auto& q : quads) {
    t.push_back({q[0], q[1], q[2]});
    t.push_back({q[0], q[2], q[3]});
  }
  return convex_scene(v, t, name);
}

// The unit cube with each face split into an n x n grid of squares (2 n^2 triangles per face).
Scene subdivided_cube(int n) {
  std::map<std::array<int, 3>, std::uint32_t> index;
  std::vector<Vector3d> v;
  auto vid = [&](std::array<int, 3> c) {
    auto [it, inserted] = index.emplace(c, static_cast<std::uint32_t>(v.size()));
    if (inserted) v.emplace_back(c[0] / double(n), c[1] / double(n), c[2] / double(n));
    return it->second;
  };
  std::vector<Tri> t;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side <= 1; ++side) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          auto corner = [&](int di, int dj) {
            std::array<int, 3> c{};
            c[axis] = side * n;
            c[(axis + 1) % 3] = i + di;
            c[(axis + 2) % 3] = j + dj;
            return vid(c);
          };
          const std::uint32_t a = corner(0, 0), b = corner(1, 0), c = corner(1, 1),
                              d = corner(0, 1);
          // Alternate the diagonal so both kinds of splits occur.
          if ((i + j) % 2 == 0) {
            t.push_back({a, b, c});
            t.push_back({a, c, d});
          } else {
            t.push_back({a, b, d});
            t.push_back({b, c, d});
          }
        }
      }
    }
  }
  return convex_scene(v, t, "subdivided_cube.off");
}

Scene regular_tetrahedron() {
  std::vector<Vector3d> v = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  std::vector<Tri> t = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  return convex_scene(v, t, "tetrahedron.off");
}

Scene octahedron() {
  std::vector<Vector3d> v = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<Tri> t;
  for (std::uint32_t x : {0u, 1u}) {
    for (std::uint32_t y : {2u, 3u}) {
      for (std::uint32_t z : {4u, 5u}) t.push_back({x, y, z});
    }
  }
  return convex_scene(v, t, "octahedron.off");
}

// Square pyramid over [-1, 1]^2 with apex (0, 0, h): it has an inscribed sphere, so its centre is
// equidistant to all five facets.
Scene square_pyramid(double h) {
  std::vector<Vector3d> v = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {0, 0, h}};
  std::vector<Tri> t = {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  return convex_scene(v, t, "pyramid.off");
}

// A prism over a counter-clockwise polygon (z in [0, h]); caps fanned from polygon[fan].
Scene prism(const std::vector<Eigen::Vector2d>& poly, std::size_t fan, double h,
            const std::string& name) {
  const std::uint32_t n = static_cast<std::uint32_t>(poly.size());
  std::vector<Vector3d> v;
  for (const auto& p : poly) v.emplace_back(p.x(), p.y(), 0.0);
  for (const auto& p : poly) v.emplace_back(p.x(), p.y(), h);
  std::vector<Tri> t;
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t k1 = (k + 1) % n;
    t.push_back({k, k1, n + k1});
    t.push_back({k, n + k1, n + k});
  }
  const std::uint32_t f = static_cast<std::uint32_t>(fan);
  for (std::uint32_t k = 1; k + 1 < n; ++k) {
    const std::uint32_t a = (f + k) % n, b = (f + k + 1) % n;
    t.push_back({f, b, a});              // bottom, facing -z
    t.push_back({n + f, n + a, n + b});  // top, facing +z
  }
  return make_scene(v, t, name);
}

bool spans_3d(const std::vector<Vector3d>& p) {
  for (std::size_t i = 1; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      for (std::size_t k = j + 1; k < p.size(); ++k) {
        if ((p[i] - p[0]).cross(p[j] - p[0]).dot(p[k] - p[0]) != 0) return true;
      }
    }
  }
  return false;
}

// Random convex polytope number `index` of the suite; kinds cycle through float points in a cube,
// on a sphere, in a squashed ellipsoid, few points, and small integer lattices (lots of
// coplanar facets and exact ties).
Scene random_polytope(std::uint64_t seed, int kind) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g;
  std::vector<Vector3d> p;
  for (;;) {
    p.clear();
    switch (kind) {
      case 0: {  // uniform in a cube
        const int n = 4 + static_cast<int>(rng() % 60);
        for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
        break;
      }
      case 1: {  // on a sphere: every point is a vertex
        const int n = 4 + static_cast<int>(rng() % 80);
        for (int i = 0; i < n; ++i) p.emplace_back(Vector3d(g(rng), g(rng), g(rng)).normalized());
        break;
      }
      case 2: {  // squashed and translated ellipsoid
        const int n = 6 + static_cast<int>(rng() % 40);
        const Vector3d scale(1.0, 0.3 + 0.7 * (u(rng) + 1) / 2, 0.05 + 0.5 * (u(rng) + 1) / 2);
        const Vector3d shift(10 * u(rng), 10 * u(rng), 10 * u(rng));
        for (int i = 0; i < n; ++i) {
          p.push_back(shift + Vector3d(g(rng), g(rng), g(rng)).normalized().cwiseProduct(scale));
        }
        break;
      }
      case 3: {  // few points: slivers and needles
        const int n = 4 + static_cast<int>(rng() % 4);
        for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
        break;
      }
      default: {  // integer lattice [0, m]^3
        const int m = 2 + static_cast<int>(rng() % 4);
        const int n = 5 + static_cast<int>(rng() % 20);
        for (int i = 0; i < n; ++i) {
          p.emplace_back(double(rng() % (m + 1)), double(rng() % (m + 1)), double(rng() % (m + 1)));
        }
        break;
      }
    }
    if (spans_3d(p)) break;
  }
  return vorotet_shapes::convex_hull_scene(p, "random_" + std::to_string(seed) + ".off");
}

ConvexMedialAxisResult run(const Scene& s) { return convex_medial_axis(s); }

std::vector<std::uint32_t> junction_ids(const ConvexMedialAxisResult& r) { return r.junctions; }

// ---------------------------------------------------------------------------------------------
// Analytic cases.

TEST(ConvexMedialAxis, UnitCube) {
  const Scene s = box({0, 0, 0}, {1, 1, 1}, "cube.off");
  const ConvexMedialAxisResult r = run(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.stats.facets, 6u);
  EXPECT_EQ(r.vertices.size(), 9u);
  ASSERT_EQ(r.junctions.size(), 1u);
  const std::uint32_t c = r.junctions[0];
  EXPECT_EQ(r.vertices[c], Vector3d(0.5, 0.5, 0.5));
  EXPECT_EQ(r.radius[c], 0.5);
  EXPECT_EQ(r.vertex_facets[c].size(), 6u);
  EXPECT_EQ(r.stats.degenerate_junctions, 1u);
  // 12 triangular sheets, each from a cube edge (two corners at radius 0) to the centre, between
  // two adjacent (perpendicular) facets.
  ASSERT_EQ(r.sheets.size(), 12u);
  for (const auto& sh : r.sheets) {
    ASSERT_EQ(sh.corners.size(), 3u);
    EXPECT_EQ(std::count(sh.corners.begin(), sh.corners.end(), c), 1);
    int on_boundary = 0;
    for (std::uint32_t v : sh.corners) on_boundary += r.radius[v] == 0;
    EXPECT_EQ(on_boundary, 2);
    EXPECT_EQ(r.facet_normal[sh.facet_a].dot(r.facet_normal[sh.facet_b]), 0.0);
  }
  // 8 seams from the corners to the centre, each equidistant to the corner's three facets.
  ASSERT_EQ(r.seams.size(), 8u);
  std::set<std::uint32_t> corners;
  for (const auto& seam : r.seams) {
    EXPECT_TRUE(seam.v0 == c || seam.v1 == c);
    const std::uint32_t corner = seam.v0 == c ? seam.v1 : seam.v0;
    EXPECT_EQ(r.radius[corner], 0.0);
    EXPECT_EQ(seam.facets.size(), 3u);
    corners.insert(corner);
  }
  EXPECT_EQ(corners.size(), 8u);
  EXPECT_EQ(r.stats.polytope_vertices, 8u);
  EXPECT_EQ(r.stats.polytope_edges, 12u);
  EXPECT_TRUE(check_convex_medial_axis(s, r, 0));
}

// Box [0,1] x [0,2] x [0,3], derived by hand. The inradius is 1/2 (the x extent). Points at 1/2
// from both x facets (x = 1/2) are nearest to them while 1/2 <= y <= 3/2 and 1/2 <= z <= 5/2: the
// central rectangle. The y pair (y = 1 would need distance 1 > 1/2) and the z pair have no sheet.
// Each of the 12 box edges has the sheet bisecting its dihedral angle: for an x-y pair (edges
// along z) points x = y = d with d <= 1/2 and d <= z <= 3 - d, a trapezoid from the box edge to a
// rectangle edge; likewise x-z pairs (trapezoids, d <= y <= 2 - d); a y-z pair needs
// d <= x <= 1 - d: a triangle from the box edge to the point d = 1/2. Sheets: 1 + 4 + 4 + 4 = 13.
// Junctions: the rectangle's corners (1/2, 1/2 | 3/2, 1/2 | 5/2), radius 1/2, each equidistant to
// both x facets, one y facet and one z facet. Seams: 8 from the box corners to the nearest
// junction (3 facets), 4 rectangle edges (both x facets and one y or z facet): 12.
TEST(ConvexMedialAxis, Box123) {
  const Scene s = box({0, 0, 0}, {1, 2, 3}, "box123.off");
  const ConvexMedialAxisResult r = run(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.stats.facets, 6u);
  EXPECT_EQ(r.vertices.size(), 12u);
  ASSERT_EQ(r.junctions.size(), 4u);
  std::set<std::array<double, 3>> expected_junctions = {
      {0.5, 0.5, 0.5}, {0.5, 1.5, 0.5}, {0.5, 0.5, 2.5}, {0.5, 1.5, 2.5}};
  std::set<std::array<double, 3>> got;
  for (std::uint32_t j : r.junctions) {
    got.insert({r.vertices[j].x(), r.vertices[j].y(), r.vertices[j].z()});
    EXPECT_EQ(r.radius[j], 0.5);
    EXPECT_EQ(r.vertex_facets[j].size(), 4u);
  }
  EXPECT_EQ(got, expected_junctions);
  EXPECT_EQ(r.stats.degenerate_junctions, 0u);
  ASSERT_EQ(r.sheets.size(), 13u);
  std::map<std::size_t, int> by_corner_count;
  int central = 0;
  for (const auto& sh : r.sheets) {
    ++by_corner_count[sh.corners.size()];
    const double cosine = r.facet_normal[sh.facet_a].dot(r.facet_normal[sh.facet_b]);
    if (cosine == -1.0) {
      ++central;
      // The x pair: its four corners are exactly the four junctions.
      EXPECT_EQ(std::abs(r.facet_normal[sh.facet_a].x()), 1.0);
      std::set<std::uint32_t> cs(sh.corners.begin(), sh.corners.end());
      EXPECT_EQ(cs, std::set<std::uint32_t>(r.junctions.begin(), r.junctions.end()));
    } else {
      EXPECT_EQ(cosine, 0.0);
    }
  }
  EXPECT_EQ(central, 1);
  EXPECT_EQ(by_corner_count[3], 4);
  EXPECT_EQ(by_corner_count[4], 9);
  ASSERT_EQ(r.seams.size(), 12u);
  int corner_seams = 0;
  for (const auto& seam : r.seams) {
    EXPECT_EQ(seam.facets.size(), 3u);
    corner_seams += (r.radius[seam.v0] == 0) + (r.radius[seam.v1] == 0);
  }
  EXPECT_EQ(corner_seams, 8);
  EXPECT_TRUE(check_convex_medial_axis(s, r, 0));
}

// Regular tetrahedron of edge 2 sqrt(2) centred at the origin: 6 triangular sheets (one per edge,
// to the incentre), 4 seams (corners to the incentre), one junction: the incentre with radius the
// inradius, edge / (2 sqrt 6) = 1 / sqrt 3.
TEST(ConvexMedialAxis, RegularTetrahedron) {
  const Scene s = regular_tetrahedron();
  const ConvexMedialAxisResult r = run(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.stats.facets, 4u);
  ASSERT_EQ(r.junctions.size(), 1u);
  const std::uint32_t c = r.junctions[0];
  EXPECT_LE(r.vertices[c].norm(), 1e-15);
  EXPECT_NEAR(r.radius[c], 1.0 / std::sqrt(3.0), 1e-15);
  ASSERT_EQ(r.sheets.size(), 6u);
  for (const auto& sh : r.sheets) {
    EXPECT_EQ(sh.corners.size(), 3u);
    EXPECT_EQ(std::count(sh.corners.begin(), sh.corners.end(), c), 1);
  }
  EXPECT_EQ(r.seams.size(), 4u);
  EXPECT_EQ(r.vertices.size(), 5u);
  EXPECT_TRUE(check_convex_medial_axis(s, r, 0));
}

// Octahedron: the centre is equidistant to all eight facets; 12 sheets (one per edge), 6 seams
// (corners to centre), each equidistant to the corner's four facets.
TEST(ConvexMedialAxis, OctahedronKeepsEightfoldTie) {
  const Scene s = octahedron();
  const ConvexMedialAxisResult r = run(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  ASSERT_EQ(r.junctions.size(), 1u);
  EXPECT_EQ(r.vertex_facets[r.junctions[0]].size(), 8u);
  EXPECT_EQ(r.vertices[r.junctions[0]], Vector3d::Zero());
  EXPECT_NEAR(r.radius[r.junctions[0]], 1.0 / std::sqrt(3.0), 1e-15);
  EXPECT_EQ(r.sheets.size(), 12u);
  ASSERT_EQ(r.seams.size(), 6u);
  for (const auto& seam : r.seams) EXPECT_EQ(seam.facets.size(), 4u);
  EXPECT_TRUE(check_convex_medial_axis(s, r, 0));
}

// Square pyramid with apex height 2: facets of two different square-root classes (|n|^2 = 1 for
// the base, 5/4 for the sides) meet at the insphere centre (0, 0, r), r = 2 / (1 + sqrt 5). The
// tie must survive the rounding of the square roots: one junction with five facets, a seam from
// the apex with four, 8 sheets (base-side and side-side neighbours), 5 seams.
TEST(ConvexMedialAxis, SquarePyramidKeepsFivefoldTie) {
  const Scene s = square_pyramid(2.0);
  const ConvexMedialAxisResult r = run(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  ASSERT_EQ(r.junctions.size(), 1u);
  const std::uint32_t c = r.junctions[0];
  EXPECT_EQ(r.vertex_facets[c].size(), 5u);
  const double inradius = 2.0 / (1.0 + std::sqrt(5.0));
  EXPECT_NEAR(r.radius[c], inradius, 1e-15);
  EXPECT_NEAR((r.vertices[c] - Vector3d(0, 0, inradius)).norm(), 0.0, 1e-15);
  EXPECT_EQ(r.sheets.size(), 8u);
  ASSERT_EQ(r.seams.size(), 5u);
  int four = 0;
  for (const auto& seam : r.seams) four += seam.facets.size() == 4;
  EXPECT_EQ(four, 1);
  EXPECT_TRUE(check_convex_medial_axis(s, r, 0));
}

// Coplanar triangles are merged exactly: a cube whose faces are 4 x 4 grids of triangles (with
// vertices inside faces and on edges) has the cube's medial axis.
TEST(ConvexMedialAxis, SubdividedCubeMergesIntoSixFacets) {
  const Scene s = subdivided_cube(4);
  const ConvexMedialAxisResult r = run(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.stats.facets, 6u);
  EXPECT_EQ(vorotet_test::count_distinct_planes(s), 6u);
  EXPECT_EQ(r.sheets.size(), 12u);
  EXPECT_EQ(r.seams.size(), 8u);
  ASSERT_EQ(r.junctions.size(), 1u);
  EXPECT_EQ(r.vertices[r.junctions[0]], Vector3d(0.5, 0.5, 0.5));
  EXPECT_EQ(r.vertices.size(), 9u);  // vertices inside faces and edges are not medial vertices
  EXPECT_TRUE(check_convex_medial_axis(s, r, 0));
}

// Exact scaling and translation (powers of two, dyadic offsets) change nothing combinatorially.
TEST(ConvexMedialAxis, DyadicScaleAndShiftAreExact) {
  const Scene s = box({-3.25, 1024.5, 7.0}, {-3.25 + 8, 1024.5 + 8, 7.0 + 8}, "cube8.off");
  const ConvexMedialAxisResult r = run(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  ASSERT_EQ(r.junctions.size(), 1u);
  EXPECT_EQ(r.vertices[r.junctions[0]], Vector3d(0.75, 1028.5, 11.0));
  EXPECT_EQ(r.radius[r.junctions[0]], 4.0);
  EXPECT_EQ(r.sheets.size(), 12u);
  EXPECT_EQ(r.seams.size(), 8u);
  EXPECT_TRUE(check_convex_medial_axis(s, r, 0));
}

// A hexagonal prism (a prism over a convex polygon, cap fans from one corner).
TEST(ConvexMedialAxis, HexagonalPrism) {
  std::vector<Eigen::Vector2d> hex;
  for (int k = 0; k < 6; ++k) {
    hex.emplace_back(std::cos(k * std::numbers::pi / 3), std::sin(k * std::numbers::pi / 3));
  }
  const Scene s = prism(hex, 0, 4.0, "hexprism.off");
  const ConvexMedialAxisResult r = run(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.stats.facets, 8u);
  EXPECT_TRUE(check_convex_medial_axis(s, r, 0));
}

// Scaling by a power of two is exact in doubles, and so is the whole computation: the medial axis
// of the scaled polytope is the scaled medial axis, bit for bit, from 2^-600 to 2^600.
TEST(ConvexMedialAxis, PowerOfTwoScalingIsBitExact) {
  const Scene s = random_polytope(99, 1);
  const ConvexMedialAxisResult r = run(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  for (int k : {-600, -300, 300, 600}) {
    SCOPED_TRACE("scale 2^" + std::to_string(k));
    Scene scaled = s;
    for (Vector3d& v : scaled.vertices) {
      for (int a = 0; a < 3; ++a) v[a] = std::ldexp(v[a], k);
    }
    const ConvexMedialAxisResult rs = run(scaled);
    ASSERT_TRUE(rs.error.ok()) << rs.error.describe();
    ASSERT_EQ(rs.vertices.size(), r.vertices.size());
    ASSERT_EQ(rs.sheets.size(), r.sheets.size());
    ASSERT_EQ(rs.seams.size(), r.seams.size());
    for (std::size_t v = 0; v < r.vertices.size(); ++v) {
      for (int a = 0; a < 3; ++a) ASSERT_EQ(rs.vertices[v][a], std::ldexp(r.vertices[v][a], k));
      ASSERT_EQ(rs.radius[v], std::ldexp(r.radius[v], k));
    }
    if (std::abs(k) <= 300) EXPECT_TRUE(check_convex_medial_axis(scaled, rs, 99));
  }
}

// ---------------------------------------------------------------------------------------------
// 200 random convex polytopes.

TEST(ConvexMedialAxis, RandomPolytopes) {
  const std::uint64_t base = 20240501;
  double worst_seam = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 200; ++i) {
    const std::uint64_t seed = base + i;
    const int kind = i % 5;
    const Scene s = random_polytope(seed, kind);
    SCOPED_TRACE("random polytope seed " + std::to_string(seed) + " kind " + std::to_string(kind));
    const ConvexMedialAxisResult r = run(s);
    ASSERT_TRUE(r.error.ok()) << "seed " << seed << ": " << r.error.describe();
    ASSERT_TRUE(check_convex_medial_axis(s, r, seed)) << "seed " << seed;
    EXPECT_EQ(r.stats.facets, vorotet_test::count_distinct_planes(s)) << "seed " << seed;
    if (kind == 4) {
      // Lattice polytopes are full of exact ties; a broken tie would leave a feature of size
      // ~1e-16 L.
      const double L = s.diagonal();
      worst_seam = std::min(worst_seam, vorotet_test::shortest_seam(r) / L);
      EXPECT_GT(vorotet_test::shortest_seam(r), 1e-6 * L) << "seed " << seed;
      EXPECT_GT(vorotet_test::smallest_sheet_area(r), 1e-10 * L * L) << "seed " << seed;
    }
  }
  std::printf("[ RandomPolytopes ] seeds %llu..%llu; shortest lattice seam %.3g L\n",
              static_cast<unsigned long long>(base), static_cast<unsigned long long>(base + 199),
              worst_seam);
}

// ---------------------------------------------------------------------------------------------
// Refusals.

void expect_refused(const Scene& s, Status status, const std::string& why) {
  const ConvexMedialAxisResult r = run(s);
  EXPECT_EQ(r.error.status, status) << why << ": " << r.error.describe();
  EXPECT_NE(r.error.describe().find(s.files.front()), std::string::npos)
      << "the message names the file: " << r.error.describe();
  EXPECT_TRUE(r.sheets.empty() && r.vertices.empty());
}

TEST(ConvexMedialAxis, LShapeIsRefused) {
  const std::vector<Eigen::Vector2d> l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  const Scene s = prism(l, 3, 1.0, "lshape.off");             // caps fanned from the reflex corner
  ASSERT_NEAR(vorotet_test::enclosed_volume(s), 3.0, 1e-12);  // a valid closed solid
  expect_refused(s, Status::kNotConvex, "L-shape");
}

TEST(ConvexMedialAxis, OpenSurfaceIsRefused) {
  Scene s = box({0, 0, 0}, {1, 1, 1}, "open.off");
  s.triangles.pop_back();
  s.triangle_object.pop_back();
  s.triangle_source.pop_back();
  expect_refused(s, Status::kNotConvex, "open");
}

TEST(ConvexMedialAxis, InwardOrientationIsRefused) {
  Scene s = box({0, 0, 0}, {1, 1, 1}, "inward.off");
  for (Tri& t : s.triangles) std::swap(t[1], t[2]);
  expect_refused(s, Status::kNotConvex, "inward");
}

TEST(ConvexMedialAxis, InconsistentOrientationIsRefused) {
  Scene s = box({0, 0, 0}, {1, 1, 1}, "flipped.off");
  std::swap(s.triangles[3][1], s.triangles[3][2]);
  expect_refused(s, Status::kNotConvex, "one flipped triangle");
}

TEST(ConvexMedialAxis, TwoComponentsAreRefused) {
  const Scene a = box({0, 0, 0}, {1, 1, 1});
  const Scene b = box({2, 0, 0}, {3, 1, 1});
  std::vector<Vector3d> v = a.vertices;
  v.insert(v.end(), b.vertices.begin(), b.vertices.end());
  std::vector<Tri> t = a.triangles;
  for (Tri tri : b.triangles) {
    for (auto& x : tri) x += 8;
    t.push_back(tri);
  }
  expect_refused(make_scene(v, t, "two.off"), Status::kNotConvex, "two cubes");
}

TEST(ConvexMedialAxis, FlatDoubleSidedSquareIsRefused) {
  std::vector<Vector3d> v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::vector<Tri> t = {{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {0, 3, 2}};
  expect_refused(make_scene(v, t, "flat.off"), Status::kNotConvex, "flat");
}

TEST(ConvexMedialAxis, DegenerateTriangleIsRefused) {
  Scene s = box({0, 0, 0}, {1, 1, 1}, "degenerate.off");
  s.triangles[0] = {0, 0, 1};
  expect_refused(s, Status::kNotConvex, "repeated corner");
}

TEST(ConvexMedialAxis, BadInputStatuses) {
  Scene empty = make_scene({}, {}, "empty.off");
  expect_refused(empty, Status::kNoTriangles, "empty");
  Scene nan = box({0, 0, 0}, {1, 1, 1}, "nan.off");
  nan.vertices[3].x() = std::nan("");
  expect_refused(nan, Status::kNonFiniteCoordinate, "nan");
  Scene bad = box({0, 0, 0}, {1, 1, 1}, "badindex.off");
  bad.triangles[5][2] = 99;
  expect_refused(bad, Status::kBadIndex, "index");
}

TEST(ConvexMedialAxis, ProgressCanCancel) {
  medial::ConvexMedialAxisOptions options;
  int calls = 0;
  options.progress = [&](double f) {
    ++calls;
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
    return false;
  };
  const ConvexMedialAxisResult r = convex_medial_axis(box({0, 0, 0}, {1, 1, 1}), options);
  EXPECT_EQ(r.error.status, Status::kCancelled);
  EXPECT_EQ(calls, 1);
}

// ---------------------------------------------------------------------------------------------
// Determinism and output.

TEST(ConvexMedialAxis, DeterministicAndIndependentOfTriangleOrder) {
  const Scene s = random_polytope(7, 1);
  const ConvexMedialAxisResult r1 = run(s);
  const ConvexMedialAxisResult r2 = run(s);
  ASSERT_TRUE(r1.error.ok());
  std::string b1, b2;
  ASSERT_TRUE(voronoi::encode_ply(medial::sheets_to_ply(r1), b1).ok());
  ASSERT_TRUE(voronoi::encode_ply(medial::sheets_to_ply(r2), b2).ok());
  EXPECT_EQ(b1, b2);
  // Reverse the triangle order and rotate every triangle's corners: the same medial vertices.
  Scene p = s;
  std::reverse(p.triangles.begin(), p.triangles.end());
  for (Tri& t : p.triangles) std::rotate(t.begin(), t.begin() + 1, t.end());
  const ConvexMedialAxisResult r3 = run(p);
  ASSERT_TRUE(r3.error.ok());
  auto key = [](const ConvexMedialAxisResult& r) {
    std::multiset<std::array<double, 4>> out;
    for (std::size_t v = 0; v < r.vertices.size(); ++v) {
      out.insert({r.vertices[v].x(), r.vertices[v].y(), r.vertices[v].z(), r.radius[v]});
    }
    return out;
  };
  EXPECT_EQ(key(r1), key(r3));
  EXPECT_EQ(r1.sheets.size(), r3.sheets.size());
  EXPECT_EQ(r1.seams.size(), r3.seams.size());
}

// Parses the header of a binary PLY: element name -> (count, property lines).
struct PlyHeader {
  std::string format;
  std::vector<std::pair<std::string, std::size_t>> elements;
  std::map<std::string, std::vector<std::string>> properties;
  std::size_t body = 0;  // offset of the first data byte
};

PlyHeader parse_header(const std::string& bytes) {
  PlyHeader h;
  const std::size_t end = bytes.find("end_header\n");
  EXPECT_NE(end, std::string::npos);
  h.body = end + std::strlen("end_header\n");
  std::istringstream in(bytes.substr(0, end));
  std::string line, current;
  std::getline(in, line);
  EXPECT_EQ(line, "ply");
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      ls >> h.format;
    } else if (word == "element") {
      std::size_t n;
      ls >> current >> n;
      h.elements.push_back({current, n});
    } else if (word == "property") {
      h.properties[current].push_back(line.substr(9));
    }
  }
  return h;
}

template <typename T>
T read_at(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}

TEST(PlyWriter, EncodesVerticesFacesEdgesWithProperties) {
  voronoi::PlySoup soup;
  soup.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5}};
  soup.vertex_properties.push_back({"radius", std::vector<double>{0.0, 0.25, 0.5, 0.75}});
  soup.vertex_properties.push_back({"weight", std::vector<float>{1, 2, 3, 4}});
  soup.add_face({0, 1, 2, 3});
  soup.add_face({0, 2, 1});
  soup.face_properties.push_back({"facet_a", std::vector<std::uint32_t>{7, 8}});
  soup.face_properties.push_back({"tag", std::vector<std::int32_t>{-1, 2}});
  soup.edges = {{0, 2}};
  soup.edge_properties.push_back({"seam", std::vector<std::uint32_t>{42}});
  soup.comments.push_back("test soup");
  std::string bytes;
  ASSERT_TRUE(voronoi::encode_ply(soup, bytes).ok());
  const PlyHeader h = parse_header(bytes);
  EXPECT_EQ(h.format, "binary_little_endian");
  ASSERT_EQ(h.elements.size(), 3u);
  EXPECT_EQ(h.elements[0], std::make_pair(std::string("vertex"), std::size_t{4}));
  EXPECT_EQ(h.elements[1], std::make_pair(std::string("face"), std::size_t{2}));
  EXPECT_EQ(h.elements[2], std::make_pair(std::string("edge"), std::size_t{1}));
  EXPECT_EQ(h.properties.at("vertex"), (std::vector<std::string>{"double x", "double y", "double z",
                                                                 "double radius", "float weight"}));
  EXPECT_EQ(h.properties.at("face"),
            (std::vector<std::string>{"list uchar int vertex_indices", "uint facet_a", "int tag"}));
  EXPECT_EQ(h.properties.at("edge"),
            (std::vector<std::string>{"int vertex1", "int vertex2", "uint seam"}));
  const std::size_t vsize = 3 * 8 + 8 + 4;
  const std::size_t fsize = (1 + 4 * 4 + 4 + 4) + (1 + 3 * 4 + 4 + 4);
  const std::size_t esize = 4 + 4 + 4;
  ASSERT_EQ(bytes.size(), h.body + 4 * vsize + fsize + esize);
  std::size_t o = h.body + 3 * vsize;  // the fourth vertex
  EXPECT_EQ(read_at<double>(bytes, o + 16), 0.5);
  EXPECT_EQ(read_at<double>(bytes, o + 24), 0.75);
  EXPECT_EQ(read_at<float>(bytes, o + 32), 4.0f);
  o = h.body + 4 * vsize;  // first face
  EXPECT_EQ(read_at<std::uint8_t>(bytes, o), 4);
  EXPECT_EQ(read_at<std::int32_t>(bytes, o + 1 + 12), 3);
  EXPECT_EQ(read_at<std::uint32_t>(bytes, o + 17), 7u);
  EXPECT_EQ(read_at<std::int32_t>(bytes, o + 21), -1);
  o = h.body + 4 * vsize + fsize;  // the edge
  EXPECT_EQ(read_at<std::int32_t>(bytes, o + 4), 2);
  EXPECT_EQ(read_at<std::uint32_t>(bytes, o + 8), 42u);
}

TEST(PlyWriter, FloatCoordinatesAndNoFaces) {
  voronoi::PlySoup soup;
  soup.coordinates = voronoi::PlyCoordinates::kFloat;
  soup.vertices = {{0.1, 0.2, 0.3}};
  std::string bytes;
  ASSERT_TRUE(voronoi::encode_ply(soup, bytes).ok());
  const PlyHeader h = parse_header(bytes);
  ASSERT_EQ(h.elements.size(), 1u);
  EXPECT_EQ(bytes.size(), h.body + 12);
  EXPECT_EQ(read_at<float>(bytes, h.body + 4), 0.2f);
}

TEST(PlyWriter, RefusesInvalidSoups) {
  voronoi::PlySoup soup;
  soup.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  soup.add_face({0, 1, 2});
  std::string bytes;
  ASSERT_TRUE(voronoi::encode_ply(soup, bytes).ok());
  auto bad = soup;
  bad.face_indices[1] = 3;
  EXPECT_EQ(voronoi::encode_ply(bad, bytes).status, Status::kInvalidArgument);
  EXPECT_TRUE(bytes.empty());
  bad = soup;
  bad.vertex_properties.push_back({"radius", std::vector<double>{1.0}});
  EXPECT_EQ(voronoi::encode_ply(bad, bytes).status, Status::kInvalidArgument);
  bad = soup;
  bad.vertex_properties.push_back({"x", std::vector<double>{1, 2, 3}});
  EXPECT_EQ(voronoi::encode_ply(bad, bytes).status, Status::kInvalidArgument);
  bad = soup;
  bad.face_properties.push_back({"has space", std::vector<std::int32_t>{1}});
  EXPECT_EQ(voronoi::encode_ply(bad, bytes).status, Status::kInvalidArgument);
  bad = soup;
  bad.add_face({0, 1});
  EXPECT_EQ(voronoi::encode_ply(bad, bytes).status, Status::kInvalidArgument);
  bad = soup;
  bad.vertices[0].x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(voronoi::encode_ply(bad, bytes).status, Status::kInvalidArgument);
}

// An independent reader (CGAL's PLY parser) reads the sheets back: same points, same polygons.
TEST(PlyWriter, ReadableByCgalPlyReader) {
  const Scene s = box({0, 0, 0}, {1, 2, 3}, "box123.off");
  const ConvexMedialAxisResult r = run(s);
  ASSERT_TRUE(r.error.ok());
  std::string bytes;
  ASSERT_TRUE(voronoi::encode_ply(medial::sheets_to_ply(r), bytes).ok());
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  std::istringstream in(bytes, std::ios::binary);
  ASSERT_TRUE(CGAL::IO::read_PLY(in, points, polygons));
  ASSERT_EQ(points.size(), r.vertices.size());
  for (std::size_t v = 0; v < points.size(); ++v) {
    EXPECT_EQ(Vector3d(points[v].x(), points[v].y(), points[v].z()), r.vertices[v]);
  }
  ASSERT_EQ(polygons.size(), r.sheets.size());
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    EXPECT_EQ(std::vector<std::uint32_t>(polygons[f].begin(), polygons[f].end()),
              r.sheets[f].corners);
  }
}

TEST(PlyWriter, WritesAtomicallyAndReportsIoErrors) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("vorotet_ply_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const ConvexMedialAxisResult r = run(box({0, 0, 0}, {1, 1, 1}));
  const std::string path = (dir / "cube_sheets.ply").string();
  ASSERT_TRUE(voronoi::write_ply(path, medial::sheets_to_ply(r)).ok());
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string expected;
  ASSERT_TRUE(voronoi::encode_ply(medial::sheets_to_ply(r), expected).ok());
  EXPECT_EQ(bytes, expected);
  const PlyHeader h = parse_header(bytes);
  EXPECT_EQ(h.elements[0].second, 9u);
  EXPECT_EQ(h.elements[1].second, 12u);
  // Seams: edges over the same vertices.
  std::string seams;
  ASSERT_TRUE(voronoi::encode_ply(medial::seams_to_ply(r), seams).ok());
  const PlyHeader hs = parse_header(seams);
  ASSERT_EQ(hs.elements.size(), 2u);
  EXPECT_EQ(hs.elements[1], std::make_pair(std::string("edge"), std::size_t{8}));
  // A missing directory: kIoError, nothing written.
  const std::string missing = (dir / "no_such_dir" / "x.ply").string();
  EXPECT_EQ(voronoi::write_ply(missing, medial::sheets_to_ply(r)).status, Status::kIoError);
  EXPECT_FALSE(fs::exists(missing));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);  // no temporary left behind
  fs::remove_all(dir);
}

}  // namespace
