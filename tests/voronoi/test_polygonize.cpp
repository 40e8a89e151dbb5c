// Polygonization of the Voronoi diagram of triangles (voronoi::voronoi_diagram / polygonize).
//
// Every test runs the shared validators (tests/common/voronoi_validators.h): corners of
// non-fallback sheets on their bisector with no site nearer (brute force), Voronoi-edge and
// -vertex points equidistant to their generators, sheets watertight in the sense of the diagram
// (a sheet boundary lies on a Voronoi edge, the domain box or the input), consistent orientation
// with normals from site a to site b. The analytic cases then check the shape against a closed
// form that does not use the library's distance code (mid-plane, paraboloid, hyperbolic
// paraboloid, the medial axis of a box and its exact areas from the 4D hull).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <cmath>
#include <map>
#include <memory>
#include <set>

#include <Eigen/Geometry>

#include "common/fixtures.h"
#include "common/voronoi_validators.h"
#include "medial/convex_medial_axis.h"
#include "shapes/shapes.h"
#include "voronoi/nearest.h"
#include "voronoi/polygonize.h"
#include "voronoi/read_scene.h"
#include "voronoi/winding_number.h"

using namespace voronoi;
using vorotet_test::DiagramOracle;
using vorotet_test::DiagramReport;

namespace {

// A scene, its sites and its diagram, kept together (SiteSet points into the scene's vertices).
struct Diagram {
  Diagram(Scene s, const VoronoiOptions& o, bool bvh = false)
      : scene(std::move(s)), sites(scene), options(o) {
    const auto t0 = std::chrono::steady_clock::now();
    voronoi::VoronoiResult r = voronoi_diagram(sites, options);
    EXPECT_TRUE(r.error.ok()) << r.error.describe();
    surface = std::move(r.surface);
    stats = r.stats;
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    oracle = std::make_unique<DiagramOracle>(sites, vorotet_test::grid_domain(sites, options),
                                             1e-9, bvh);
  }
  DiagramReport check() const { return vorotet_test::check_diagram(*oracle, surface); }
  double L() const { return oracle->L(); }

  Scene scene;
  SiteSet sites;
  VoronoiOptions options;
  VoronoiSurface surface;
  PolygonizeStats stats;
  double seconds = 0.0;
  std::unique_ptr<DiagramOracle> oracle;
};

VoronoiOptions opts(VoronoiFilter f, int resolution, int max_depth) {
  VoronoiOptions o;
  o.filter = f;
  o.resolution = resolution;
  o.max_depth = max_depth;
  o.polygonize.threads = 2;
  if (const char* e = std::getenv("VOROTET_POLY_DEPTH")) o.max_depth = std::atoi(e);
  return o;
}

// Diameter of the finest cells: base cube side / 2^(max_depth / 3), times sqrt(3).
double finest_cell(const Diagram& d) {
  const Eigen::AlignedBox3d box = vorotet_test::grid_domain(d.sites, d.options);
  const double side = (box.max() - box.min()).maxCoeff() / d.options.resolution;
  return std::sqrt(3.0) * side / std::pow(2.0, d.options.max_depth / 3);
}

std::string stats_line(const Diagram& d) {
  const auto& s = d.stats;
  return "cells " + std::to_string(s.cells) + " leaves " + std::to_string(s.leaves) +
         " surface " + std::to_string(s.surface_cells) + " canonical " +
         std::to_string(s.canonical_cells) + " fallback " + std::to_string(s.fallback_cells) +
         " failed face/cell solves " + std::to_string(s.failed_face_solves) + "/" +
         std::to_string(s.failed_cell_solves) + " triangles " + std::to_string(s.triangles) +
         " segments " + std::to_string(s.segments) + " vertices " + std::to_string(s.vertices) +
         " time " + std::to_string(d.seconds) + " s";
}

// The stats agree with the surface.
void expect_stats_consistent(const Diagram& d) {
  EXPECT_EQ(d.stats.triangles, d.surface.triangles.size());
  EXPECT_EQ(d.stats.segments, d.surface.segments.size());
  EXPECT_EQ(d.stats.vertices, d.surface.vertices.size());
  EXPECT_EQ(d.stats.canonical_cells + d.stats.fallback_cells, d.stats.surface_cells)
      << stats_line(d);
  EXPECT_LE(d.stats.surface_cells, d.stats.leaves);
  EXPECT_LE(d.stats.leaves, d.stats.cells);
  std::size_t fb = 0;
  for (const auto& t : d.surface.triangles) fb += t.fallback;
  if (d.stats.fallback_cells == 0) {
    EXPECT_EQ(fb, 0u) << "fallback triangles without fallback cells";
  }
}

// Validators 1-4 on the exact (non-fallback) output. Fallback cells (polygonized by their
// corner labels at the depth limit) remain along Voronoi edges at every depth: a cell that a
// Voronoi edge crosses can hold a sliver of a third region without a corner in it. Their share
// must shrink with depth (FallbackShrinksWithDepth); the area checks below bound their effect
// by the band of finest cells along the sheet boundary. `simple`: print the report on failure.
void expect_valid(const Diagram& d, const DiagramReport& r, bool simple) {
  expect_stats_consistent(d);
  const auto& b = r.bisectors;
  const auto& w = r.watertight;
  const auto& o = r.orientation;
  const bool ok = b.bad_pairs == 0 && b.inexact_points == 0 && b.violations == 0 &&
                  r.junctions.bad_sites == 0 && r.junctions.violations == 0 &&
                  w.violations == 0 && w.nonmanifold_edges == 0 && w.duplicate_triangles == 0 &&
                  o.inconsistent_edges == 0 && o.wrong_normals == 0;
  if (!ok && simple) std::cout << "[report] " << stats_line(d) << "\n" << vorotet_test::summary(r) << "\n";
  EXPECT_EQ(b.bad_pairs, 0u);
  EXPECT_EQ(b.inexact_points, 0u);
  EXPECT_LE(b.max_gap, 1e-9);
  EXPECT_LE(b.max_nearer, 1e-9);
  EXPECT_LE(b.max_distance_field, 1e-9);
  EXPECT_LE(b.max_foot, 1e-9);
  EXPECT_LE(r.junctions.max_foot, 1e-9);
  EXPECT_EQ(b.violations, 0u);
  EXPECT_EQ(r.junctions.bad_sites, 0u);
  EXPECT_EQ(r.junctions.violations, 0u);
  EXPECT_EQ(w.violations, 0u);
  EXPECT_EQ(w.nonmanifold_edges, 0u);
  EXPECT_EQ(w.duplicate_triangles, 0u);
  EXPECT_EQ(o.inconsistent_edges, 0u);
  EXPECT_EQ(o.wrong_normals, 0u);
}

// The kept pairs of a filter, checked triangle by triangle.
std::size_t count_pair(const VoronoiSurface& s, SiteId a, SiteId b) {
  if (a > b) std::swap(a, b);
  std::size_t n = 0;
  for (const auto& t : s.triangles) n += t.a == a && t.b == b;
  return n;
}

double pair_area(const VoronoiSurface& s, SiteId a, SiteId b) {
  if (a > b) std::swap(a, b);
  double area = 0;
  for (const auto& t : s.triangles) {
    if (t.a == a && t.b == b) area += vorotet_test::triangle_area(s, t);
  }
  return area;
}

SiteId edge_site(const SiteSet& sites, std::uint32_t u, std::uint32_t v) {
  if (u > v) std::swap(u, v);
  for (SiteId e = sites.first_edge(); e < sites.first_face(); ++e) {
    if (sites.site(e).v[0] == u && sites.site(e).v[1] == v) return e;
  }
  return kNoSite;
}

// A fixed generic rigid motion, so no analytic surface lines up with the lattice.
const Eigen::Matrix3d& rotation() {
  static const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.37, Vec3(1, 2, 3).normalized()) *
       Eigen::AngleAxisd(-0.21, Vec3(-2, 1, 0.5).normalized()))
          .toRotationMatrix();
  return R;
}
const Vec3 kShift(0.0123, -0.0371, 0.0219);
Vec3 place(const Vec3& p) { return rotation() * p + kShift; }
Vec3 unplace(const Vec3& q) { return rotation().transpose() * (q - kShift); }

