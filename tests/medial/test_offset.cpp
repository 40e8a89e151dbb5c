// Offsets (medial::offset, medial::shell) against independent answers: analytic offsets of a
// box, a point and a sphere, brute-force signed distances to the input triangles, and the
// mesh validators of tests/common (closed, manifold, oriented, no self-intersection, volume,
// normals, creases).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include "common/fixtures.h"
#include "common/mesh_validators.h"
#include "medial/offset.h"
#include "shapes/shapes.h"
#include "voronoi/defects.h"
#include "voronoi/geometry.h"
#include "voronoi/nearest.h"
#include "voronoi/read_scene.h"
#include "voronoi/scene.h"
#include "voronoi/sites.h"
#include "voronoi/solid_union.h"
#include "voronoi/winding_number.h"

namespace {

using Eigen::Vector3d;
using voronoi::Scene;
using voronoi::Vec3;
using vorotet_test::check_dihedral_angles;
using vorotet_test::check_distance;
using vorotet_test::check_plane_normals;
using vorotet_test::check_self_intersections;
using vorotet_test::check_topology;
using vorotet_test::check_volume;

/// Distance to the input triangles by brute force (no part of the engine), signed (negative
/// inside) by the brute-force winding number, or for a convex solid by its faces' planes
/// (outside iff in front of one: the same sign at a fraction of the cost), or unsigned.
enum class Sign { kNone, kWindingNumber, kConvex };
class BruteSignedDistance {
 public:
  BruteSignedDistance(const Scene& scene, Sign sign) : scene_(scene), sites_(scene), sign_(sign) {}
  double operator()(const Vector3d& p) const {
    double best = std::numeric_limits<double>::infinity();
    bool in_front = false;
    for (const auto& t : scene_.triangles) {
      const Vec3& a = scene_.vertices[t[0]];
      const Vec3& b = scene_.vertices[t[1]];
      const Vec3& c = scene_.vertices[t[2]];
      best = std::min(best, voronoi::closest_on_triangle(p, a, b, c).sq_distance);
      if (sign_ == Sign::kConvex && !in_front) in_front = (b - a).cross(c - a).dot(p - a) > 0.0;
    }
    const double d = std::sqrt(best);
    switch (sign_) {
      case Sign::kNone:
        return d;
      case Sign::kConvex:
        return in_front ? d : -d;
      case Sign::kWindingNumber:
        break;
    }
    return voronoi::winding_number_brute_force(sites_, p) >= 0.5 ? -d : d;
  }

 private:
  const Scene& scene_;
  voronoi::SiteSet sites_;
  Sign sign_;
};

/// Signed distance to the box [lo, hi] (analytic).
double box_distance(const Vector3d& lo, const Vector3d& hi, const Vector3d& p) {
  const Vector3d q = (p - 0.5 * (lo + hi)).cwiseAbs() - 0.5 * (hi - lo);
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

/// The checks every offset must pass: closed, 2-manifold, consistently oriented, no degenerate
/// face, no self-intersection, positive volume.
void expect_valid_solid(const medial::OffsetResult& r, const std::string& what) {
  ASSERT_TRUE(r.error.ok()) << what << ": " << r.error.describe();
  EXPECT_EQ(r.stats.rejected, 0u) << what;
  const auto topo = check_topology(r.mesh);
  EXPECT_TRUE(topo.valid_closed_manifold()) << what << ": " << topo.summary();
  const auto si = check_self_intersections(r.mesh);
  EXPECT_TRUE(si.ok()) << what << ": " << si.intersecting_pairs << " intersecting pairs, "
                       << si.degenerate_faces << " degenerate; "
                       << (si.examples.empty() ? std::string() : si.examples.front());
  EXPECT_GT(check_volume(r.mesh).volume, 0.0) << what;
}

TEST(Offset, CubeInwardIsACubeWithExactCreases) {
  const Vector3d lo(0, 0, 0), hi(1, 1, 1);
  const Scene cube = vorotet_shapes::box(lo, hi);
  const double L = cube.diagonal(), r = -0.2;
  const medial::OffsetResult res = medial::offset(cube, r);
  expect_valid_solid(res, "cube inward");
  EXPECT_FALSE(res.stats.tube);
  EXPECT_EQ(res.stats.fallback_cells, 0u);
  const Vector3d ilo(0.2, 0.2, 0.2), ihi(0.8, 0.8, 0.8);
  auto inner = [&](const Vector3d& p) { return box_distance(ilo, ihi, p); };
  // Every vertex on the smaller cube, every face in one of its planes.
  const auto dist = check_distance(res.mesh, inner, 0.0, L);
  EXPECT_LE(dist.max_vertex_error, 1e-9);
  EXPECT_LE(dist.max_sample_error, 1e-9);
  EXPECT_NEAR(check_volume(res.mesh).volume, 0.6 * 0.6 * 0.6, 1e-9);
  std::vector<vorotet_test::ExpectedPlane> planes;
  for (int k = 0; k < 3; ++k) {
    Vector3d n = Vector3d::Zero();
    n[k] = 1.0;
    planes.push_back({n, 0.8});
    planes.push_back({-n, -0.2});
  }
  const auto normals = check_plane_normals(res.mesh, planes, 1e-9 * L);
  EXPECT_EQ(normals.unmatched_faces, 0u);
  EXPECT_LE(normals.max_angle_deg, 1.0);
  // The sharp edges are the true edges: both ends on two of the cube's planes, and together
  // they cover the 12 edges' length.
  const auto soup = vorotet_test::to_soup(res.mesh);
  const auto dihedral = check_dihedral_angles(soup, 45.0);
  double length = 0.0;
  for (const auto& e : dihedral.sharp) {
    for (std::uint32_t v : e) {
      const Vector3d& p = soup.vertices[v];
      int on = 0;
      for (int k = 0; k < 3; ++k) {
        on += std::abs(p[k] - 0.2) <= 1e-9 * L || std::abs(p[k] - 0.8) <= 1e-9 * L;
      }
      EXPECT_GE(on, 2) << "sharp-edge vertex off the cube's edges: " << p.transpose();
    }
    length += (soup.vertices[e[0]] - soup.vertices[e[1]]).norm();
  }
  EXPECT_NEAR(length, 12 * 0.6, 1e-9);
  EXPECT_EQ(dihedral.concave_sharp_edges, 0u);
}

// Planar regions carry no inner vertices: a 30 x 20 x 20 block at -2, tried as a new user
// would (its grid is not aligned with the block, 620 fallback cells), is the inner box's 12
// triangles on its 8 exact corners, none thinner than 30 deg (668 triangles, 46% of them
// under 5 deg, before the flat regions were re-triangulated).
TEST(Offset, BoxInwardIsTwelveTriangles) {
  const Scene block = vorotet_shapes::box(Vector3d(0, 0, 0), Vector3d(30, 20, 20));
  const double L = block.diagonal();
  const medial::OffsetResult res = medial::offset(block, -2.0);
  expect_valid_solid(res, "block inward");
  EXPECT_EQ(res.mesh.n_faces(), 12u);
  EXPECT_EQ(res.mesh.n_vertices(), 8u);
  const Vector3d lo(2, 2, 2), hi(28, 18, 18);
  for (auto v : res.mesh.vertices()) {
    const auto& p = res.mesh.point(v);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::min(std::abs(p[k] - lo[k]), std::abs(p[k] - hi[k])), 1e-9 * L);
    }
  }
  EXPECT_NEAR(check_volume(res.mesh).volume, 26.0 * 16.0 * 16.0, 1e-9 * 26 * 16 * 16);
  const auto soup = vorotet_test::to_soup(res.mesh);
  for (const auto& f : soup.faces) {
    const Vector3d a = soup.vertices[f[0]], b = soup.vertices[f[1]], c = soup.vertices[f[2]];
    for (const auto& [p, q, r] : {std::tuple{a, b, c}, {b, c, a}, {c, a, b}}) {
      const double angle = std::acos((q - p).normalized().dot((r - p).normalized()));
      EXPECT_GE(angle * 180.0 / std::acos(-1.0), 30.0);
    }
  }
}

