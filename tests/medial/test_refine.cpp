// medial::refine_edges (medial/refine.h): edges cut to the asked length with the vertices the
// caller places, against closed-form answers: a square's area and plane, a sphere's radius,
// the closed surface's Euler characteristic, and a flat strip's Delaunay angles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "medial/refine.h"

namespace {

using medial::TriMesh;
using voronoi::Vec3;

double longest_edge(const TriMesh& m) {
  double l = 0.0;
  for (auto e : m.edges()) l = std::max(l, static_cast<double>(m.calc_edge_length(e)));
  return l;
}

double area(const TriMesh& m) {
  double a = 0.0;
  for (auto f : m.faces()) {
    std::vector<TriMesh::Point> p;
    for (auto v : m.fv_range(f)) p.push_back(m.point(v));
    a += 0.5 * OpenMesh::cross(p[1] - p[0], p[2] - p[0]).norm();
  }
  return a;
}

const medial::PlaceVertex kMidpoint = [](const Vec3& m, bool&) { return m; };

// A unit square of two triangles: every edge cut to 0.1 or less, still the square (area 1, z 0),
// every face up.
TEST(Refine, SquareKeepsItsAreaAndPlane) {
  TriMesh m;
  const auto a = m.add_vertex({0, 0, 0}), b = m.add_vertex({1, 0, 0});
  const auto c = m.add_vertex({1, 1, 0}), d = m.add_vertex({0, 1, 0});
  m.add_face(a, b, c);
  m.add_face(a, c, d);
  const auto s = medial::refine_edges(m, 0.1, kMidpoint);
  EXPECT_GT(s.splits, 0u);
  EXPECT_EQ(s.inexact, 0u);
  EXPECT_LE(longest_edge(m), 0.1);
  EXPECT_NEAR(area(m), 1.0, 1e-12);
  for (auto v : m.vertices()) EXPECT_EQ(m.point(v)[2], 0.0);
  for (auto f : m.faces()) {
    std::vector<TriMesh::Point> p;
    for (auto v : m.fv_range(f)) p.push_back(m.point(v));
    EXPECT_GT(OpenMesh::cross(p[1] - p[0], p[2] - p[0])[2], 0.0);
  }
}

// An octahedron whose new vertices are pushed onto the unit sphere: every vertex at radius 1,
// every edge at most 0.2, still closed (V - E + F = 2), and the area near the sphere's 4 pi.
TEST(Refine, OctahedronOntoTheSphere) {
  TriMesh m;
  std::vector<TriMesh::VertexHandle> v;
  for (const auto& p : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1),
                        Vec3(0, 0, -1)}) {
    v.push_back(m.add_vertex({p.x(), p.y(), p.z()}));
  }
  const int F[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                       {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (const auto& f : F) m.add_face(v[f[0]], v[f[1]], v[f[2]]);
  const auto s = medial::refine_edges(m, 0.2, [](const Vec3& p, bool&) { return p.normalized(); });
  EXPECT_GT(s.splits, 100u);
  EXPECT_LE(longest_edge(m), 0.2);
  for (auto h : m.vertices()) EXPECT_NEAR(m.point(h).norm(), 1.0, 1e-15);
  EXPECT_EQ(static_cast<long>(m.n_vertices()) - static_cast<long>(m.n_edges()) +
                static_cast<long>(m.n_faces()),
            2);
  EXPECT_NEAR(area(m), 4.0 * std::numbers::pi, 0.02 * 4.0 * std::numbers::pi);
}

// A flat 1 x 0.1 strip fanned from one corner (needles): no edge is too long, but the flips
// make it Delaunay, so its smallest angle rises and its area stays.
TEST(Refine, FlatNeedlesAreFlipped) {
  TriMesh m;
  std::vector<TriMesh::VertexHandle> bottom, top;
  for (int i = 0; i <= 10; ++i) bottom.push_back(m.add_vertex({0.1 * i, 0, 0}));
  for (int i = 0; i <= 10; ++i) top.push_back(m.add_vertex({0.1 * i, 0.1, 0}));
  // Fan from bottom[0] over the top row, then from top[10] over the bottom row.
  for (int i = 0; i < 10; ++i) m.add_face(bottom[0], top[i + 1], top[i]);
  for (int i = 0; i < 10; ++i) m.add_face(bottom[i], bottom[i + 1], top[10]);
  auto smallest = [&] {
    double s = std::numbers::pi;
    for (auto f : m.faces()) {
      std::vector<TriMesh::Point> p;
      for (auto h : m.fv_range(f)) p.push_back(m.point(h));
      for (int k = 0; k < 3; ++k) {
        const auto u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
        s = std::min(s, std::atan2(OpenMesh::cross(u, w).norm(), OpenMesh::dot(u, w)));
      }
    }
    return s;
  };
  const double before = smallest(), area_before = area(m);
  const auto s = medial::refine_edges(m, 10.0, kMidpoint);
  EXPECT_EQ(s.splits, 0u);
  EXPECT_GT(s.flips, 0u);
  EXPECT_GT(smallest(), 2.0 * before);
  EXPECT_NEAR(area(m), area_before, 1e-12);
}

}  // namespace