// A big triangle at z = 0 and a 0.6 copy of it at z = h whose projection lies inside it.
std::vector<Vec3> parallel_triangle_vertices(double h) {
  const std::vector<Vec3> big = {{0.03, 0.07, 0}, {1.61, 0.11, 0}, {0.42, 1.37, 0}};
  const Vec3 c = (big[0] + big[1] + big[2]) / 3.0 + Vec3(0.013, -0.021, 0);
  std::vector<Vec3> V = big;
  for (const auto& p : big) V.push_back(c + 0.6 * (p - c) + Vec3(0, 0, h));
  return V;
}

// ---------------------------------------------------------------------------------------------

TEST(Polygonize, FilterNames) {
  for (auto f : {VoronoiFilter::kAll, VoronoiFilter::kFaces, VoronoiFilter::kNonIncident,
                 VoronoiFilter::kMedial, VoronoiFilter::kObjects}) {
    const auto back = parse_voronoi_filter(to_string(f));
    ASSERT_TRUE(back.has_value()) << to_string(f);
    EXPECT_EQ(*back, f);
  }
  EXPECT_EQ(to_string(VoronoiFilter::kNonIncident), "non-incident");
  EXPECT_FALSE(parse_voronoi_filter("medial-axis").has_value());
  EXPECT_FALSE(parse_voronoi_filter("").has_value());
}

// Two parallel triangles: a big one at z = 0 and a smaller one at z = h whose projection lies
// inside the big one. The face-face sheet is the small triangle's prism cut at the mid-plane
// z = h / 2: every corner of it must have z = h / 2 and project into the small triangle, and its
// area equals the small triangle's (its boundary is a straight Voronoi edge). Fails if edge
// roots are not on the bisector, or if the face-face sheet leaks past the prism.
TEST(PolygonizeAnalytic, ParallelTrianglesMidPlane) {
  const double h = 0.83;
  const std::vector<Vec3> V = parallel_triangle_vertices(h);
  for (auto f : {VoronoiFilter::kAll, VoronoiFilter::kFaces}) {
    SCOPED_TRACE(std::string(to_string(f)));
    Diagram d(vorotet_shapes::make_scene(V, {{0, 1, 2}, {3, 5, 4}}), opts(f, 8, 9));
    expect_valid(d, d.check(), true);
    const SiteId f0 = d.sites.triangle_sites(0)[6], f1 = d.sites.triangle_sites(1)[6];
    ASSERT_GT(count_pair(d.surface, f0, f1), 0u) << stats_line(d);
    const Vec3 &A = V[3], &B = V[4], &C = V[5];
    const Vec3 n = (B - A).cross(C - A).normalized();
    double max_dz = 0, max_out = 0;
    for (const auto& t : d.surface.triangles) {
      if (t.fallback || t.a != std::min(f0, f1) || t.b != std::max(f0, f1)) continue;
      for (auto vi : t.v) {
        const Vec3& p = d.surface.points[vi].position;
        max_dz = std::max(max_dz, std::abs(p.z() - h / 2));
        // Signed distances to the small triangle's prism walls (positive outside).
        const Vec3 q(p.x(), p.y(), h);
        for (auto [u, w] : {std::pair{A, B}, std::pair{B, C}, std::pair{C, A}}) {
          const Vec3 out = (w - u).cross(n).normalized();
          max_out = std::max(max_out, (q - u).dot(out));
        }
        if (f == VoronoiFilter::kFaces) {
          EXPECT_EQ(d.sites.kind(t.a), SiteKind::kFace);
        }
      }
    }
    EXPECT_LE(max_dz, 1e-9 * d.L());
    EXPECT_LE(max_out, 1e-9 * d.L());
    // The exact triangles are a subset of the sheet; with the fallback ones the area is off
    // by at most the band of finest cells along the sheet's boundary.
    const double area = 0.5 * (B - A).cross(C - A).norm();
    const double perimeter = (B - A).norm() + (C - B).norm() + (A - C).norm();
    double exact_area = 0;
    for (const auto& t : d.surface.triangles) {
      if (!t.fallback && t.a == std::min(f0, f1) && t.b == std::max(f0, f1)) {
        exact_area += vorotet_test::triangle_area(d.surface, t);
      }
    }
    EXPECT_LE(exact_area, area * (1 + 1e-9));
    EXPECT_GE(exact_area, area - 2 * perimeter * finest_cell(d));
    EXPECT_NEAR(pair_area(d.surface, f0, f1), area, perimeter * finest_cell(d)) << stats_line(d);
  }
}

// A vertex v above a plane triangle: the sheet between the vertex site and the face site is the
// paraboloid |x - v| = z (distance to the plane z = 0). Checked with the closed form, not the
// library's distance code. Fails if vertex-face roots are wrong or the pair is mislabelled.
TEST(PolygonizeAnalytic, PointPlaneParaboloid) {
  const std::vector<Vec3> V = {{-1.3, -1.1, 0}, {1.7, -0.9, 0}, {0.1, 1.9, 0},
                               {0.13, 0.21, 0.57}, {0.45, 0.33, 1.1}, {0.02, 0.52, 1.05}};
  Diagram d(vorotet_shapes::make_scene(V, {{0, 1, 2}, {3, 4, 5}}), opts(VoronoiFilter::kAll, 8, 9));
  expect_valid(d, d.check(), true);
  const SiteId v = 3, face = d.sites.triangle_sites(0)[6];
  ASSERT_EQ(d.sites.kind(v), SiteKind::kVertex);
  ASSERT_GT(count_pair(d.surface, v, face), 0u) << stats_line(d);
  double max_res = 0, min_z = 1e300;
  for (const auto& t : d.surface.triangles) {
    if (t.fallback || t.a != v || t.b != face) continue;
    for (auto vi : t.v) {
      const Vec3& p = d.surface.points[vi].position;
      max_res = std::max(max_res, std::abs((p - V[3]).norm() - p.z()));
      min_z = std::min(min_z, p.z());
    }
  }
  EXPECT_LE(max_res, 1e-9 * d.L());
  // The paraboloid's apex is below v at z = 0.285 (straight down is in v's normal cone): the
  // sheet lies above it and comes near it.
  EXPECT_GE(min_z, 0.57 / 2 - 1e-9 * d.L());
  EXPECT_LE(min_z, 0.57 / 2 + 0.05);
}

// The tolerance bounds a curved sheet's triangles, not only their corners: on a coarse grid
// (resolution 3) the vertex-face paraboloid |x - v| = z of PointPlaneParaboloid is sampled at the
// triangles' edge midpoints and centroids, and its first-order distance |f| / |grad f| (closed
// form, f = |x - v| - z) must stay within the tolerance (1.5x: the estimate is first order;
// tolerances are reachable only above the finest cells, here depth 12, about 4e-4 L).
// With the tolerance off (1e9) the same grid is canonical on chords far off the sheet, so the
// check can fail; planar sheets of the same scene gain no triangles from it.
TEST(PolygonizeTolerance, CurvedSheetWithinTolerance) {
  const std::vector<Vec3> V = {{-1.3, -1.1, 0},    {1.7, -0.9, 0},    {0.1, 1.9, 0},
                               {0.13, 0.21, 0.57}, {0.45, 0.33, 1.1}, {0.02, 0.52, 1.05}};
  auto deviation = [&](const Diagram& d) {
    const SiteId v = 3, face = d.sites.triangle_sites(0)[6];
    double worst = 0;
    std::size_t n = 0;
    for (const auto& t : d.surface.triangles) {
      if (t.fallback || t.a != v || t.b != face) continue;
      const Vec3& p0 = d.surface.points[t.v[0]].position;
      const Vec3& p1 = d.surface.points[t.v[1]].position;
      const Vec3& p2 = d.surface.points[t.v[2]].position;
      for (const Vec3& x : {Vec3(0.5 * (p0 + p1)), Vec3(0.5 * (p1 + p2)), Vec3(0.5 * (p2 + p0)),
                            Vec3((p0 + p1 + p2) / 3.0)}) {
        const Vec3 g = (x - V[3]).normalized() - Vec3(0, 0, 1);
        worst = std::max(worst, std::abs((x - V[3]).norm() - x.z()) / g.norm());
        ++n;
      }
    }
    EXPECT_GT(n, 0u);
    return worst / d.L();
  };
  double loose = 0;
  for (double tol : {1e9, 1e-3, 5e-4}) {
    SCOPED_TRACE("tolerance " + std::to_string(tol));
    VoronoiOptions o = opts(VoronoiFilter::kAll, 3, 12);
    o.tolerance = tol;
    Diagram d(vorotet_shapes::make_scene(V, {{0, 1, 2}, {3, 4, 5}}), o);
    expect_valid(d, d.check(), true);
    const double dev = deviation(d);
    std::cout << "[tolerance] " << tol << ": deviation " << dev << " L, " << stats_line(d) << "\n";
    if (tol > 1) {
      loose = dev;
    } else {
      EXPECT_LE(dev, 1.5 * tol);
    }
  }
  EXPECT_GT(loose, 1e-3) << "the coarse grid's chords are within the tolerance already";
}