TEST(Offset, CubeOutwardIsARoundedBoxWithoutCreases) {
  const Vector3d lo(0, 0, 0), hi(1, 1, 1);
  const Scene cube = vorotet_shapes::box(lo, hi);
  const double L = cube.diagonal(), r = 0.1;
  medial::OffsetOptions opt;
  const medial::OffsetResult res = medial::offset(cube, r, opt);
  expect_valid_solid(res, "cube outward");
  auto d = [&](const Vector3d& p) { return box_distance(lo, hi, p); };
  const auto dist = check_distance(res.mesh, d, r, L);
  EXPECT_LE(dist.max_vertex_error, 1e-9);
  EXPECT_LE(dist.max_sample_error, opt.tolerance);
  // Chords of a convex surface lie inside it.
  EXPECT_LE(dist.max_sample_signed, 1e-9);
  // Volume of the rounded box: cube + 6 slabs + 12 quarter cylinders + 8 eighth spheres.
  const double pi = std::acos(-1.0);
  const double exact = 1.0 + 6 * r + 3 * pi * r * r + 4.0 / 3.0 * pi * r * r * r;
  EXPECT_NEAR(check_volume(res.mesh).volume, exact, 0.01 * exact);
  EXPECT_LT(check_volume(res.mesh).volume, exact);
  // No crease: the cube's edges (90 degrees) are rounded off. Chords of length h on the
  // radius-r cylinders and spheres bend by about h / r between neighbours; with the cells the
  // tolerance asks for (h^2 / 8r = tol L) that is about 2 sqrt(8 tol L / r) ~ 42 degrees here,
  // more on the slivers marching tetrahedra leaves; a kept edge would be 90.
  const auto dihedral = check_dihedral_angles(res.mesh, 75.0);
  EXPECT_EQ(dihedral.sharp_edges, 0u) << "max dihedral " << dihedral.max_angle_deg;
}

TEST(Offset, PointIsASphere) {
  // A tiny triangle: its offset at a distance 1e4 times its size is a sphere to 1e-8 L.
  const Scene tri =
      vorotet_shapes::make_scene({Vec3(0, 0, 0), Vec3(1e-5, 0, 0), Vec3(0, 1e-5, 0)}, {{0, 1, 2}});
  const double r = 0.1;
  medial::OffsetOptions opt;
  opt.tolerance = 1e-3 * r / tri.diagonal();  // 1e-3 of the sphere's radius
  const medial::OffsetResult res = medial::offset(tri, r, opt);
  ASSERT_TRUE(res.error.ok()) << res.error.describe();
  EXPECT_TRUE(res.stats.tube);
  expect_valid_solid(res, "tube of a tiny triangle");
  const BruteSignedDistance d(tri, Sign::kNone);
  const auto dist = check_distance(res.mesh, std::cref(d), r, 2 * r);
  EXPECT_LE(dist.max_vertex_error, 1e-9);
}

