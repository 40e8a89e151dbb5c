// The offsets' local mesh changes that move no vertex (libmedial/src/offset/slivers.cpp;
// docs/offset.md). The fold repair (unfold): planar meshes with a face turned over against the
// plane's normal, checked against the plane's own answer: every face up, the faces covering
// the outline exactly once, no vertex moved. Flips for shape (flip_for_shape): a thin diamond
// on the unit sphere, whose errors are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "offset/mesh_stages.h"

namespace {

using medial::TriMesh;
using medial::detail::collapse_needles;
using medial::detail::ExactNormal;
using medial::detail::flip_for_shape;
using medial::detail::unfold;

const ExactNormal kUp = [](const voronoi::Vec3&, voronoi::Vec3& n) {
  n = voronoi::Vec3(0.0, 0.0, 1.0);
  return true;
};

/// The signed area of each face against +z.
std::vector<double> signed_areas(const TriMesh& mesh) {
  std::vector<double> out;
  for (auto f : mesh.faces()) {
    std::vector<TriMesh::Point> p;
    for (auto v : mesh.fv_range(f)) p.push_back(mesh.point(v));
    out.push_back(0.5 * OpenMesh::cross(p[1] - p[0], p[2] - p[0])[2]);
  }
  return out;
}

std::vector<TriMesh::FaceHandle> all_faces(const TriMesh& mesh) {
  std::vector<TriMesh::FaceHandle> out;
  for (auto f : mesh.faces()) out.push_back(f);
  return out;
}

/// Every face up and their areas summing to `area` (the outline's): covered once.
void expect_covers_once(const TriMesh& mesh, double area) {
  double sum = 0.0;
  for (double a : signed_areas(mesh)) {
    EXPECT_GT(a, 0.0);
    sum += a;
  }
  EXPECT_NEAR(sum, area, 1e-12);
}

/// A dart A, B, C with its reflex corner R triangulated across the wrong diagonal, A C.
TriMesh wrong_dart() {
  TriMesh mesh;
  const auto A = mesh.add_vertex({0, 0, 0}), B = mesh.add_vertex({4, 0, 0});
  const auto C = mesh.add_vertex({2, 3, 0}), R = mesh.add_vertex({2, 1, 0});
  mesh.add_face(A, B, C);
  mesh.add_face(A, C, R);
  return mesh;
}

// A dart (reflex corner R) triangulated across the wrong diagonal: (A, C, R) is turned over and
// overlaps (A, B, C). Its signed area still sums to the dart's, so only the signs tell.
TEST(Unfold, FlipRepairsADartsWrongDiagonal) {
  TriMesh mesh = wrong_dart();
  const double dart = 4.0;  // (A, B, R) 2 + (B, C, R) 2
  ASSERT_LT(signed_areas(mesh)[1], 0.0);
  const auto suspects = all_faces(mesh);
  const auto r = unfold(mesh, suspects, kUp, 10.0);
  EXPECT_EQ(r.found, 1u);
  EXPECT_EQ(r.left, 0u);
  EXPECT_EQ(mesh.n_vertices(), 4u);
  EXPECT_EQ(mesh.n_faces(), 2u);
  expect_covers_once(mesh, dart);
}

// A hexagon fanned from a point P outside it (beyond corner 0): no flip gives every face up,
// collapsing P onto corner 0 does (a fan from a corner of a convex polygon).
TEST(Unfold, CollapseRepairsAFanFromOutside) {
  TriMesh mesh;
  std::vector<TriMesh::VertexHandle> ring;
  const double pi = std::numbers::pi;
  for (int k = 0; k < 6; ++k) {
    ring.push_back(mesh.add_vertex({std::cos(k * pi / 3), std::sin(k * pi / 3), 0.0}));
  }
  const auto P = mesh.add_vertex({1.2, 0.0, 0.0});
  for (int k = 0; k < 6; ++k) mesh.add_face(P, ring[k], ring[(k + 1) % 6]);
  std::vector<TriMesh::Point> before;
  for (auto v : ring) before.push_back(mesh.point(v));
  int turned = 0;
  for (double a : signed_areas(mesh)) turned += a < 0.0;
  ASSERT_GT(turned, 0);
  const double hexagon = 1.5 * std::sqrt(3.0);
  const auto suspects = all_faces(mesh);
  const auto r = unfold(mesh, suspects, kUp, 10.0);
  EXPECT_EQ(r.found, static_cast<std::size_t>(turned));
  EXPECT_EQ(r.left, 0u);
  expect_covers_once(mesh, hexagon);
  // No vertex moved: the six corners are all that is left, where they were.
  ASSERT_EQ(mesh.n_vertices(), 6u);
  for (auto v : mesh.vertices()) {
    bool found = false;
    for (const auto& p : before) found = found || (mesh.point(v) - p).norm() == 0.0;
    EXPECT_TRUE(found);
  }
}

// The repairs stay within max_edge: with edges longer than it, nothing changes.
TEST(Unfold, NothingLongerThanMaxEdgeChanges) {
  TriMesh mesh = wrong_dart();
  const auto before = signed_areas(mesh);
  const auto suspects = all_faces(mesh);
  const auto r = unfold(mesh, suspects, kUp, 1.0);
  EXPECT_EQ(r.found, 1u);
  EXPECT_EQ(r.left, 1u);
  EXPECT_EQ(signed_areas(mesh), before);
}

/// Two triangles on the unit sphere around the long edge a b = (+-0.1, 0, z): (b, a, c) and
/// (a, b, d) with c, d = (0, +-0.02, z'), far from Delaunay (the angles at c and d are near
/// 180 deg). Flipping to c d puts the new edge's midpoint 1 - sqrt(1 - 0.02^2) = 2e-4 inside the
/// sphere, and the old edge's midpoint sqrt(1 - 0.02^2) - sqrt(1 - 0.1^2) = 4.8e-3 from the new
/// faces.
struct SphereDiamond {
  TriMesh mesh;
  OpenMesh::VPropHandleT<std::uint64_t> feature;
  TriMesh::VertexHandle a, b;
  SphereDiamond() {
    auto on_sphere = [](double x, double y) {
      return TriMesh::Point(x, y, std::sqrt(1.0 - x * x - y * y));
    };
    a = mesh.add_vertex(on_sphere(0.1, 0));
    b = mesh.add_vertex(on_sphere(-0.1, 0));
    const auto c = mesh.add_vertex(on_sphere(0, 0.02)), d = mesh.add_vertex(on_sphere(0, -0.02));
    mesh.add_face(b, a, c);
    mesh.add_face(a, b, d);
    mesh.add_property(feature);
    for (auto v : mesh.vertices()) mesh.property(feature, v) = 0;
  }
  /// Whether the edge a b is still there.
  bool has_ab() const { return mesh.find_halfedge(a, b).is_valid(); }
};

const ExactNormal kRadial = [](const voronoi::Vec3& c, voronoi::Vec3& n) {
  n = c.normalized();
  return true;
};
const auto kSphereError = [](const voronoi::Vec3& x) { return std::abs(x.norm() - 1.0); };

TEST(FlipsForShape, FlipWithinTheDeviation) {
  SphereDiamond s;
  EXPECT_EQ(flip_for_shape(s.mesh, s.feature, kRadial, kSphereError, 0.01, std::cos(0.3)), 1u);
  EXPECT_FALSE(s.has_ab());
}

TEST(FlipsForShape, NoFlipBeyondTheDeviation) {
  SphereDiamond s;
  // 4.8e-3 of the old edge's midpoint to the new faces is more than 1e-3.
  EXPECT_EQ(flip_for_shape(s.mesh, s.feature, kRadial, kSphereError, 1e-3, std::cos(0.3)), 0u);
  EXPECT_TRUE(s.has_ab());
}

TEST(FlipsForShape, NoFlipAlongASharpCrease) {
  SphereDiamond s;
  const std::uint64_t pair = std::uint64_t(3) << 32 | 7;
  s.mesh.property(s.feature, s.a) = pair;
  s.mesh.property(s.feature, s.b) = pair;
  EXPECT_EQ(flip_for_shape(s.mesh, s.feature, kRadial, kSphereError, 0.01, std::cos(0.3)), 0u);
  EXPECT_TRUE(s.has_ab());
}

/// A flat fan around P = (0, 0) over a hexagon of radius 1, with a vertex N at (1 + 1e-3, 0.01)
/// next to corner 0 and in the ring between corners 0 and 1: the triangle (P, corner 0, N) and
/// its neighbour (P, N, corner 1) are needles, whose short edge corner 0 -- N is 0.01 long.
struct FlatNeedle {
  TriMesh mesh;
  OpenMesh::VPropHandleT<std::uint64_t> feature;
  std::vector<TriMesh::VertexHandle> ring;
  TriMesh::VertexHandle n;
  FlatNeedle() {
    const double pi = std::numbers::pi;
    const auto p = mesh.add_vertex({0, 0, 0});
    for (int k = 0; k < 6; ++k) {
      ring.push_back(mesh.add_vertex({std::cos(k * pi / 3), std::sin(k * pi / 3), 0.0}));
    }
    n = mesh.add_vertex({1.001, 0.01, 0.0});
    mesh.add_face(p, ring[0], n);
    mesh.add_face(p, n, ring[1]);
    for (int k = 1; k < 6; ++k) mesh.add_face(p, ring[k], ring[(k + 1) % 6]);
    mesh.add_property(feature);
    for (auto v : mesh.vertices()) mesh.property(feature, v) = 0;
  }
};

const double kFiveDegrees = 5.0 * std::numbers::pi / 180.0;

// N is not interior (a boundary vertex), so only corner 0 could go, onto N; corner 0 is on the
// boundary too: nothing may collapse. Interior needles: the same fan closed by a cone apex.
TEST(CollapseNeedles, BoundaryVerticesStay) {
  FlatNeedle s;
  EXPECT_EQ(collapse_needles(s.mesh, s.feature, kUp, 0.1, kFiveDegrees), 0u);
  EXPECT_EQ(s.mesh.n_vertices(), 8u);
}

/// The hexagon fan closed below by a cone to (0, 0, -1), so every vertex is interior; the
/// exact normal of the top is +z.
struct ClosedNeedle : FlatNeedle {
  ClosedNeedle() {
    const auto apex = mesh.add_vertex({0, 0, -1});
    mesh.add_face(apex, n, ring[0]);
    mesh.add_face(apex, ring[1], n);
    for (int k = 1; k < 6; ++k) mesh.add_face(apex, ring[(k + 1) % 6], ring[k]);
  }
};

/// +z on the top, the cone's own outward normal below.
const ExactNormal kConeNormal = [](const voronoi::Vec3& c, voronoi::Vec3& n) {
  n = c.z() > -1e-12 ? voronoi::Vec3(0, 0, 1) : voronoi::Vec3(c.x(), c.y(), -0.5).normalized();
  return true;
};

TEST(CollapseNeedles, ShortEdgeCollapses) {
  ClosedNeedle s;
  EXPECT_EQ(collapse_needles(s.mesh, s.feature, kConeNormal, 0.1, kFiveDegrees), 1u);
  EXPECT_EQ(s.mesh.n_vertices(), 8u);  // 9 - 1
  // The top is a fan of up-facing triangles without a needle.
  for (auto f : s.mesh.faces()) {
    std::vector<TriMesh::Point> p;
    for (auto v : s.mesh.fv_range(f)) p.push_back(s.mesh.point(v));
    if (p[0][2] < 0.0 || p[1][2] < 0.0 || p[2][2] < 0.0) continue;
    EXPECT_GT(OpenMesh::cross(p[1] - p[0], p[2] - p[0])[2], 0.0);
    for (int k = 0; k < 3; ++k) {
      const auto u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      EXPECT_GT(std::atan2(OpenMesh::cross(u, w).norm(), OpenMesh::dot(u, w)), kFiveDegrees);
    }
  }
}

TEST(CollapseNeedles, LongerThanMaxMoveStays) {
  ClosedNeedle s;
  EXPECT_EQ(collapse_needles(s.mesh, s.feature, kConeNormal, 0.005, kFiveDegrees), 0u);
  EXPECT_EQ(s.mesh.n_vertices(), 9u);
}

TEST(CollapseNeedles, SharpCreasePointsStay) {
  ClosedNeedle s;
  // Corner 0 and N on two different creases: neither may go.
  s.mesh.property(s.feature, s.ring[0]) = std::uint64_t(1) << 32 | 2;
  s.mesh.property(s.feature, s.n) = std::uint64_t(3) << 32 | 4;
  EXPECT_EQ(collapse_needles(s.mesh, s.feature, kConeNormal, 0.1, kFiveDegrees), 0u);
  EXPECT_EQ(s.mesh.n_vertices(), 9u);
}

}  // namespace