// Two thin triangles whose relevant edges lie on skew lines (the x axis and the line x = 0,
// z = 1 in local coordinates, then rigidly moved). The edge-edge sheet is the hyperbolic
// paraboloid z = (x^2 - y^2 + 1) / 2: every corner has equal distances to the two lines and
// projects into both segments. Fails on wrong edge-edge roots or a mislabelled pair.
TEST(PolygonizeAnalytic, SkewSegmentsHyperbolicParaboloid) {
  const std::vector<Vec3> local = {{-1, 0, 0}, {1, 0, 0}, {0.1, 0, -0.6},
                                   {0, -1, 1}, {0, 1, 1}, {0, 0.1, 1.6}};
  std::vector<Vec3> V;
  for (const auto& p : local) V.push_back(place(p));
  for (auto f : {VoronoiFilter::kAll, VoronoiFilter::kNonIncident}) {
    SCOPED_TRACE(std::string(to_string(f)));
    Diagram d(vorotet_shapes::make_scene(V, {{0, 1, 2}, {3, 5, 4}}), opts(f, 8, 9));
    expect_valid(d, d.check(), true);
    const SiteId ea = edge_site(d.sites, 0, 1), eb = edge_site(d.sites, 3, 4);
    ASSERT_NE(ea, kNoSite);
    ASSERT_NE(eb, kNoSite);
    ASSERT_GT(count_pair(d.surface, ea, eb), 0u) << stats_line(d);
    double max_line = 0, max_eq = 0, max_outside = 0;
    for (const auto& t : d.surface.triangles) {
      if (t.fallback || t.a != std::min(ea, eb) || t.b != std::max(ea, eb)) continue;
      for (auto vi : t.v) {
        const Vec3 x = unplace(d.surface.points[vi].position);
        const double da = std::hypot(x.y(), x.z()), db = std::hypot(x.x(), x.z() - 1);
        max_line = std::max(max_line, std::abs(da - db));
        max_eq = std::max(max_eq, std::abs(x.z() - (x.x() * x.x() - x.y() * x.y() + 1) / 2));
        max_outside = std::max({max_outside, std::abs(x.x()) - 1, std::abs(x.y()) - 1});
      }
    }
    EXPECT_LE(max_line, 1e-9 * d.L());
    EXPECT_LE(max_eq, 1e-8 * d.L());
    EXPECT_LE(max_outside, 1e-9 * d.L());
  }
}

// Medial sheets of a box (kMedial), coarse (12 triangles) and subdivided (facets of 18
// triangles): every corner lies on the box's medial axis (its two smallest face-plane distances
// agree, inside the box); no sheet joins two sites of one facet (carriers and plain geometry);
// the sheet area of each pair of box sides is the same for both meshes and equals the exact
// medial axis from the 4D hull (medial::convex_medial_axis). Fails on spurious flat-facet sheets,
// missing pieces of sheets, or sheets off the medial axis. The domain is given with a different
// margin on each axis: with equal margins the 45-degree sheets x - lo.x = y - lo.y pass through
// lattice corners (that degenerate case is PolygonizeDegenerate's).
TEST(PolygonizeAnalytic, BoxMedialSheets) {
  const Vec3 lo(0.1, 0.2, 0.3), hi(1.13, 1.71, 2.37);
  std::map<std::pair<int, int>, double> areas[3], perimeters;
  double finest[2] = {0, 0};
  for (int n : {1, 3}) {
    SCOPED_TRACE("subdivision " + std::to_string(n));
    VoronoiOptions o = opts(VoronoiFilter::kMedial, 8, 9);
    o.domain = Eigen::AlignedBox3d(lo - Vec3(0.0731, 0.0417, 0.0593), hi + Vec3(0.061, 0.052, 0.047));
    Diagram d(vorotet_shapes::subdivided_box(lo, hi, n), o);
    expect_valid(d, d.check(), true);
    ASSERT_GT(d.surface.triangles.size(), 0u);
    finest[n == 1 ? 0 : 1] = finest_cell(d);
    const Carriers carriers(d.sites);
    // Box side of every site lying inside one side's facet (-1 for box edges and corners).
    auto side_of_face = [&](SiteId f) {
      const auto& s = d.sites.site(f);
      const Vec3 nn = (d.sites.point(s.v[1]) - d.sites.point(s.v[0]))
                          .cross(d.sites.point(s.v[2]) - d.sites.point(s.v[0]));
      int k;
      nn.cwiseAbs().maxCoeff(&k);
      return 2 * k + (nn[k] > 0);
    };
    std::map<std::uint32_t, int> facet_side;
    for (SiteId f = d.sites.first_face(); f < d.sites.size(); ++f) {
      facet_side[carriers.facet_of_face(f)] = side_of_face(f);
    }
    EXPECT_EQ(carriers.num_facets(), 6u);
    auto side = [&](SiteId id) {
      if (!carriers.in_facet(id)) return -1;
      return facet_side.at(carriers.carrier(id) & ~Carriers::kFacetBit);
    };
    // Plane of a box side a site lies in, by geometry alone (-1: none).
    auto geometric_side = [&](SiteId id) {
      const auto& s = d.sites.site(id);
      const int nv = s.kind == SiteKind::kVertex ? 1 : s.kind == SiteKind::kEdge ? 2 : 3;
      int found = -1, count = 0;
      for (int k = 0; k < 3; ++k) {
        for (int sd = 0; sd < 2; ++sd) {
          bool all = true;
          for (int i = 0; i < nv; ++i) all = all && d.sites.point(s.v[i])[k] == (sd ? hi : lo)[k];
          if (all) found = 2 * k + sd, ++count;
        }
      }
      return count == 1 ? found : -1;
    };
    double max_axis = 0, unmapped = 0, total = 0;
    std::size_t same_facet = 0, incident = 0;
    for (const auto& t : d.surface.triangles) {
      incident += carriers.incident(t.a, t.b);
      const int ga = geometric_side(t.a), gb = geometric_side(t.b);
      same_facet += ga >= 0 && ga == gb;
      for (auto vi : t.fallback ? std::array<std::uint32_t, 3>{} : t.v) {
        if (t.fallback) break;
        const Vec3& p = d.surface.points[vi].position;
        std::array<double, 6> dist;
        for (int k = 0; k < 3; ++k) {
          dist[2 * k] = p[k] - lo[k];
          dist[2 * k + 1] = hi[k] - p[k];
        }
        std::sort(dist.begin(), dist.end());
        max_axis = std::max({max_axis, dist[1] - dist[0], -dist[0]});
      }
      const double a = vorotet_test::triangle_area(d.surface, t);
      total += a;
      const int sa = side(t.a), sb = side(t.b);
      if (sa < 0 || sb < 0) {
        if (!t.fallback) unmapped += a;  // exact sheets of box edges/corners: none inside
      } else {
        areas[n == 1 ? 0 : 1][{std::min(sa, sb), std::max(sa, sb)}] += a;
      }
    }
    EXPECT_LE(max_axis, 1e-9 * d.L());
    EXPECT_EQ(same_facet, 0u);
    EXPECT_EQ(incident, 0u);
    EXPECT_LE(unmapped, 1e-9 * total) << "sheet area of box edge or corner sites";
  }
  // The exact medial axis of the box.
  const Scene box = vorotet_shapes::box(lo, hi);
  const auto exact = medial::convex_medial_axis(box);
  ASSERT_TRUE(exact.error.ok()) << exact.error.message;
  for (const auto& sh : exact.sheets) {
    auto s = [&](std::uint32_t f) {
      const Vec3& u = exact.facet_normal[f];
      int k;
      u.cwiseAbs().maxCoeff(&k);
      return 2 * k + (u[k] > 0);
    };
    double a = 0, perimeter = 0;
    for (std::size_t i = 0; i < sh.corners.size(); ++i) {
      perimeter += (exact.vertices[sh.corners[i]] -
                    exact.vertices[sh.corners[(i + 1) % sh.corners.size()]]).norm();
    }
    const Vec3& p0 = exact.vertices[sh.corners[0]];
    for (std::size_t i = 1; i + 1 < sh.corners.size(); ++i) {
      a += 0.5 * (exact.vertices[sh.corners[i]] - p0)
                     .cross(exact.vertices[sh.corners[i + 1]] - p0)
                     .norm();
    }
    const std::pair<int, int> key{std::min(s(sh.facet_a), s(sh.facet_b)),
                                  std::max(s(sh.facet_a), s(sh.facet_b))};
    areas[2][key] += a;
    perimeters[key] += perimeter;
  }
  ASSERT_EQ(areas[2].size(), 15u - 3u + 1u) << "box 1.03 x 1.51 x 2.07: one opposite pair";
  for (const auto& [key, a] : areas[2]) {
    SCOPED_TRACE("sides " + std::to_string(key.first) + "-" + std::to_string(key.second));
    // Off by at most the band of fallback cells along the sheet's boundary.
    EXPECT_NEAR(areas[0][key], a, perimeters[key] * finest[0]);
    EXPECT_NEAR(areas[1][key], a, perimeters[key] * finest[1]);
  }
  EXPECT_EQ(areas[0].size(), areas[2].size());
  EXPECT_EQ(areas[1].size(), areas[2].size());
}