TEST(Offset, SphereOffsetsToALargerSphere) {
  const double R0 = 1.0, r = 0.25;
  const Scene s = vorotet_shapes::uv_sphere(Vec3::Zero(), R0, 8, 16);
  const double L = s.diagonal();
  medial::OffsetOptions opt;
  const medial::OffsetResult res = medial::offset(s, r, opt);
  expect_valid_solid(res, "sphere outward");
  // Against the input triangles (exact) and against the sphere R0 + r (within the input's own
  // chord error, at most 1 - cos(pi / 8) of R0).
  const BruteSignedDistance d(s, Sign::kConvex);  // the uv sphere is convex
  vorotet_test::DistanceOptions coarse;
  coarse.grid = 2;  // corners, edge midpoints and the grid points: the brute force is the cost
  const auto exact = check_distance(res.mesh, std::cref(d), r, L, coarse);
  EXPECT_LE(exact.max_vertex_error, 1e-9);
  EXPECT_LE(exact.max_sample_error, opt.tolerance);
  const double chord = R0 * (1.0 - std::cos(std::acos(-1.0) / 8));
  auto sphere = [&](const Vector3d& p) { return p.norm(); };
  const auto round = check_distance(res.mesh, sphere, R0 + r, L);
  EXPECT_LE(round.max_vertex_error, chord / L + 1e-9);
  EXPECT_LE(round.max_sample_error, chord / L + opt.tolerance);
  // The simplification (on by default) spends half the tolerance on curved parts too: the
  // grid's own triangles are many more, and both are within the tolerance.
  medial::OffsetOptions raw = opt;
  raw.simplify = false;
  const medial::OffsetResult grid = medial::offset(s, r, raw);
  expect_valid_solid(grid, "sphere outward, not simplified");
  EXPECT_GE(grid.mesh.n_faces(), 3 * res.mesh.n_faces());
  EXPECT_EQ(grid.stats.triangles_before_simplify, res.stats.triangles_before_simplify);
  EXPECT_LE(check_distance(grid.mesh, std::cref(d), r, L, coarse).max_sample_error, opt.tolerance);
}

TEST(Offset, LBracketOutwardHasACreaseAlongTheConcaveEdge) {
  const auto rr = voronoi::read_scene(std::vector<std::string>{VOROTET_DATA "/l_bracket.off"});
  ASSERT_TRUE(rr.error.ok()) << rr.error.describe();
  const Scene& s = rr.scene;
  const double L = s.diagonal(), r = 0.25;
  medial::OffsetOptions opt;
  const medial::OffsetResult res = medial::offset(s, r, opt);
  expect_valid_solid(res, "l_bracket outward");
  const BruteSignedDistance d(s, Sign::kWindingNumber);
  const auto dist = check_distance(res.mesh, std::cref(d), r, L);
  EXPECT_LE(dist.max_vertex_error, 1e-9);
  EXPECT_LE(dist.max_sample_error, opt.tolerance);
  // The concave edge x = z = 1 (y in [0, 2]) offsets to the crease x = z = 1 + r: the sharp
  // edges near that line lie on it and cover it. (Beyond the end caps the crease goes on
  // between the cap edges' cylinders, off the line.)
  const auto soup = vorotet_test::to_soup(res.mesh);
  const auto dihedral = check_dihedral_angles(soup, 45.0);
  double length = 0.0;
  for (const auto& e : dihedral.sharp) {
    const Vector3d& a = soup.vertices[e[0]];
    const Vector3d& b = soup.vertices[e[1]];
    const Vector3d m = 0.5 * (a + b);
    if (std::abs(m[0] - (1 + r)) > 0.05 || std::abs(m[2] - (1 + r)) > 0.05) continue;
    if (m[1] < 0.0 || m[1] > 2.0) continue;
    for (const Vector3d* p : {&a, &b}) {
      if ((*p)[1] < 0.0 || (*p)[1] > 2.0) continue;  // where the crease bends off the line
      EXPECT_NEAR((*p)[0], 1 + r, 1e-9 * L) << p->transpose();
      EXPECT_NEAR((*p)[2], 1 + r, 1e-9 * L) << p->transpose();
    }
    length += (a - b).norm();
  }
  // Near the ends, where the crease meets the caps' edges, a cell can cut it (fallback).
  EXPECT_GE(length, 1.99);
  EXPECT_LE(length, 2.0 + 0.05);
}

TEST(Offset, LBracketInward) {
  const auto rr = voronoi::read_scene(std::vector<std::string>{VOROTET_DATA "/l_bracket.off"});
  ASSERT_TRUE(rr.error.ok());
  const Scene& s = rr.scene;
  const double L = s.diagonal(), r = -0.2;
  const medial::OffsetResult res = medial::offset(s, r);
  expect_valid_solid(res, "l_bracket inward");
  const BruteSignedDistance d(s, Sign::kWindingNumber);
  const auto dist = check_distance(res.mesh, std::cref(d), r, L);
  EXPECT_LE(dist.max_vertex_error, 1e-9);
  EXPECT_LE(dist.max_sample_error, 1e-3) << "at " << dist.worst_sample.transpose();
}

TEST(Offset, OpenSurfaceGetsATube) {
  const Scene grid = vorotet_shapes::open_grid(3, 1.0);
  const double L = grid.diagonal(), r = 0.1;
  const medial::OffsetResult res = medial::offset(grid, r);
  expect_valid_solid(res, "tube around an open grid");
  EXPECT_TRUE(res.stats.tube);
  const BruteSignedDistance d(grid, Sign::kNone);
  const auto dist = check_distance(res.mesh, std::cref(d), r, L);
  EXPECT_LE(dist.max_vertex_error, 1e-9);
  EXPECT_LE(dist.max_sample_error, 1e-3);
  // Inward offsets need an inside.
  const medial::OffsetResult bad = medial::offset(grid, -r);
  EXPECT_EQ(bad.error.status, voronoi::Status::kInvalidArgument);
}

TEST(Offset, InwardOffsetSplitsAndOutwardMerges) {
  // Two boxes joined by a thin neck: the inward offset at more than the neck's half-width
  // splits into two components; two separate boxes closer than 2r merge outward.
  const Scene two =
      vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1)),
                               vorotet_shapes::box(Vec3(1.1, 0, 0), Vec3(2.1, 1, 1))});
  medial::OffsetOptions opt;
  opt.tolerance = 2e-3;  // keeps the test fast; the bounds below use it
  const medial::OffsetResult merged = medial::offset(two, 0.1, opt);
  expect_valid_solid(merged, "two boxes outward");
  EXPECT_EQ(check_topology(merged.mesh).components.size(), 1u);
  const medial::OffsetResult apart = medial::offset(two, -0.1, opt);
  expect_valid_solid(apart, "two boxes inward");
  EXPECT_EQ(check_topology(apart.mesh).components.size(), 2u);
  // Where a tet edge cuts a crease's tip the crease is cut by a chord (counted as fallback):
  // the volume is exact up to those chords.
  EXPECT_NEAR(check_volume(apart.mesh).volume, 2 * 0.8 * 0.8 * 0.8, 1e-3);
  auto boxes = [](const Vector3d& p) {
    return std::min(box_distance(Vector3d(0, 0, 0), Vector3d(1, 1, 1), p),
                    box_distance(Vector3d(1.1, 0, 0), Vector3d(2.1, 1, 1), p));
  };
  const double L = two.diagonal();
  for (const auto* res : {&merged, &apart}) {
    const auto dist = check_distance(res->mesh, boxes, res == &merged ? 0.1 : -0.1, L);
    EXPECT_LE(dist.max_vertex_error, 1e-9);
    EXPECT_LE(dist.max_sample_error, opt.tolerance) << "at " << dist.worst_sample.transpose();
  }
}

