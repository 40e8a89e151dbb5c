// medial::simplify_mesh on meshes the offsets did not make: every kept vertex is an input
// vertex (bit for bit), every removed one within the deviation of the result (brute force),
// the result closed and free of self-intersections by the test validators (CGAL), flat parts
// merged to a handful of triangles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <tuple>
#include <vector>

#include "common/fixtures.h"
#include "common/mesh_validators.h"
#include "medial/simplify.h"
#include "shapes/shapes.h"
#include "voronoi/geometry.h"
#include "voronoi/read_scene.h"

namespace {

using medial::TriMesh;
using voronoi::Scene;
using voronoi::Vec3;

TriMesh to_mesh(const Scene& s) {
  TriMesh m;
  std::vector<TriMesh::VertexHandle> vh;
  for (const Vec3& p : s.vertices) vh.push_back(m.add_vertex({p.x(), p.y(), p.z()}));
  for (const auto& t : s.triangles) m.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
  return m;
}

Vec3 vec(const TriMesh::Point& p) { return {p[0], p[1], p[2]}; }

std::set<std::tuple<double, double, double>> points_of(const TriMesh& m) {
  std::set<std::tuple<double, double, double>> out;
  for (auto v : m.vertices()) out.insert({m.point(v)[0], m.point(v)[1], m.point(v)[2]});
  return out;
}

// Largest distance from a point of `before` to the faces of `after` (brute force).
double farthest(const TriMesh& before, const TriMesh& after) {
  double worst = 0.0;
  for (auto v : before.vertices()) {
    const Vec3 p = vec(before.point(v));
    double best = std::numeric_limits<double>::infinity();
    for (auto f : after.faces()) {
      Vec3 q[3];
      int k = 0;
      for (auto w : after.fv_range(f)) q[k++] = vec(after.point(w));
      best = std::min(best, voronoi::closest_on_triangle(p, q[0], q[1], q[2]).sq_distance);
    }
    worst = std::max(worst, std::sqrt(best));
  }
  return worst;
}

double signed_volume(const TriMesh& m) {
  double v = 0.0;
  for (auto f : m.faces()) {
    Vec3 q[3];
    int k = 0;
    for (auto w : m.fv_range(f)) q[k++] = vec(m.point(w));
    v += q[0].dot(q[1].cross(q[2])) / 6.0;
  }
  return v;
}

// The kept vertices are input vertices, the result a closed manifold without self-intersections.
void expect_sound(const TriMesh& before, const TriMesh& after) {
  const auto input = points_of(before);
  for (const auto& p : points_of(after)) {
    EXPECT_TRUE(input.count(p)) << "moved vertex " << std::get<0>(p) << " " << std::get<1>(p);
  }
  const auto topology = vorotet_test::check_topology(after);
  EXPECT_TRUE(topology.valid_closed_manifold()) << topology.summary();
  EXPECT_TRUE(vorotet_test::check_self_intersections(after).ok());
}

// Flat faces merge completely: no vertex is left inside a face of the box. Along the edges,
// the two crease points next to each corner stay (rule (3) of the simplifier removes a crease
// point only between two neighbours on its crease, and a corner is a junction): 32 vertices and
// 60 triangles, where 8 and 12 would do; the offsets keep the same two points at every crease
// end (a shape defect for issue #25).
TEST(Simplify, SubdividedBoxMergesItsFaces) {
  const Vec3 lo(0, 0, 0), hi(1, 2, 3);
  const TriMesh before = to_mesh(vorotet_shapes::subdivided_box(lo, hi, 6));
  TriMesh after = before;
  medial::SimplifyStats st;
  ASSERT_TRUE(medial::simplify_mesh(after, {}, &st).ok());
  EXPECT_EQ(st.triangles_before, 6u * 2 * 36);
  EXPECT_EQ(st.kept_vertices, 8u);  // the corners, where three creases meet
  EXPECT_EQ(st.crease_vertices, 12u * 5);
  for (auto v : after.vertices()) {
    const Vec3 p = vec(after.point(v));
    int on_bounds = 0;
    for (int k = 0; k < 3; ++k) on_bounds += p[k] == lo[k] || p[k] == hi[k];
    EXPECT_GE(on_bounds, 2) << "a vertex left inside a face: " << p.transpose();
  }
  EXPECT_LE(after.n_vertices(), 32u);
  EXPECT_LE(after.n_faces(), 60u);
  EXPECT_NEAR(signed_volume(after), 6.0, 1e-12);
  expect_sound(before, after);
}

TEST(Simplify, SphereStaysWithinTheDeviation) {
  const TriMesh before = to_mesh(vorotet_shapes::uv_sphere({0.5, -1, 2}, 1.0, 24, 48));
  for (double deviation : {1e-3, 1e-2}) {
    TriMesh after = before;
    medial::SimplifyOptions o;
    o.deviation = deviation;
    ASSERT_TRUE(medial::simplify_mesh(after, o).ok());
    EXPECT_LT(after.n_faces(), before.n_faces()) << deviation;
    EXPECT_LE(farthest(before, after), deviation * (1 + 1e-9)) << deviation;
    expect_sound(before, after);
    // Faces follow the input's normals within the normal angle; those are within half a
    // stack (3.75 deg) of the sphere's, so the faces are within 15 + 3.75 deg of it.
    const double min_cos = std::cos((15.0 + 3.75) * std::numbers::pi / 180.0);
    for (auto f : after.faces()) {
      Vec3 q[3];
      int k = 0;
      for (auto w : after.fv_range(f)) q[k++] = vec(after.point(w));
      const Vec3 n = (q[1] - q[0]).cross(q[2] - q[0]).normalized();
      for (const Vec3& p : q) EXPECT_GE(n.dot((p - Vec3(0.5, -1, 2)).normalized()), min_cos);
    }
  }
}

TEST(Simplify, OpenFlatGridKeepsItsOutline) {
  const TriMesh before = to_mesh(vorotet_shapes::open_grid(8, 1.0));
  TriMesh after = before;
  ASSERT_TRUE(medial::simplify_mesh(after).ok());
  EXPECT_LE(after.n_faces(), 4u);
  double area = 0.0;
  for (auto f : after.faces()) {
    Vec3 q[3];
    int k = 0;
    for (auto w : after.fv_range(f)) q[k++] = vec(after.point(w));
    area += 0.5 * (q[1] - q[0]).cross(q[2] - q[0]).norm();
  }
  EXPECT_NEAR(area, 1.0, 1e-12);
  EXPECT_EQ(farthest(before, after), 0.0);
  const auto input = points_of(before);
  for (const auto& p : points_of(after)) EXPECT_TRUE(input.count(p));
}

// A CAD-like part made elsewhere: fandisk, at 1e-3 and 1e-2 of its diagonal.
TEST(Simplify, FandiskStaysWithinTheDeviation) {
  const auto paths = vorotet_test::demo_meshes({"fandisk"});
  if (paths.empty()) GTEST_SKIP() << "data/cgal/fandisk.off missing (scripts/setup.sh)";
  const voronoi::ReadResult r = voronoi::read_scene(paths);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  const TriMesh before = to_mesh(r.scene);
  const double L = r.scene.diagonal();
  for (double share : {1e-3, 1e-2}) {
    TriMesh after = before;
    medial::SimplifyOptions o;
    o.deviation = share * L;
    medial::SimplifyStats st;
    ASSERT_TRUE(medial::simplify_mesh(after, o, &st).ok());
    EXPECT_LT(after.n_faces(), before.n_faces() * 3 / 4) << share;
    EXPECT_GT(st.crease_vertices, 0u);
    EXPECT_LE(farthest(before, after), o.deviation * (1 + 1e-9)) << share;
    expect_sound(before, after);
    std::printf("[simplify] fandisk at %g L: %zu -> %zu triangles\n", share, before.n_faces(),
                after.n_faces());
  }
}

TEST(Simplify, BadOptionsLeaveTheMeshAlone) {
  TriMesh m = to_mesh(vorotet_shapes::box({0, 0, 0}, {1, 1, 1}));
  medial::SimplifyOptions o;
  o.deviation = -1.0;
  EXPECT_EQ(medial::simplify_mesh(m, o).status, voronoi::Status::kInvalidArgument);
  o = {};
  o.normal_angle = 200.0;
  EXPECT_EQ(medial::simplify_mesh(m, o).status, voronoi::Status::kInvalidArgument);
  o = {};
  o.feature_angle = std::nan("");
  EXPECT_EQ(medial::simplify_mesh(m, o).status, voronoi::Status::kInvalidArgument);
  EXPECT_EQ(m.n_faces(), 12u);
  TriMesh empty;
  EXPECT_EQ(medial::simplify_mesh(empty).status, voronoi::Status::kInvalidArgument);
}

}  // namespace