// Non-incident filter: at every corner off the surface, the closest points on the two
// generators are apart (a pair whose closest points coincide is a flat-facet diagonal or an
// incident pair, not a real sheet), and no pair has incident carriers. Subdivided box (flat
// facets with diagonals and inner vertices), tetrahedron, and an L-shaped concave prism.
TEST(PolygonizeFilters, NonIncidentClosestPointsApart) {
  // L-shaped prism: a concave crease along the inner corner.
  const std::vector<Vec3> L2 = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  std::vector<Vec3> V;
  for (const auto& p : L2) V.push_back(place(p));
  for (const auto& p : L2) V.push_back(place(p + Vec3(0, 0, 0.7)));
  std::vector<Tri> T = {{0, 2, 1}, {0, 3, 2}, {0, 5, 3}, {3, 5, 4},      // bottom (down)
                        {6, 7, 8}, {6, 8, 9}, {6, 9, 11}, {9, 10, 11}};  // top (up)
  for (std::uint32_t i = 0; i < 6; ++i) {
    const std::uint32_t j = (i + 1) % 6;
    T.push_back({i, j, j + 6});
    T.push_back({i, j + 6, i + 6});
  }
  std::vector<std::pair<std::string, Scene>> shapes;
  shapes.push_back(
      {"subdivided box", vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 1.3, 0.8), 2)});
  shapes.push_back({"tetrahedron", vorotet_shapes::tetrahedron()});
  shapes.push_back({"L prism", vorotet_shapes::make_scene(V, T)});
  for (auto& [name, scene] : shapes) {
    SCOPED_TRACE(name);
    Diagram d(std::move(scene), opts(VoronoiFilter::kNonIncident, 8, 9));
    expect_valid(d, d.check(), false);
    ASSERT_GT(d.surface.triangles.size(), 0u);
    const Carriers carriers(d.sites);
    std::size_t together = 0, incident = 0;
    for (const auto& t : d.surface.triangles) {
      incident += carriers.incident(t.a, t.b);
      if (t.fallback) continue;
      for (auto vi : t.v) {
        const Vec3& p = d.surface.points[vi].position;
        if (nearest_brute_force(d.sites, p).distance <= 1e-9 * d.L()) continue;
        together += (d.sites.closest_point(t.a, p) - d.sites.closest_point(t.b, p)).norm() <=
                    1e-9 * d.L();
      }
    }
    EXPECT_EQ(together, 0u);
    EXPECT_EQ(incident, 0u);
  }
}

// Objects filter on two separated boxes: every corner is equidistant to the two objects (brute
// force minimum over each object's sites) and every pair has different owners.
TEST(PolygonizeFilters, ObjectsEquidistant) {
  Scene s =
      vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1)),
                               vorotet_shapes::box(Vec3(1.7, 0.2, 0.1), Vec3(2.5, 1.3, 0.9))});
  Diagram d(std::move(s), opts(VoronoiFilter::kObjects, 8, 9));
  expect_valid(d, d.check(), true);
  ASSERT_GT(d.surface.triangles.size(), 0u);
  double max_gap = 0;
  std::size_t same_owner = 0;
  for (const auto& t : d.surface.triangles) {
    same_owner += d.sites.owner(t.a) == d.sites.owner(t.b);
    if (t.fallback) continue;
    for (auto vi : t.v) {
      const Vec3& p = d.surface.points[vi].position;
      double dist[2] = {1e300, 1e300};
      for (SiteId id = 0; id < d.sites.size(); ++id) {
        auto& m = dist[d.sites.owner(id)];
        m = std::min(m, std::sqrt(d.sites.squared_distance(id, p)));
      }
      max_gap = std::max(max_gap, std::abs(dist[0] - dist[1]));
    }
  }
  EXPECT_EQ(same_owner, 0u);
  EXPECT_LE(max_gap, 1e-9 * d.L());
  // The gap between the boxes (x in [1, 1.7]) is spanned by the mid-plane x = 1.35 over the
  // overlap of the two facing sides: at least that much area.
  double area = 0;
  for (const auto& t : d.surface.triangles) area += vorotet_test::triangle_area(d.surface, t);
  EXPECT_GT(area, 0.8 * 0.8);
}

// Faces filter on the paper's Figure 6 input (three triangles loosely forming a cone): only
// face-face pairs, all three pairs present.
TEST(PolygonizeFilters, FacesOnConeTriangles) {
  Diagram d(vorotet_shapes::cone_triangles(), opts(VoronoiFilter::kFaces, 8, 9));
  expect_valid(d, d.check(), true);
  std::set<std::pair<SiteId, SiteId>> pairs;
  std::size_t not_faces = 0;
  for (const auto& t : d.surface.triangles) {
    not_faces += d.sites.kind(t.a) != SiteKind::kFace || d.sites.kind(t.b) != SiteKind::kFace;
    pairs.insert({t.a, t.b});
  }
  EXPECT_EQ(not_faces, 0u);
  EXPECT_EQ(pairs.size(), 3u);
  // A segment is kept when one of its pairs is (its third site may be an edge or vertex).
  std::size_t no_face_pair = 0;
  for (const auto& sg : d.surface.segments) {
    int faces = 0;
    for (SiteId id : sg.sites) faces += d.sites.kind(id) == SiteKind::kFace;
    no_face_pair += faces < 2;
  }
  EXPECT_EQ(no_face_pair, 0u);
}