/// Signed distance to the union of the boxes [lo1, hi1] and [lo2, hi2] (analytic): outside
/// both, the nearer box's distance; inside, minus the distance to the region outside both,
/// which is the union of the 36 intersections of an outer half-space of one box (x_k <= lo_k or
/// x_k >= hi_k) with one of the other, each at an exact distance.
double union_distance(const Vector3d& lo1, const Vector3d& hi1, const Vector3d& lo2,
                      const Vector3d& hi2, const Vector3d& p) {
  const double outside = std::min(box_distance(lo1, hi1, p), box_distance(lo2, hi2, p));
  if (outside >= 0.0) return outside;
  struct Half {
    int axis;
    int dir;  // -1: x <= c, +1: x >= c
    double c;
  };
  auto halves = [](const Vector3d& lo, const Vector3d& hi) {
    std::vector<Half> h;
    for (int k = 0; k < 3; ++k) h.insert(h.end(), {{k, -1, lo[k]}, {k, +1, hi[k]}});
    return h;
  };
  auto gap = [&](const Half& h) {  // distance from p to the half-space
    return std::max(0.0, h.dir > 0 ? h.c - p[h.axis] : p[h.axis] - h.c);
  };
  double best = std::numeric_limits<double>::infinity();
  for (const Half& a : halves(lo1, hi1)) {
    for (const Half& b : halves(lo2, hi2)) {
      double d;
      if (a.axis != b.axis) {
        d = std::hypot(gap(a), gap(b));
      } else if (a.dir == b.dir) {
        d = std::max(gap(a), gap(b));
      } else {  // lower <= x <= upper
        const double upper = a.dir < 0 ? a.c : b.c, lower = a.dir < 0 ? b.c : a.c;
        if (lower > upper) continue;
        d = std::max({0.0, lower - p[a.axis], p[a.axis] - upper});
      }
      best = std::min(best, d);
    }
  }
  return -best;
}

TEST(Offset, OverlappingSolidsAreOneUnion) {
  // Two boxes that overlap, as two objects: the offsets are the union's (its inward offset one
  // piece, not wrapped around the walls each box has inside the other). Checked against the
  // union's analytic signed distance.
  const Vector3d lo1(0, 0, 0), hi1(1, 1, 1), lo2(0.6, 0.3, 0.2), hi2(1.5, 0.8, 1.3);
  const Scene two =
      vorotet_shapes::combine({vorotet_shapes::box(lo1, hi1), vorotet_shapes::box(lo2, hi2)});
  ASSERT_EQ(two.objects.size(), 2u);
  medial::OffsetOptions opt;
  opt.tolerance = 2e-3;
  const double L = two.diagonal();
  auto sd = [&](const Vector3d& p) { return union_distance(lo1, hi1, lo2, hi2, p); };
  for (const double r : {0.1, -0.1}) {
    const medial::OffsetResult res = medial::offset(two, r, opt);
    expect_valid_solid(res, r > 0 ? "union outward" : "union inward");
    EXPECT_EQ(res.stats.merged_objects, 2u);
    EXPECT_EQ(check_topology(res.mesh).components.size(), 1u) << "r " << r;
    const auto dist = check_distance(res.mesh, sd, r, L);
    EXPECT_LE(dist.max_vertex_error, 1e-9) << "r " << r << " at "
                                           << "vertex " << dist.worst_vertex;
    EXPECT_LE(dist.max_sample_error, opt.tolerance) << "r " << r;
  }
  // The shell's outer surface is the union's too: its volume is the union's minus the inner
  // offset's (each box's part inside the other counted once).
  const medial::OffsetResult shell = medial::shell(two, 0.1, opt);
  ASSERT_TRUE(shell.error.ok()) << shell.error.describe();
  EXPECT_TRUE(check_topology(shell.mesh).valid_closed_manifold());
  const double box_union = 1.0 + 0.9 * 0.5 * 1.1 - 0.4 * 0.5 * 0.8;
  const medial::OffsetResult inner = medial::offset(two, -0.1, opt);
  EXPECT_NEAR(check_volume(shell.mesh).volume, box_union - check_volume(inner.mesh).volume, 1e-9);
}