// Voronoi polylines: every segment is in exactly one polyline, consecutive polyline points are a
// segment of that polyline's generator triple.
TEST(Polygonize, PolylinesChainSegments) {
  Diagram d(vorotet_shapes::cone_triangles(), opts(VoronoiFilter::kAll, 8, 9));
  expect_valid(d, d.check(), false);
  std::map<std::tuple<SiteId, SiteId, SiteId, std::uint32_t, std::uint32_t>, int> segs;
  for (const auto& s : d.surface.segments) {
    segs[{s.sites[0], s.sites[1], s.sites[2], std::min(s.v[0], s.v[1]),
          std::max(s.v[0], s.v[1])}]++;
  }
  std::size_t links = 0, unknown = 0;
  for (const auto& pl : voronoi_polylines(d.surface)) {
    const std::size_t n = pl.points.size();
    ASSERT_GE(n, 2u);
    const std::size_t m = pl.closed ? n : n - 1;
    for (std::size_t i = 0; i < m; ++i) {
      const auto u = pl.points[i], v = pl.points[(i + 1) % n];
      auto it = segs.find({pl.sites[0], pl.sites[1], pl.sites[2], std::min(u, v), std::max(u, v)});
      if (it == segs.end() || it->second == 0) {
        ++unknown;
      } else {
        --it->second;
        ++links;
      }
    }
  }
  EXPECT_EQ(unknown, 0u);
  EXPECT_EQ(links, d.surface.segments.size());
}

// 5. Same bytes for one and two threads (sheets and edges PLY).
TEST(Polygonize, DeterministicBytes) {
  struct Case {
    std::string name;
    Scene scene;
    VoronoiFilter filter;
  };
  std::vector<Case> cases;
  cases.push_back({"cone all", vorotet_shapes::cone_triangles(), VoronoiFilter::kAll});
  cases.push_back(
      {"boxes objects",
       vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1)),
                                vorotet_shapes::box(Vec3(1.7, 0.2, 0.1), Vec3(2.5, 1.3, 0.9))}),
       VoronoiFilter::kObjects});
  cases.push_back({"box medial",
                   vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 1.3, 0.8), 2),
                   VoronoiFilter::kMedial});
  for (auto& c : cases) {
    SCOPED_TRACE(c.name);
    const SiteSet sites(c.scene);
    const auto r = vorotet_test::check_determinism(sites, opts(c.filter, 8, 6));
    EXPECT_TRUE(r.encode_ok);
    EXPECT_TRUE(r.sheets_equal) << r.sheet_bytes_1 << " vs " << r.sheet_bytes_2
                                << " bytes, first difference at " << r.first_difference;
    EXPECT_TRUE(r.edges_equal) << r.edge_bytes_1 << " vs " << r.edge_bytes_2;
    EXPECT_GT(r.sheet_bytes_1, 200u);
  }
  // The box medial case has leaves polygonized by their in-cell complex (deferred in the
  // extraction), so the comparison covers them.
  const Diagram d(vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 1.3, 0.8), 2),
                  opts(VoronoiFilter::kMedial, 8, 6));
  EXPECT_GT(d.stats.complex_cells, 0u);
}

// The PLY soups carry the pairs: face properties site_a/site_b match the triangles.
TEST(Polygonize, SheetsPlyCarriesPairs) {
  Diagram d(vorotet_shapes::cone_triangles(), opts(VoronoiFilter::kAll, 8, 9));
  const PlySoup soup = sheets_to_ply(d.surface, d.sites);
  EXPECT_TRUE(validate_ply_soup(soup).ok());
  ASSERT_EQ(soup.face_count(), d.surface.triangles.size());
  ASSERT_EQ(soup.vertices.size(), d.surface.points.size());
  const std::vector<std::uint32_t>* sa = nullptr;
  const std::vector<std::uint32_t>* sb = nullptr;
  for (const auto& p : soup.face_properties) {
    if (p.name == "site_a") sa = std::get_if<std::vector<std::uint32_t>>(&p.values);
    if (p.name == "site_b") sb = std::get_if<std::vector<std::uint32_t>>(&p.values);
  }
  ASSERT_TRUE(sa && sb) << "site_a / site_b (uint) face properties";
  for (std::size_t i = 0; i < d.surface.triangles.size(); ++i) {
    EXPECT_EQ((*sa)[i], d.surface.triangles[i].a);
    EXPECT_EQ((*sb)[i], d.surface.triangles[i].b);
  }
}

// Degenerate inputs: Voronoi vertices and bisectors through grid corners, coplanar triangles,
// cocircular vertices (a Voronoi edge of four generators). They must not crash; the output must
// be watertight in the diagram's sense and the exact part on its bisectors. Fall-back cells are
// allowed (counted), their boundaries are not located.
TEST(PolygonizeDegenerate, LatticeAlignedAndCospherical) {
  struct Case {
    std::string name;
    Scene scene;
    VoronoiFilter filter;
    Eigen::AlignedBox3d domain;
    int resolution, depth;
  };
  const Eigen::AlignedBox3d sym(Vec3::Constant(-2), Vec3::Constant(2));
  std::vector<Case> cases;
  // Regular tetrahedron centred at the origin, domain [-2, 2]^3 at resolution 4: the Voronoi
  // vertex of its four faces and its own corners are grid corners.
  cases.push_back(
      {"tetrahedron all", vorotet_shapes::tetrahedron(), VoronoiFilter::kAll, sym, 4, 6});
  cases.push_back(
      {"tetrahedron medial", vorotet_shapes::tetrahedron(), VoronoiFilter::kMedial, sym, 4, 9});
  // Cube [-1, 1]^3 in [-2, 2]^3: the bisector planes x = +-y etc. pass through lattice corners;
  // the centre is equidistant to six faces.
  cases.push_back({"cube all", vorotet_shapes::box(Vec3::Constant(-1), Vec3::Constant(1)),
                   VoronoiFilter::kAll, sym, 4, 6});
  cases.push_back({"cube medial", vorotet_shapes::box(Vec3::Constant(-1), Vec3::Constant(1)),
                   VoronoiFilter::kMedial, sym, 4, 9});
  cases.push_back({"cube non-incident",
                   vorotet_shapes::subdivided_box(Vec3::Constant(-1), Vec3::Constant(1), 2),
                   VoronoiFilter::kNonIncident, sym, 4, 6});
  for (auto& [name, s] : vorotet_test::property_shapes()) {
    if (name == "coplanar") cases.push_back({"coplanar all", s, VoronoiFilter::kAll, {}, 6, 6});
  }
  cases.push_back({"cocircular all", vorotet_shapes::cocircular_triangles(), VoronoiFilter::kAll,
                   Eigen::AlignedBox3d(Vec3(-2.5, -2.5, -1), Vec3(2.5, 2.5, 1)), 5, 6});
  cases.push_back({"cocircular faces",
                   vorotet_shapes::cocircular_triangles(),
                   VoronoiFilter::kFaces,
                   {},
                   8,
                   6});
  for (auto& c : cases) {
    SCOPED_TRACE(c.name);
    VoronoiOptions o = opts(c.filter, c.resolution, c.depth);
    o.domain = c.domain;
    Diagram d(std::move(c.scene), o);
    const auto r = d.check();
    expect_valid(d, r, false);
    std::cout << "[degenerate] " << c.name << ": " << stats_line(d) << "\n";
  }
}

// CGAL demo mesh (fandisk, a CAD part with flat facets and creases) under the non-incident
// filter at a low resolution: validators 1 and 3 on the non-fallback output. The BVH broad
// phase finds candidate sites; distances are still evaluated directly. Slow (6-12 s in Release
// with validation): suite PolygonizeSlow.
TEST(PolygonizeSlow, FandiskNonIncident) {
  const auto paths = vorotet_test::demo_meshes({"fandisk"});
  if (paths.empty()) GTEST_SKIP() << "data/cgal/fandisk.off missing (scripts to unpack libcgal-demo)";
  auto rr = read_scene(std::span<const std::string>(paths));
  ASSERT_TRUE(rr.error.ok()) << rr.error.message;
  Diagram d(std::move(rr.scene), opts(VoronoiFilter::kNonIncident, 8, 6), true);
  std::cout << "[fandisk] " << stats_line(d) << "\n";
  ASSERT_GT(d.surface.triangles.size(), 0u);
  const auto b = vorotet_test::check_bisectors(*d.oracle, d.surface);
  const auto w = vorotet_test::check_watertight(*d.oracle, d.surface);
  DiagramReport r;
  r.bisectors = b;
  r.watertight = w;
  const std::string why = stats_line(d) + "\n" + vorotet_test::summary(r);
  EXPECT_EQ(b.violations, 0u) << why;
  EXPECT_EQ(b.inexact_points, 0u) << why;
  EXPECT_EQ(w.violations, 0u) << why;
  EXPECT_EQ(w.nonmanifold_edges, 0u) << why;
  EXPECT_EQ(w.duplicate_triangles, 0u) << why;
}