TEST(Offset, OverlappingSolidsAsGivenTakeTheirSidesFromTheWindingNumber) {
  // The same boxes kept as given: the input intersects itself, so sides come from the winding
  // number (cached per grid corner, and inferred from a cell's corner when the two points'
  // distance balls cover the segment between them). Checked against brute force: the distance
  // to every triangle and the brute-force winding number, in both directions; outward also
  // against the union's analytic distance (outside both boxes it is the nearer box's).
  const Vector3d lo1(0, 0, 0), hi1(1, 1, 1), lo2(0.6, 0.3, 0.2), hi2(1.5, 0.8, 1.3);
  const Scene two =
      vorotet_shapes::combine({vorotet_shapes::box(lo1, hi1), vorotet_shapes::box(lo2, hi2)});
  const voronoi::SiteSet sites(two);
  ASSERT_EQ(voronoi::analyze_defects(two, sites).sign_method, voronoi::SignMethod::kWindingNumber);
  medial::OffsetOptions opt;
  opt.tolerance = 2e-3;
  opt.merge_overlapping = false;
  const double L = two.diagonal();
  const BruteSignedDistance brute(two, Sign::kWindingNumber);
  for (const double r : {0.1, -0.1}) {
    const medial::OffsetResult res = medial::offset(two, r, opt);
    expect_valid_solid(res, r > 0 ? "overlapping boxes outward" : "overlapping boxes inward");
    EXPECT_EQ(res.stats.merged_objects, 0u);
    const auto dist = check_distance(res.mesh, brute, r, L);
    EXPECT_LE(dist.max_vertex_error, 1e-9) << "r " << r;
    EXPECT_LE(dist.max_sample_error, opt.tolerance)
        << "r " << r << " at " << dist.worst_sample.transpose();
  }
  auto sd = [&](const Vector3d& p) { return union_distance(lo1, hi1, lo2, hi2, p); };
  const medial::OffsetResult out = medial::offset(two, 0.1, opt);
  const auto dist = check_distance(out.mesh, sd, 0.1, L);
  EXPECT_LE(dist.max_vertex_error, 1e-9);
  EXPECT_LE(dist.max_sample_error, opt.tolerance);
  EXPECT_EQ(check_topology(out.mesh).components.size(), 1u);
}

TEST(Offset, HollowBoxKeepsItsVoid) {
  // A box with an inner void (inner surface inward-facing): the outward offset grows the outer
  // surface and shrinks the void; the void stays a negative-volume component.
  Scene outer = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(3, 3, 3));
  Scene inner = vorotet_shapes::box(Vec3(1, 1, 1), Vec3(2, 2, 2));
  for (auto& t : inner.triangles) std::swap(t[1], t[2]);
  const Scene hollow = vorotet_shapes::combine({outer, inner});
  medial::OffsetOptions opt;
  opt.tolerance = 4e-3;
  const medial::OffsetResult res = medial::offset(hollow, 0.2, opt);
  expect_valid_solid(res, "hollow box outward");
  const auto vol = check_volume(res.mesh);
  EXPECT_EQ(vol.negative_components, 1u);
  EXPECT_EQ(vol.positive_components, 1u);
}

TEST(Offset, ShellIsPartMinusInwardOffset) {
  const Scene cube = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const medial::OffsetResult res = medial::shell(cube, 0.1);
  ASSERT_TRUE(res.error.ok()) << res.error.describe();
  const auto topo = check_topology(res.mesh);
  EXPECT_TRUE(topo.valid_closed_manifold()) << topo.summary();
  EXPECT_EQ(topo.components.size(), 2u);
  EXPECT_TRUE(check_self_intersections(res.mesh).ok());
  EXPECT_NEAR(check_volume(res.mesh).volume, 1.0 - 0.8 * 0.8 * 0.8, 1e-9);
  EXPECT_EQ(medial::shell(cube, -0.1).error.status, voronoi::Status::kInvalidArgument);
}

TEST(Offset, SameBytesForAnyThreadCount) {
  const auto rr = voronoi::read_scene(std::vector<std::string>{VOROTET_DATA "/l_bracket.off"});
  ASSERT_TRUE(rr.error.ok());
  medial::OffsetOptions one, two;
  one.threads = 1;
  two.threads = 2;
  one.tolerance = two.tolerance = 4e-3;
  const auto a = vorotet_test::to_soup(medial::offset(rr.scene, 0.2, one).mesh);
  const auto b = vorotet_test::to_soup(medial::offset(rr.scene, 0.2, two).mesh);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.faces, b.faces);
  for (std::size_t i = 0; i < a.vertices.size(); ++i) ASSERT_EQ(a.vertices[i], b.vertices[i]);
}

// The same on the winding-number path (overlapping boxes kept as given: self-intersecting),
// where sides are cached per corner and inferred between nearby points.
TEST(Offset, WindingNumberSidesSameBytesForAnyThreadCount) {
  const Scene two =
      vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1)),
                               vorotet_shapes::box(Vec3(0.6, 0.3, 0.2), Vec3(1.5, 0.8, 1.3))});
  medial::OffsetOptions one, two_threads;
  one.threads = 1;
  two_threads.threads = 2;
  one.tolerance = two_threads.tolerance = 4e-3;
  one.merge_overlapping = two_threads.merge_overlapping = false;
  for (double r : {0.1, -0.1}) {
    const auto a = vorotet_test::to_soup(medial::offset(two, r, one).mesh);
    const auto b = vorotet_test::to_soup(medial::offset(two, r, two_threads).mesh);
    ASSERT_GT(a.faces.size(), 0u);
    ASSERT_EQ(a.faces, b.faces) << r;
    ASSERT_EQ(a.vertices, b.vertices) << r;
  }
}

/// Offsets of CGAL demo meshes at 1% and 5% of L, outward and inward: valid solids, vertices at
/// the exact distance (exact nearest query), faces within the tolerance except where a cell
/// cut a crease (fallback cells; bounded by their size, a few tolerances).
/// Faces turned over: the face normal more than 90 degrees from the exact offset normal at the
/// centroid, sign(d) (c - closest) (zero-area faces and centroids on the input skipped).
std::size_t turned_over(const medial::TriMesh& mesh, const voronoi::NearestQuery& query) {
  std::size_t count = 0;
  for (auto f : mesh.faces()) {
    std::array<Vector3d, 3> p;
    int k = 0;
    for (auto v : mesh.fv_range(f)) {
      const auto& q = mesh.point(v);
      p[k++] = Vector3d(q[0], q[1], q[2]);
    }
    const Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const Vector3d c = (p[0] + p[1] + p[2]) / 3.0;
    const voronoi::Nearest near = query.nearest(c);
    const Vector3d g = (near.signed_distance < 0.0 ? -1.0 : 1.0) * (c - near.closest);
    if (n.squaredNorm() > 0.0 && g.squaredNorm() > 0.0 && n.dot(g) < 0.0) ++count;
  }
  return count;
}