// A flat facet is one site: on the bundled L bracket (10 rectangles, each two triangles), every
// sheet generator that is a face is its facet's lowest face, the exact triangles pass the
// validators against the facets, and the fallback triangles cover at most 2% of the sheets' area
// (per-triangle sites gave 12.8% of surface cells; the in-cell complex leaves fallback only in
// thin bands along the curved Voronoi edges of the reflex edge).
TEST(PolygonizeFacets, LBracketFacetIsOneSite) {
  auto rr = read_scene(std::vector<std::string>{VOROTET_DATA "/l_bracket.off"});
  ASSERT_TRUE(rr.error.ok()) << rr.error.message;
  VoronoiOptions o;
  o.filter = VoronoiFilter::kMedial;
  o.polygonize.threads = 2;
  Diagram d(std::move(rr.scene), o);
  const voronoi::Carriers carriers(d.sites);
  ASSERT_GT(d.surface.triangles.size(), 0u);
  for (const auto& t : d.surface.triangles) {
    for (SiteId s : {t.a, t.b}) {
      if (d.sites.kind(s) == voronoi::SiteKind::kFace) {
        ASSERT_EQ(carriers.representative(s), s);
      }
    }
  }
  // The fallback's share of the sheets' area (the share of surface cells says little once exact
  // leaves stop refining early and fallback ones go to the depth limit).
  double fallback_area = 0, area = 0;
  for (const auto& t : d.surface.triangles) {
    const double a = vorotet_test::triangle_area(d.surface, t);
    area += a;
    if (t.fallback) fallback_area += a;
  }
  std::cout << "[l_bracket] fallback area share " << fallback_area / area << ", " << stats_line(d)
            << "\n";
  EXPECT_LE(fallback_area, 0.02 * area) << stats_line(d);
  // The share of surface cells that fall back (patches are fallback leaves too): 70 of 5,073
  // measured with patches (1.4%, the cells outside the solid included), 2,269 of 21,061 before
  // them, when one refused complex dropped the candidates around it.
  EXPECT_GT(d.stats.patched_cells, 0u) << stats_line(d);
  EXPECT_LE(d.stats.fallback_cells, d.stats.surface_cells / 50) << stats_line(d);
  const DiagramReport r = d.check();
  const std::string why = stats_line(d) + "\n" + vorotet_test::summary(r);
  EXPECT_EQ(r.bisectors.violations, 0u) << why;
  EXPECT_LE(r.bisectors.max_gap, 1e-9) << why;
  EXPECT_LE(r.bisectors.max_nearer, 1e-9) << why;
  EXPECT_LE(r.bisectors.max_foot, 1e-9) << why;
  EXPECT_EQ(r.watertight.violations, 0u) << why;
  EXPECT_EQ(r.watertight.nonmanifold_edges, 0u) << why;
  EXPECT_EQ(r.orientation.inconsistent_edges, 0u) << why;
}

// Straight chains: a box whose sides are split 3 x 3 has each of its 12 edges split into 3
// collinear edges. Each such run is one chain (one site of the diagram, its inner vertices
// without volume), so the non-incident diagram is the unsplit box's: the same sheets between
// the same box sides and edges, and no more fallback. Without chains every cell at an inner
// vertex's plane across the edge holds the vertex as an extra label that ties on the cell's
// boundary and refined to the depth limit (58% of the fallback cells of the generated bracket).
TEST(PolygonizeFacets, StraightChainIsOneSite) {
  const Vec3 lo(0.1, 0.2, 0.3), hi(1.13, 1.71, 2.37);
  const Scene split_scene = vorotet_shapes::subdivided_box(lo, hi, 3);
  const voronoi::SiteSet split_sites(split_scene);
  const Carriers carriers(split_sites);
  EXPECT_EQ(carriers.num_facets(), 6u);
  ASSERT_EQ(carriers.num_chains(), 12u);
  // Geometry alone: the box edge a site lies on (-1: none), by the two coordinates at bounds.
  auto box_edge = [&](SiteId id) {
    const auto& s = split_sites.site(id);
    const int nv = s.kind == SiteKind::kVertex ? 1 : s.kind == SiteKind::kEdge ? 2 : 3;
    int code = 0, count = 0;
    for (int k = 0; k < 3; ++k) {
      for (int side = 0; side < 2; ++side) {
        bool all = true;
        for (int i = 0; i < nv; ++i)
          all = all && split_sites.point(s.v[i])[k] == (side ? hi : lo)[k];
        if (all) code = code * 6 + 2 * k + side + 1, ++count;
      }
    }
    return count == 2 ? code : -1;
  };
  std::map<int, std::vector<SiteId>> edges_of;
  for (SiteId e = split_sites.first_edge(); e < split_sites.first_face(); ++e) {
    if (box_edge(e) >= 0) edges_of[box_edge(e)].push_back(e);
  }
  ASSERT_EQ(edges_of.size(), 12u);
  for (const auto& [code, edges] : edges_of) {
    ASSERT_EQ(edges.size(), 3u);
    const SiteId rep = carriers.representative(edges[0]);
    const auto chain = carriers.parts(edges[0]);
    ASSERT_EQ(chain.size(), 3u);
    for (SiteId e : edges) {
      EXPECT_EQ(carriers.representative(e), rep);
      EXPECT_TRUE(carriers.in_chain(e));
      EXPECT_FALSE(carriers.flat(e));
      EXPECT_NE(std::find(chain.begin(), chain.end(), e), chain.end());
    }
    // In order along the chain: consecutive edges share a vertex, which is flat; the ends are
    // box corners, incident to every edge of the chain.
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      const auto& a = split_sites.site(chain[i]);
      const auto& b = split_sites.site(chain[i + 1]);
      const SiteId shared = (a.v[0] == b.v[0] || a.v[0] == b.v[1]) ? a.v[0] : a.v[1];
      ASSERT_TRUE(shared == b.v[0] || shared == b.v[1]);
      EXPECT_TRUE(carriers.flat(shared));
      EXPECT_EQ(carriers.representative(shared), rep);
    }
    for (SiteId end : {split_sites.site(chain.front()).v[0], split_sites.site(chain.front()).v[1],
                       split_sites.site(chain.back()).v[0], split_sites.site(chain.back()).v[1]}) {
      if (carriers.flat(end)) continue;
      for (SiteId e : edges) EXPECT_TRUE(carriers.incident(e, end));
    }
  }
  // Corners stay sites; a face of an adjacent side is incident to every piece of the chain.
  for (SiteId v = 0; v < split_sites.num_vertices(); ++v) {
    int at_bounds = 0;
    for (int k = 0; k < 3; ++k) {
      at_bounds += split_sites.point(v)[k] == lo[k] || split_sites.point(v)[k] == hi[k];
    }
    if (at_bounds == 3) {
      EXPECT_FALSE(carriers.flat(v));
    }
  }
  for (const auto& [code, edges] : edges_of) {
    for (SiteId f : split_sites.edge_faces(edges[0])) {
      for (SiteId e : edges) EXPECT_TRUE(carriers.incident(f, e));
    }
  }

  // The diagrams, non-incident: the same pairs of box sides and edges, no more fallback.
  VoronoiOptions o = opts(VoronoiFilter::kNonIncident, 8, 6);
  o.domain = Eigen::AlignedBox3d(lo - Vec3(0.0731, 0.0417, 0.0593), hi + Vec3(0.061, 0.052, 0.047));
  Diagram whole(vorotet_shapes::box(lo, hi), o);
  Diagram split(vorotet_shapes::subdivided_box(lo, hi, 3), o);
  expect_valid(whole, whole.check(), true);
  expect_valid(split, split.check(), true);
  std::cout << "[chains] whole box: " << stats_line(whole)
            << "\n[chains] split box: " << stats_line(split) << "\n";
  auto pairs = [](const Diagram& d) {
    // Generators named by their closure's bounds per axis: a side fixes one coordinate, an
    // edge two, a corner three; the same for the whole and the split box.
    auto name = [&](SiteId id) {
      const auto& s = d.sites.site(id);
      const int nv = s.kind == SiteKind::kVertex ? 1 : s.kind == SiteKind::kEdge ? 2 : 3;
      std::array<int, 3> fixed{};
      for (int k = 0; k < 3; ++k) {
        double v0 = d.sites.point(s.v[0])[k];
        bool same = true;
        for (int i = 1; i < nv; ++i) same = same && d.sites.point(s.v[i])[k] == v0;
        fixed[k] = same ? (v0 < 1.0 ? 1 : 2) : 0;
      }
      return fixed;
    };
    std::map<std::pair<std::array<int, 3>, std::array<int, 3>>, double> area;
    for (const auto& t : d.surface.triangles) {
      auto a = name(t.a), b = name(t.b);
      if (b < a) std::swap(a, b);
      area[{a, b}] += vorotet_test::triangle_area(d.surface, t);
    }
    return area;
  };
  const auto pw = pairs(whole), ps = pairs(split);
  EXPECT_EQ(ps.size(), pw.size());
  for (const auto& [key, a] : pw) {
    ASSERT_TRUE(ps.count(key));
    EXPECT_NEAR(ps.at(key), a, 0.05 * a + 1e-3 * whole.L() * whole.L());
  }
  EXPECT_LE(split.stats.fallback_cells, whole.stats.fallback_cells * 11 / 10 + 10)
      << stats_line(split);
}