/// The offset of `s` at f L checked against the exact distance (`query`): a valid solid, vertices
/// exact, samples within 4 tolerances, at most `max_turned_over` faces turned over (turned_over).
/// An empty inward offset passes when no lattice point is deeper than |r|. Returns its triangles.
std::size_t check_offset(const Scene& s, const voronoi::NearestQuery& query,
                         const std::string& path, double f, double tolerance,
                         std::size_t max_turned_over) {
  const double L = s.diagonal();
  auto d = [&](const Vector3d& p) { return query.nearest(p).signed_distance; };
  medial::OffsetOptions opt;
  opt.tolerance = tolerance;
  const medial::OffsetResult res = medial::offset(s, f * L, opt);
  const std::string what = path + " at " + std::to_string(f) + " L";
  if (res.error.ok() && res.mesh.n_faces() == 0 && f < 0.0) {
    // An empty inward offset: the part is thinner than 2|r| everywhere. No point of a 40^3
    // lattice over the bbox may be deeper than |r|.
    const Eigen::AlignedBox3d box = s.bbox();
    double deepest = 0.0;
    for (int i = 0; i <= 40; ++i) {
      for (int j = 0; j <= 40; ++j) {
        for (int k = 0; k <= 40; ++k) {
          const Vector3d t = Vector3d(i, j, k) / 40.0;
          deepest = std::min(deepest, d(box.min() + t.cwiseProduct(box.sizes())));
        }
      }
    }
    EXPECT_GT(deepest, f * L) << what << ": empty, but a point is deeper than |r|";
    std::printf("%s: empty (deepest lattice point %.3g L)\n", what.c_str(), deepest / L);
    return 0;
  }
  expect_valid_solid(res, what);
  const auto dist = check_distance(res.mesh, d, f * L, L);
  EXPECT_LE(dist.max_vertex_error, 1e-9) << what;
  EXPECT_LE(dist.max_sample_error, 4 * tolerance) << what;
  const std::size_t over = turned_over(res.mesh, query);
  EXPECT_LE(over, max_turned_over) << what;
  std::printf(
      "%s: %zu triangles, %llu fallback cells, max sample error %.3g L (tolerance %.3g), "
      "%zu faces turned over\n",
      what.c_str(), static_cast<std::size_t>(res.mesh.n_faces()),
      static_cast<unsigned long long>(res.stats.fallback_cells), dist.max_sample_error, tolerance,
      over);
  return res.mesh.n_faces();
}

voronoi::NearestQuery exact_query(const voronoi::SiteSet& sites, const Scene& s) {
  return voronoi::NearestQuery(sites, voronoi::analyze_defects(s, sites).sign_method);
}

/// check_offset at +-1% and +-5% of L.
void check_scene(const Scene& s, const std::string& path, double tolerance,
                 std::size_t max_turned_over = std::numeric_limits<std::size_t>::max()) {
  const voronoi::SiteSet sites(s);
  const voronoi::NearestQuery query = exact_query(sites, s);
  for (double f : {0.01, 0.05, -0.01, -0.05})
    check_offset(s, query, path, f, tolerance, max_turned_over);
}

void check_demo(const std::string& path, double tolerance,
                std::size_t max_turned_over = std::numeric_limits<std::size_t>::max()) {
  const auto rr = voronoi::read_scene(std::vector<std::string>{path});
  ASSERT_TRUE(rr.error.ok()) << rr.error.describe();
  check_scene(rr.scene, path, tolerance, max_turned_over);
}

// Pockets: a piece of the offset inside a grid cell that none of the cell's samples see. Two
// unit boxes 1000 apart, outward at 1% of L (r ~ 10, base cells ~ L / 8): each box's rounded
// box lies inside cells whose corners are all farther than r (main before the pocket tests
// kept only one). A big cube and a small plate 0.2 thick far from it, inward by 0.099: the
// plate's offset is a sliver 0.002 thick inside cells much larger than it (main kept only the
// cube's). Every vertex at the exact distance, one component per solid.
TEST(Offset, SmallComponentsFarFromTheRestAreKept) {
  const Scene boxes =
      vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1)),
                               vorotet_shapes::box(Vec3(1000, 0, 0), Vec3(1001, 1, 1))});
  const Scene plate =
      vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(100, 100, 100)),
                               vorotet_shapes::box(Vec3(150, 20, 30), Vec3(153, 23, 30.2))});
  for (const auto& [scene, r] : {std::pair{&boxes, 0.01 * boxes.diagonal()}, {&plate, -0.099}}) {
    const std::string what = "r " + std::to_string(r);
    const medial::OffsetResult res = medial::offset(*scene, r);
    expect_valid_solid(res, what);
    EXPECT_EQ(check_topology(res.mesh).components.size(), 2u) << what;
    const voronoi::SiteSet sites(*scene);
    const voronoi::NearestQuery query = exact_query(sites, *scene);
    const double L = scene->diagonal();
    const auto dist = check_distance(
        res.mesh, [&](const Vector3d& p) { return query.nearest(p).signed_distance; }, r, L);
    EXPECT_LE(dist.max_vertex_error, 1e-9) << what;
  }
}

TEST(Offset, DemoMeshStar) {
  const auto paths = vorotet_test::demo_meshes({"star"});
  if (paths.empty()) GTEST_SKIP() << "CGAL demo meshes not unpacked (scripts/setup.sh)";
  check_demo(paths[0], 4e-3, 0);  // no face turned over (5 at -1% and 2 at -5% before session 10)
}

// CAD meshes with creases meeting at many angles (part, dragknob): every offset valid, vertices
// exact, samples within 4 tolerances, no face turned over (before folds were refined, session
// 10: 1, 1, 8, 3 on part and 0, 0, 21, 1 on dragknob at +1%, +5%, -1%, -5%). CI runs this in
// Release only (label `release`).
TEST(OffsetRelease, PartAndDragknob) {
  const auto paths = vorotet_test::demo_meshes({"part", "dragknob"});
  if (paths.empty()) GTEST_SKIP() << "CGAL demo meshes not unpacked (scripts/setup.sh)";
  for (const auto& p : paths) check_demo(p, 1e-3, 0);
}

// No face turned over on any of these offsets (session 11: pipe -1% 1, armadillo +1% 1, -1% 3,
// bracket -1% 3, flange +1% 1, -1% 1).
TEST(OffsetSlow, DemoMeshes) {
  for (const auto& p : vorotet_test::demo_meshes({"pipe", "fandisk", "armadillo"})) {
    check_demo(p, 1e-3, 0);
  }
}

// The benchmarks' generated CAD-like parts (tests/shapes/shapes.h): many holes and fillets.
TEST(OffsetSlow, BenchmarkParts) {
  check_scene(vorotet_shapes::bracket(), "bracket", 1e-3, 0);
  check_scene(vorotet_shapes::flange(), "flange", 1e-3, 0);
}

// The two ways a face turned over on the benchmark parts, each at the offset that showed it:
// bracket -1%, where the simplification made faces along a crease (two or three crease points)
// on the wrong side of it, and flange +1%, where a leaf on one edge's cylinder fanned its quad
// across a corner that lay almost on the diagonal. Both valid, exact, and none turned over.
TEST(OffsetRelease, NoFaceTurnedOverOnBenchmarkParts) {
  for (const auto& [scene, name, f] : {std::tuple{vorotet_shapes::bracket(), "bracket", -0.01},
                                       std::tuple{vorotet_shapes::flange(), "flange", 0.01}}) {
    const voronoi::SiteSet sites(scene);
    EXPECT_GT(check_offset(scene, exact_query(sites, scene), name, f, 1e-3, 0), 0u) << name;
  }
}

/// The scene with each edge-connected component oriented consistently (breadth-first over
/// shared edges) and outward (positive signed volume): the tests' own answer, no engine code.
/// For closed, manifold inputs without nested shells.
Scene oriented_copy(const Scene& s) {
  Scene out = s;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edges;
  for (std::uint32_t t = 0; t < s.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      edges[std::minmax(s.triangles[t][k], s.triangles[t][(k + 1) % 3])].push_back(t);
    }
  }
  auto goes = [](const voronoi::Tri& t, std::uint32_t a, std::uint32_t b) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] == a && t[(k + 1) % 3] == b) return true;
    }
    return false;
  };
  std::vector<char> seen(s.triangles.size(), 0);
  for (std::uint32_t start = 0; start < s.triangles.size(); ++start) {
    if (seen[start]) continue;
    std::vector<std::uint32_t> component{start};
    seen[start] = 1;
    for (std::size_t i = 0; i < component.size(); ++i) {
      const voronoi::Tri t = out.triangles[component[i]];  // as oriented already
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = t[k], b = t[(k + 1) % 3];
        for (std::uint32_t u : edges[std::minmax(a, b)]) {
          if (seen[u]) continue;
          seen[u] = 1;
          if (goes(out.triangles[u], a, b)) std::swap(out.triangles[u][1], out.triangles[u][2]);
          component.push_back(u);
        }
      }
    }
    double volume = 0.0;
    for (std::uint32_t u : component) {
      const auto& t = out.triangles[u];
      volume += out.vertices[t[0]].dot(out.vertices[t[1]].cross(out.vertices[t[2]]));
    }
    if (volume < 0.0) {
      for (std::uint32_t u : component) std::swap(out.triangles[u][1], out.triangles[u][2]);
    }
  }
  return out;
}

/// Closed solids whose faces are not all oriented alike (CGAL's shuffled demo meshes; boeing)
/// at +-2%: each offset is the offset of the consistently oriented copy (the same bytes), a
/// valid solid with exact vertices against the copy's exact signed distance. Before the
/// orientation they had holes (11k-53k boundary edges) or ran past a minute.
void check_shuffled(const std::vector<std::string>& names) {
  const auto paths = vorotet_test::demo_meshes(names);
  if (paths.empty()) GTEST_SKIP() << "CGAL demo meshes not unpacked (scripts/setup.sh)";
  for (const auto& path : paths) {
    const auto rr = voronoi::read_scene(std::vector<std::string>{path});
    ASSERT_TRUE(rr.error.ok()) << rr.error.describe();
    const Scene& shuffled = rr.scene;
    const Scene copy = oriented_copy(shuffled);
    const voronoi::SiteSet sites(copy), shuffled_sites(shuffled);
    ASSERT_FALSE(voronoi::analyze_defects(shuffled, shuffled_sites).scene.consistently_oriented())
        << path;
    const voronoi::DefectReport defects = voronoi::analyze_defects(copy, sites);
    ASSERT_EQ(defects.sign_method, voronoi::SignMethod::kPseudonormal) << path;
    const voronoi::NearestQuery query(sites, defects.sign_method);
    for (double f : {0.02, -0.02}) {
      check_offset(shuffled, query, path, f, 1e-3, std::numeric_limits<std::size_t>::max());
      const medial::OffsetResult a = medial::offset(shuffled, f * shuffled.diagonal());
      const medial::OffsetResult b = medial::offset(copy, f * copy.diagonal());
      EXPECT_GT(a.stats.flipped_triangles, 0u) << path;
      EXPECT_EQ(b.stats.flipped_triangles, 0u) << path;
      const auto sa = vorotet_test::to_soup(a.mesh), sb = vorotet_test::to_soup(b.mesh);
      EXPECT_EQ(sa.faces, sb.faces) << path << " at " << f;
      EXPECT_EQ(sa.vertices, sb.vertices) << path << " at " << f;
    }
  }
}

TEST(Offset, ShuffledDemoMeshesOffsetLikeTheirOrientedCopies) {
  check_shuffled({"tet-shuffled", "cube-shuffled", "cube4-shuffled"});
}

TEST(OffsetRelease, ShuffledDemoMeshesOffsetLikeTheirOrientedCopies) {
  check_shuffled({"oblong-shuffled", "blobby-shuffled", "boeing"});
}