// CGAL demo meshes (libcgal-demo, unpacked by scripts/setup.sh), small enough for every run:
// a CAD-like part, a pipe, a knob, a star, under the non-incident and medial filters. Every
// exact vertex on its bisector with no site nearer, feet in their sites, sheets watertight in
// the sense of the diagram and consistently oriented.
TEST(PolygonizeDemo, SmallMeshes) {
  const auto paths = vorotet_test::demo_meshes({"part", "pipe", "dragknob", "star"});
  if (paths.empty()) GTEST_SKIP() << "data/cgal demo meshes missing (scripts/setup.sh)";
  for (const auto& path : paths) {
    for (auto f : {VoronoiFilter::kNonIncident, VoronoiFilter::kMedial}) {
      SCOPED_TRACE(path + " " + std::string(to_string(f)));
      auto rr = read_scene(std::span<const std::string>(&path, 1));
      ASSERT_TRUE(rr.error.ok()) << rr.error.message;
      Diagram d(std::move(rr.scene), opts(f, 6, 6), true);
      ASSERT_GT(d.surface.triangles.size(), 0u) << stats_line(d);
      std::size_t exact = 0;
      for (const auto& t : d.surface.triangles) exact += !t.fallback;
      EXPECT_GT(exact, 0u) << stats_line(d);
      const DiagramReport r = d.check();
      const std::string why = stats_line(d) + "\n" + vorotet_test::summary(r);
      EXPECT_EQ(r.bisectors.violations, 0u) << why;
      EXPECT_EQ(r.bisectors.inexact_points, 0u) << why;
      EXPECT_LE(r.bisectors.max_gap, 1e-9) << why;
      EXPECT_LE(r.bisectors.max_nearer, 1e-9) << why;
      EXPECT_EQ(r.junctions.violations, 0u) << why;
      EXPECT_EQ(r.watertight.violations, 0u) << why;
      EXPECT_EQ(r.watertight.nonmanifold_edges, 0u) << why;
      EXPECT_EQ(r.orientation.inconsistent_edges, 0u) << why;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Planar sheets merged (PolygonizeOptions::merge_planar_sheets, diagram/planar_sheets.h).

// Samples inside the non-fallback triangles of planar pairs (two faces or two vertices): the
// centroid and three points near the corners. Each must be on its bisector and have no site
// nearer (brute force): a merged triangle covers what the grid's triangles covered, so its
// inside is on the sheet too. Returns the worst gap and nearer, relative to L.
std::pair<double, double> planar_interior_errors(const Diagram& d, std::size_t* samples) {
  double gap = 0, nearer = 0;
  for (const auto& t : d.surface.triangles) {
    if (t.fallback || d.sites.kind(t.a) != d.sites.kind(t.b) ||
        d.sites.kind(t.a) == SiteKind::kEdge) {
      continue;
    }
    const Vec3& p0 = d.surface.points[t.v[0]].position;
    const Vec3& p1 = d.surface.points[t.v[1]].position;
    const Vec3& p2 = d.surface.points[t.v[2]].position;
    for (const Vec3& w : {Vec3(1 / 3.0, 1 / 3.0, 1 / 3.0), Vec3(0.8, 0.1, 0.1), Vec3(0.1, 0.8, 0.1),
                          Vec3(0.1, 0.1, 0.8)}) {
      const Vec3 p = w[0] * p0 + w[1] * p1 + w[2] * p2;
      const double da = d.oracle->distance(t.a, p), db = d.oracle->distance(t.b, p);
      const double dn = d.oracle->nearest_distance(p, std::min(da, db) + 1.0);
      gap = std::max(gap, std::abs(da - db) / d.L());
      nearer = std::max(nearer, (std::min(da, db) - dn) / d.L());
      if (samples) ++*samples;
    }
  }
  return {gap, nearer};
}

// Merging keeps each sheet's region (the area of every pair, fallback triangles included, is
// the grid's to 1e-9), every validator passes, the insides of the merged triangles are on their
// bisectors with no site nearer, no point is left unused, and planar sheets need far fewer
// triangles (the L bracket's medial axis is planar sheets: 248,098 triangles unmerged at
// commit time). Fails if a region is retriangulated past its boundary, a boundary run is
// simplified in one sheet and not in its neighbour (a crack the watertightness check sees), or a
// kept point is moved.
TEST(PolygonizePlanar, MergedSheetsKeepTheRegion) {
  auto rr = read_scene(std::vector<std::string>{VOROTET_DATA "/l_bracket.off"});
  ASSERT_TRUE(rr.error.ok()) << rr.error.message;
  struct Case {
    std::string name;
    Scene scene;
    VoronoiOptions options;
  };
  std::vector<Case> cases;
  cases.push_back(
      {"parallel triangles all",
       vorotet_shapes::make_scene(parallel_triangle_vertices(0.83), {{0, 1, 2}, {3, 5, 4}}),
       opts(VoronoiFilter::kAll, 8, 9)});
  cases.push_back({"box medial", vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1.3, 0.7, 0.45)),
                   opts(VoronoiFilter::kMedial, 8, 9)});
  cases.push_back({"bracket non-incident", vorotet_shapes::bracket(4),
                   opts(VoronoiFilter::kNonIncident, 8, 5)});
  VoronoiOptions lb;
  lb.filter = VoronoiFilter::kMedial;
  lb.polygonize.threads = 2;
  cases.push_back({"l_bracket medial", std::move(rr.scene), lb});
  for (auto& c : cases) {
    SCOPED_TRACE(c.name);
    VoronoiOptions off = c.options;
    off.polygonize.merge_planar_sheets = false;
    const Diagram grid(c.scene, off);
    const Diagram d(std::move(c.scene), c.options);
    expect_valid(d, d.check(), true);
    EXPECT_EQ(d.stats.grid_triangles, grid.surface.triangles.size());
    // Same region per pair.
    std::map<std::pair<SiteId, SiteId>, double> area_grid, area_merged;
    for (const auto& t : grid.surface.triangles) {
      area_grid[{t.a, t.b}] += vorotet_test::triangle_area(grid.surface, t);
    }
    for (const auto& t : d.surface.triangles) {
      area_merged[{t.a, t.b}] += vorotet_test::triangle_area(d.surface, t);
    }
    for (const auto& [pair, area] : area_grid) {
      EXPECT_NEAR(area_merged[pair], area, 1e-9 * area + 1e-15 * d.L() * d.L())
          << pair.first << " " << pair.second;
    }
    EXPECT_EQ(area_merged.size(), area_grid.size());
    // Inside, on the bisector (a planar sheet is its plane), and no nearer site than the grid's
    // own triangles have there: a planar sheet whose boundary is a curved Voronoi edge (a chord
    // of it) enters the third region by the chord's sagitta, within the tolerance (4.6e-6 L on
    // the L bracket's medial axis), and merging must not add to that.
    std::size_t samples = 0;
    const auto [gap, nearer] = planar_interior_errors(d, &samples);
    const double grid_nearer = planar_interior_errors(grid, nullptr).second;
    EXPECT_GT(samples, 0u);
    EXPECT_LE(gap, 1e-9);
    EXPECT_LE(nearer, std::max(1e-9, grid_nearer + 1e-12));
    EXPECT_LE(grid_nearer, c.options.tolerance);
    std::vector<char> used(d.surface.points.size(), 0);
    for (const auto& t : d.surface.triangles)
      for (auto v : t.v) used[v] = 1;
    for (const auto& g : d.surface.segments)
      for (auto v : g.v) used[v] = 1;
    for (const auto& x : d.surface.vertices) used[x.v] = 1;
    EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
    EXPECT_GT(d.stats.planar_sheets, 0u);
    // Planar sheets' exact triangles: at least halved.
    auto planar = [](const Diagram& x) {
      std::size_t n = 0;
      for (const auto& t : x.surface.triangles) {
        n += !t.fallback && x.sites.kind(t.a) == x.sites.kind(t.b) &&
             x.sites.kind(t.a) != SiteKind::kEdge;
      }
      return n;
    };
    EXPECT_LT(planar(d), planar(grid) / 2) << stats_line(d);
    std::cout << "[planar] " << c.name << ": " << grid.surface.triangles.size() << " -> "
              << d.surface.triangles.size() << " triangles (planar sheets' exact ones "
              << planar(grid) << " -> " << planar(d) << "), " << d.stats.planar_sheets
              << " planar sheets, interior gap " << gap << " nearer " << nearer << " (" << samples
              << " samples)\n";
  }
}

// ---------------------------------------------------------------------------------------------
// The validators themselves must be able to fail: corrupt a good diagram and see each one react.
// Where the in-cell complex takes the leaves along a sheet's boundary (diagram/cell_complex.h),
// the faces filter's sheet of two parallel triangles is exact at every depth: no fallback
// triangle, the exact area is the small triangle's (the sheet is its prism cut at the mid-plane),
// and a handful of triangles however deep the grid goes. Fails if the sheet's boundary leaves
// fall back to corner labels (the band along the boundary the corner-label polygonizer leaves
// at any depth).
TEST(PolygonizeAnalytic, ParallelTrianglesExactAtEveryDepth) {
  const double h = 0.83;
  const std::vector<Vec3> V = parallel_triangle_vertices(h);
  const double area = 0.5 * (V[4] - V[3]).cross(V[5] - V[3]).norm();
  for (int depth : {3, 6, 9}) {
    SCOPED_TRACE(depth);
    Diagram d(vorotet_shapes::make_scene(V, {{0, 1, 2}, {3, 5, 4}}),
              opts(VoronoiFilter::kFaces, 8, depth));
    double fallback_area = 0, exact_area = 0;
    for (const auto& t : d.surface.triangles) {
      (t.fallback ? fallback_area : exact_area) += vorotet_test::triangle_area(d.surface, t);
      for (auto v : t.v) EXPECT_NEAR(d.surface.points[v].position.z(), h / 2, 1e-12 * d.L());
    }
    std::cout << "[depth " << depth << "] " << stats_line(d) << "\n";
    EXPECT_EQ(fallback_area, 0.0);
    EXPECT_NEAR(exact_area, area, 1e-9 * area);
    EXPECT_LE(d.surface.triangles.size(), 4u);
  }
}

TEST(PolygonizeValidators, DetectCorruption) {
  // Two boxes under the objects filter: no pair's closures touch, so every corner of a sheet is
  // a strict bisector point and a moved point must show.
  Diagram d(
      vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1)),
                               vorotet_shapes::box(Vec3(1.7, 0.2, 0.1), Vec3(2.5, 1.3, 0.9))}),
      opts(VoronoiFilter::kObjects, 8, 9));
  ASSERT_GT(d.surface.triangles.size(), 4u);
  ASSERT_GT(d.surface.segments.size(), 0u);
  const auto good = d.check();
  // A non-fallback triangle that shares an edge with another of its sheet.
  std::size_t t0 = d.surface.triangles.size();
  for (std::size_t i = 0; i < d.surface.triangles.size() && t0 == d.surface.triangles.size(); ++i) {
    const auto& a = d.surface.triangles[i];
    if (a.fallback) continue;
    for (const auto& b : d.surface.triangles) {
      if (&a == &b || b.a != a.a || b.b != a.b) continue;
      int shared = 0;
      for (auto u : a.v) shared += u == b.v[0] || u == b.v[1] || u == b.v[2];
      if (shared == 2) t0 = i;
    }
  }
  ASSERT_LT(t0, d.surface.triangles.size());
  // 1. Move a point off its bisector.
  {
    VoronoiSurface s = d.surface;
    s.points[s.triangles[t0].v[0]].position += Vec3(0.01, 0.02, 0.03) * d.L();
    const auto r = vorotet_test::check_bisectors(*d.oracle, s);
    EXPECT_GE(r.violations, good.bisectors.violations);
    EXPECT_GT(r.max_gap + r.max_nearer, 1e-4);
  }
  // 2. Relabel a segment.
  {
    VoronoiSurface s = d.surface;
    std::size_t k = 0;
    while (k + 1 < s.segments.size() && s.segments[k].fallback) ++k;
    auto& sg = s.segments[k];
    // Replace the last generator by the site farthest from the segment's first point.
    const Vec3& p = s.points[sg.v[0]].position;
    SiteId far = 0;
    for (SiteId id = 0; id < d.sites.size(); ++id) {
      if (d.sites.squared_distance(id, p) > d.sites.squared_distance(far, p)) far = id;
    }
    sg.sites = {sg.sites[0], sg.sites[1], far};
    std::sort(sg.sites.begin(), sg.sites.end());
    const auto r = vorotet_test::check_junctions(*d.oracle, s);
    EXPECT_GE(r.violations, good.junctions.violations);
    EXPECT_GT(r.max_segment_gap, 1e-3);
  }
  // 3. Drop an interior triangle: its neighbours get boundary edges in the open.
  {
    VoronoiSurface s = d.surface;
    std::size_t before = good.watertight.violations, dropped = 0;
    for (std::size_t i = t0, tries = 0; i < s.triangles.size() && !dropped && tries < 40; ++i) {
      if (s.triangles[i].fallback) continue;
      ++tries;
      VoronoiSurface t = s;
      t.triangles.erase(t.triangles.begin() + i);
      if (vorotet_test::check_watertight(*d.oracle, t).violations > before) dropped = 1;
    }
    EXPECT_EQ(dropped, 1u) << "no triangle removal was detected";
    // Duplicate a triangle: a non-manifold edge within its sheet.
    s.triangles.push_back(s.triangles[0]);
    s.triangles.push_back(s.triangles[0]);
    EXPECT_GT(vorotet_test::check_watertight(*d.oracle, s).nonmanifold_edges, 0u);
  }
  // 4. Flip a triangle: wrong normal, and inconsistent with its neighbours.
  {
    VoronoiSurface s = d.surface;
    std::swap(s.triangles[t0].v[1], s.triangles[t0].v[2]);
    const auto r = vorotet_test::check_orientation(*d.oracle, s);
    EXPECT_GT(r.wrong_normals, good.orientation.wrong_normals);
    EXPECT_GT(r.inconsistent_edges, good.orientation.inconsistent_edges);
  }
}

}  // namespace