/// A pipe elbow of wall w = 3 offset inward by -(w/2 - e): the true offset is a thin tube of
/// wall 2e (empty at e = 0). The output is a valid solid (or empty), every vertex exact, and
/// non-empty while 2e is more than the tolerance. With e below the simplification's deviation
/// the simplified faces of one side crossed the other (103 pairs at e = 0.06, tolerance 4e-3 L,
/// before the simplification was checked and redone around them).
void check_elbow(const std::vector<double>& es, double tolerance) {
  const Scene elbow = vorotet_shapes::pipe_elbow(30.0, 10.0, 7.0, 12, 16);
  const double L = elbow.diagonal(), w = 3.0;
  const voronoi::SiteSet sites(elbow);
  const voronoi::NearestQuery query = exact_query(sites, elbow);
  auto d = [&](const Vector3d& p) { return query.nearest(p).signed_distance; };
  for (double e : es) {
    medial::OffsetOptions opt;
    opt.tolerance = tolerance;
    const double r = -(0.5 * w - e);
    const medial::OffsetResult res = medial::offset(elbow, r, opt);
    const std::string what = "elbow at -(w/2 - " + std::to_string(e) + ")";
    ASSERT_TRUE(res.error.ok()) << what << ": " << res.error.describe();
    std::printf("%s: %zu triangles, simplified %u more times\n", what.c_str(),
                static_cast<std::size_t>(res.mesh.n_faces()), res.stats.simplify_retries);
    if (2 * e > tolerance * L) {
      EXPECT_GT(res.mesh.n_faces(), 0u) << what;
    }
    if (res.mesh.n_faces() == 0) continue;
    expect_valid_solid(res, what);
    const auto dist = check_distance(res.mesh, d, r, L);
    EXPECT_LE(dist.max_vertex_error, 1e-9) << what;
  }
}

TEST(Offset, ElbowAtHalfItsWall) { check_elbow({0.0, 0.1}, 4e-3); }

TEST(OffsetRelease, ElbowNearHalfItsWall) { check_elbow({0.06}, 4e-3); }

/// Every closed CGAL demo mesh at +-2%: valid, exact, within 4 tolerances (the survey of the
/// offsets-validity issue; about 3 minutes).
TEST(OffsetSlow, EveryClosedDemoMesh) {
  namespace fs = std::filesystem;
  const fs::path dir = VOROTET_DATA "/cgal";
  if (!fs::exists(dir)) GTEST_SKIP() << "CGAL demo meshes not unpacked (scripts/setup.sh)";
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".off") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  std::size_t closed = 0;
  for (const auto& path : paths) {
    const auto rr = voronoi::read_scene(std::vector<std::string>{path});
    if (!rr.error.ok()) continue;
    const voronoi::SiteSet given(rr.scene);
    voronoi::DefectOptions fast;
    fast.check_self_intersections = false;
    const voronoi::Topology topo = voronoi::analyze_defects(rr.scene, given, fast).scene;
    if (!topo.closed()) continue;
    ++closed;
    // The reference signs: as given, or the oriented copy of a shuffled or inside-out mesh
    // (CGAL's beam).
    double volume = 0.0;
    for (const auto& t : rr.scene.triangles) {
      volume += rr.scene.vertices[t[0]].dot(rr.scene.vertices[t[1]].cross(rr.scene.vertices[t[2]]));
    }
    const bool as_given = topo.consistently_oriented() && volume > 0.0;
    Scene copy = as_given ? rr.scene : oriented_copy(rr.scene);
    // Overlapping shells (CGAL's bones) are offset as their union: so is the reference.
    voronoi::SolidUnionResult merged = voronoi::solid_union(copy);
    ASSERT_TRUE(merged.error.ok()) << path << ": " << merged.error.describe();
    if (merged.merged_objects > 0) copy = std::move(merged.scene);
    const voronoi::SiteSet sites(copy);
    const voronoi::NearestQuery query = exact_query(sites, copy);
    for (double f : {0.02, -0.02}) {
      check_offset(rr.scene, query, path, f, 1e-3, std::numeric_limits<std::size_t>::max());
    }
  }
  EXPECT_GE(closed, 80u);
}

// OffsetOptions::progress: rising fractions from 0 to 1; a false answer cancels (kCancelled,
// no mesh), in the grid (the first call) or in the extraction (past 0.6).
TEST(Offset, ProgressRisesAndCancels) {
  const auto rr = voronoi::read_scene(std::vector<std::string>{VOROTET_DATA "/l_bracket.off"});
  ASSERT_TRUE(rr.error.ok());
  medial::OffsetOptions opt;
  opt.tolerance = 4e-3;
  std::vector<double> seen;
  opt.progress = [&](double f) {
    seen.push_back(f);
    return true;
  };
  const medial::OffsetResult done = medial::offset(rr.scene, 0.2, opt);
  ASSERT_TRUE(done.error.ok());
  ASSERT_GE(seen.size(), 4u);
  EXPECT_EQ(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_TRUE(std::any_of(seen.begin(), seen.end(), [](double f) { return f > 0.0 && f < 0.6; }));
  for (double stop : {0.0, 0.6}) {
    opt.progress = [stop](double f) { return f < stop; };
    const medial::OffsetResult r = medial::offset(rr.scene, 0.2, opt);
    EXPECT_EQ(r.error.status, voronoi::Status::kCancelled) << stop;
    EXPECT_EQ(r.mesh.n_faces(), 0u) << stop;
  }
}

TEST(Offset, BadArguments) {
  const Scene cube = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  EXPECT_EQ(medial::offset(cube, 0.0).error.status, voronoi::Status::kInvalidArgument);
  EXPECT_EQ(medial::offset(cube, std::nan("")).error.status, voronoi::Status::kInvalidArgument);
  medial::OffsetOptions opt;
  opt.tolerance = 0.0;
  EXPECT_EQ(medial::offset(cube, 0.1, opt).error.status, voronoi::Status::kInvalidArgument);
}

}  // namespace
