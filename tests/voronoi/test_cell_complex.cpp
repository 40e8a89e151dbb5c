// The in-cell complex (libvoronoi/src/diagram/cell_complex.h) of single leaves, against answers
// computed another way: brute-force nearest sites over all sites, and sheet areas counted on a
// fine grid of the bisector plane.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include "diagram/cell_analysis.h"
#include "diagram/cell_complex.h"
#include "diagram/leaf_patch.h"
#include "shapes/shapes.h"
#include "voronoi/polygonize.h"
#include "voronoi/tet_grid.h"

namespace {

using voronoi::Corner;
using voronoi::SiteId;
using voronoi::Vec3;
using voronoi::diagram::CellAnalysis;
using voronoi::diagram::CellComplex;
using voronoi::diagram::CellStatus;
using voronoi::diagram::Solver;

// Three large faces: A at z = 0, B at z = 1, C on the plane x = 1 between z = 0.1 and 0.9. Their
// distances near (0.5, 0, 0.5) are z, 1 - z and 1 - x, and every edge and vertex is far off.
voronoi::Scene three_planes() {
  return vorotet_shapes::make_scene(
      {Vec3(-10, -10, 0), Vec3(10, -10, 0), Vec3(0, 10, 0), Vec3(-10, -10, 1), Vec3(0, 10, 1),
       Vec3(10, -10, 1), Vec3(1, -5, 0.1), Vec3(1, 5, 0.1), Vec3(1, 0, 0.9)},
      {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}}, "three planes");
}

struct Leaf {
  std::array<Corner, 4> corner;
  std::array<const Corner*, 4> ptr{};
  std::vector<SiteId> labels;  // every site: a sound set
};

// The leaf with these corners, each labelled by its brute-force nearest site.
Leaf leaf(const voronoi::SiteSet& sites, const std::array<Vec3, 4>& p) {
  Leaf l;
  for (SiteId s = 0; s < sites.size(); ++s) l.labels.push_back(s);
  for (int i = 0; i < 4; ++i) {
    const auto best = sites.nearest_among(l.labels, p[i]);
    l.corner[i].key = 100 + i;
    l.corner[i].position = p[i];
    l.corner[i].site = best.site;
    l.corner[i].sq_distance = best.sq;
    l.corner[i].closest = best.point;
    l.ptr[i] = &l.corner[i];
  }
  return l;
}

double nearest_distance(const voronoi::SiteSet& sites, const std::vector<SiteId>& all,
                        const Vec3& p) {
  return std::sqrt(sites.nearest_among(all, p).sq);
}

// Each corner of a sheet triangle on its pair's bisector, no label nearer (brute force), with
// its stored distance: all within tol.
void expect_on_bisector(const voronoi::SiteSet& sites, const std::vector<SiteId>& labels,
                        const std::vector<voronoi::diagram::CellPoint>& pts,
                        const voronoi::diagram::LocalTriangle& t, double tol) {
  for (auto v : t.v) {
    const Vec3& x = pts[v].position;
    const double da = std::sqrt(sites.squared_distance(t.a, x));
    const double db = std::sqrt(sites.squared_distance(t.b, x));
    EXPECT_LE(std::abs(da - db), tol);
    EXPECT_GE(nearest_distance(sites, labels, x), da - tol);
    EXPECT_NEAR(pts[v].distance, da, tol);
  }
}

bool in_tet(const std::array<Vec3, 4>& t, const Vec3& p) {
  Eigen::Matrix3d E;
  for (int k = 0; k < 3; ++k) E.col(k) = t[k + 1] - t[0];
  const Vec3 l = E.inverse() * (p - t[0]);
  return l.minCoeff() >= 0.0 && l.sum() <= 1.0;
}

// A region with no corner in the leaf: every corner is nearest to A or B, but C owns the part
// around (0.54, 0.05, 0.5) (1 - x < min(z, 1 - z) there), so the leaf holds the sheets (A, C) on
// z = 1 - x and (B, C) on z = x and no (A, B) sheet. The corner labels cannot see it (the
// polygonizer's corner-label analysis finds the cell not canonical); the complex draws it.
// A patch (diagram/leaf_patch.h) built from a complex's own traces on its four faces, as a leaf
// whose neighbours all use their complexes would build it: it closes, uses every trace edge once
// (watertight against its faces), and where the sheets are planar disks bounded by the faces
// (C's region without a corner, between the planes A and B) it is the complex's sheets again:
// every point, fan centres included, on its pair's bisector, the same area per pair, the same
// orientation.
TEST(LeafPatch, FromItsFacesIsTheComplexWherePlanar) {
  const voronoi::Scene scene = three_planes();
  const voronoi::SiteSet sites(scene);
  const voronoi::PairFilter filter(sites, voronoi::VoronoiFilter::kAll);
  const std::array<Vec3, 4> p{Vec3(0.55, 0, 0.40), Vec3(0.55, 0.1, 0.40), Vec3(0.55, 0.05, 0.60),
                              Vec3(0.50, 0.05, 0.60)};
  const Leaf l = leaf(sites, p);
  const double L = voronoi::diagram::scene_diagonal(sites);
  const Solver solver(sites, 1e-11 * L, &filter.carriers());
  const CellComplex complex(filter, solver, l.ptr, l.labels);
  ASSERT_EQ(complex.status(), CellComplex::Status::kAccepted);
  std::vector<voronoi::diagram::TraceEdge> traces;
  for (int f = 0; f < 4; ++f) {
    const auto k = complex.face_key(f);
    voronoi::diagram::face_traces(complex.points(), complex.triangles(), {k.k[0], k.k[1], k.k[2]},
                                  traces);
  }
  ASSERT_GE(traces.size(), 6u);
  std::array<SiteId, 4> labels;
  for (int i = 0; i < 4; ++i) labels[i] = filter.carriers().representative(l.corner[i].site);
  voronoi::diagram::LeafPatch patch;
  ASSERT_TRUE(voronoi::diagram::build_patch(solver, filter, l.ptr, labels, traces, patch));
  // Every trace edge in exactly one triangle of its pair.
  using Key = std::tuple<int, std::array<voronoi::CornerKey, 4>, std::array<SiteId, 4>>;
  auto key = [](const voronoi::diagram::CellPoint& q) { return Key{q.key.dim, q.key.k, q.key.g}; };
  std::map<std::tuple<SiteId, SiteId, Key, Key>, int> used;
  for (const auto& t : patch.triangles) {
    for (int k = 0; k < 3; ++k) {
      Key u = key(patch.points[t.v[k]]), w = key(patch.points[t.v[(k + 1) % 3]]);
      if (w < u) std::swap(u, w);
      ++used[{t.a, t.b, u, w}];
    }
  }
  for (const auto& e : traces) {
    Key u = key(e.p), w = key(e.q);
    if (w < u) std::swap(u, w);
    EXPECT_EQ((used[{e.a, e.b, u, w}]), 1);
  }
  std::map<std::pair<SiteId, SiteId>, double> area_complex, area_patch;
  auto area_of = [](const auto& pts, const auto& tris, auto& area) {
    for (const auto& t : tris) {
      const Vec3& a = pts[t.v[0]].position;
      area[{t.a, t.b}] += 0.5 * (pts[t.v[1]].position - a).cross(pts[t.v[2]].position - a).norm();
    }
  };
  area_of(complex.points(), complex.triangles(), area_complex);
  area_of(patch.points, patch.triangles, area_patch);
  ASSERT_EQ(area_patch.size(), area_complex.size());
  for (const auto& [pair, a] : area_complex) EXPECT_NEAR(area_patch[pair], a, 1e-12 * a);
  for (const auto& t : patch.triangles) {
    const Vec3& a = patch.points[t.v[0]].position;
    const Vec3 n = (patch.points[t.v[1]].position - a).cross(patch.points[t.v[2]].position - a);
    const Vec3 c = (a + patch.points[t.v[1]].position + patch.points[t.v[2]].position) / 3.0;
    auto f = [&](const Vec3& x) {
      return std::sqrt(sites.squared_distance(t.a, x)) - std::sqrt(sites.squared_distance(t.b, x));
    };
    for (auto v : t.v) EXPECT_LE(std::abs(f(patch.points[v].position)), 1e-12 * L);
    EXPECT_GT(f(c + 1e-4 * n.normalized()), f(c - 1e-4 * n.normalized()));
  }
}

TEST(CellComplex, DrawsARegionWithoutACorner) {
  const voronoi::Scene scene = three_planes();
  const voronoi::SiteSet sites(scene);
  const voronoi::PairFilter filter(sites, voronoi::VoronoiFilter::kAll);
  const SiteId A = sites.first_face(), B = A + 1, C = A + 2;
  const std::array<Vec3, 4> p{Vec3(0.55, 0, 0.40), Vec3(0.55, 0.1, 0.40), Vec3(0.55, 0.05, 0.60),
                              Vec3(0.50, 0.05, 0.60)};
  const Leaf l = leaf(sites, p);
  std::set<SiteId> corner_sites;
  for (const Corner& c : l.corner) corner_sites.insert(c.site);
  ASSERT_EQ(corner_sites, (std::set<SiteId>{A, B}));

  const double L = voronoi::diagram::scene_diagonal(sites);
  const Solver solver(sites, 1e-11 * L, &filter.carriers());
  CellAnalysis corners_only(solver, filter, l.ptr, l.labels);
  EXPECT_EQ(corners_only.solve(), CellStatus::kNotCanonical);

  const CellComplex complex(filter, Solver(sites, 1e-11 * L, &filter.carriers()), l.ptr, l.labels);
  ASSERT_EQ(complex.status(), CellComplex::Status::kAccepted);
  // Every point on its generators' bisector, no site nearer (brute force over all sites).
  const auto& pts = complex.points();
  std::map<std::pair<SiteId, SiteId>, double> area;
  for (const auto& t : complex.triangles()) {
    expect_on_bisector(sites, l.labels, pts, t, 1e-14 * L);
    for (auto v : t.v) EXPECT_TRUE(pts[v].exact);
    const Vec3& a = pts[t.v[0]].position;
    area[{t.a, t.b}] += 0.5 * (pts[t.v[1]].position - a).cross(pts[t.v[2]].position - a).norm();
  }
  ASSERT_EQ(area.size(), 2u);
  ASSERT_TRUE(area.count({A, C}) && area.count({B, C}));
  // The sheets' areas against a count on the planes z = 1 - x (A, C; C nearer than B: z <= x)
  // and z = x (B, C; z >= 1 - x), over (x, y) cells of 1e-4: each plane is at 45 degrees, so a
  // cell of the (x, y) grid is sqrt(2) of the sheet.
  const double h = 1e-4;
  double counted_ac = 0, counted_bc = 0;
  for (double x = 0.45 + h / 2; x < 0.6; x += h) {
    for (double y = -0.01 + h / 2; y < 0.11; y += h) {
      if (1 - x <= x && in_tet(p, Vec3(x, y, 1 - x))) counted_ac += h * h * std::sqrt(2.0);
      if (x >= 1 - x && in_tet(p, Vec3(x, y, x))) counted_bc += h * h * std::sqrt(2.0);
    }
  }
  EXPECT_NEAR((area[{A, C}]), counted_ac, 0.01 * counted_ac);
  EXPECT_NEAR((area[{B, C}]), counted_bc, 0.01 * counted_bc);
  // C crosses faces of the leaf where no corner carries it: a corner-label neighbour would put
  // something else there.
  EXPECT_NE(complex.incompatible_faces(), 0u);
  // Triangles oriented from a to b: the normal points to where d_a - d_b grows.
  for (const auto& t : complex.triangles()) {
    const Vec3& a = pts[t.v[0]].position;
    Vec3 n = (pts[t.v[1]].position - a).cross(pts[t.v[2]].position - a);
    if (n.norm() == 0.0) continue;
    n.normalize();
    const Vec3 c = (a + pts[t.v[1]].position + pts[t.v[2]].position) / 3.0;
    auto f = [&](const Vec3& x) {
      return std::sqrt(sites.squared_distance(t.a, x)) - std::sqrt(sites.squared_distance(t.b, x));
    };
    EXPECT_GT(f(c + 1e-4 * n), f(c - 1e-4 * n));
  }
}

// The Voronoi edge of A, B and C (x = 0.5, z = 0.5) through a leaf: a segment between two face
// points, each equidistant to the three, and three sheets ending on it.
TEST(CellComplex, VoronoiEdgeThroughTheLeaf) {
  const voronoi::Scene scene = three_planes();
  const voronoi::SiteSet sites(scene);
  const voronoi::PairFilter filter(sites, voronoi::VoronoiFilter::kAll);
  // The line enters through the face at y = -0.05 and leaves through a face to the apex.
  const std::array<Vec3, 4> p{Vec3(0.4, -0.05, 0.4), Vec3(0.62, -0.05, 0.45),
                              Vec3(0.48, -0.05, 0.63), Vec3(0.53, 0.25, 0.46)};
  const Leaf l = leaf(sites, p);
  const double L = voronoi::diagram::scene_diagonal(sites);
  const CellComplex complex(filter, Solver(sites, 1e-11 * L, &filter.carriers()), l.ptr, l.labels);
  ASSERT_EQ(complex.status(), CellComplex::Status::kAccepted);
  ASSERT_EQ(complex.segments().size(), 1u);
  const auto& s = complex.segments()[0];
  for (auto v : {s.a, s.b}) {
    const Vec3& x = complex.points()[v].position;
    EXPECT_NEAR(x[0], 0.5, 1e-14);
    EXPECT_NEAR(x[2], 0.5, 1e-14);
    for (SiteId g : s.sites) {
      EXPECT_NEAR(std::sqrt(sites.squared_distance(g, x)), 0.5, 1e-14);
    }
  }
  std::set<std::pair<SiteId, SiteId>> pairs;
  for (const auto& t : complex.triangles()) pairs.insert({t.a, t.b});
  EXPECT_EQ(pairs.size(), 3u);
}

// A face A at z = 0 below a face C at z = 1 whose edge E runs along x = 1 (C covers x <= 1):
// near (1, 0, 0.5) the sheet of A and C is the plane z = 0.5 for x <= 1, and beyond C's prism
// wall the sheet of A and E is the parabolic cylinder z = ((x - 1)^2 + 1) / 2; they meet on the
// Voronoi edge x = 1, z = 0.5, where E's model (the interpolant of its line distance) does not
// meet C's plane, but the wall they share does. Under the non-incident filter (C and E are
// incident) the complex must give both sheets with exact points, one Voronoi edge on that line,
// and a deviation that measures how far its chords are from the cylinder.
TEST(CellComplex, CurvedSheetMeetsAPlaneOnAWall) {
  const voronoi::Scene scene =
      vorotet_shapes::make_scene({Vec3(-10, -10, 0), Vec3(10, -10, 0), Vec3(0, 10, 0),
                                  Vec3(1, -5, 1), Vec3(1, 5, 1), Vec3(-5, 0, 1)},
                                 {{0, 1, 2}, {3, 4, 5}}, "face under a face with an edge");
  const voronoi::SiteSet sites(scene);
  const voronoi::PairFilter filter(sites, voronoi::VoronoiFilter::kNonIncident);
  const SiteId A = sites.first_face(), C = A + 1;
  SiteId E = voronoi::kNoSite;
  for (SiteId s = 0; s < sites.size(); ++s) {
    if (sites.kind(s) != voronoi::SiteKind::kEdge) continue;
    const auto& st = sites.site(s);
    if (sites.point(st.v[0]).x() == 1.0 && sites.point(st.v[1]).x() == 1.0) E = s;
  }
  ASSERT_NE(E, voronoi::kNoSite);
  // The Voronoi edge enters through the face at y = -0.1 and leaves through a side face.
  const std::array<Vec3, 4> p{Vec3(0.9, -0.1, 0.4), Vec3(1.1, -0.1, 0.4), Vec3(0.987, -0.1, 0.6),
                              Vec3(1.013, 0.1, 0.517)};
  const Leaf l = leaf(sites, p);
  const double L = voronoi::diagram::scene_diagonal(sites);
  const CellComplex complex(filter, Solver(sites, 1e-11 * L, &filter.carriers()), l.ptr, l.labels);
  ASSERT_EQ(complex.status(), CellComplex::Status::kAccepted);
  const auto& pts = complex.points();
  std::set<std::pair<SiteId, SiteId>> pairs;
  double chord = 0.0;  // the farthest the (A, E) triangles get from the cylinder
  for (const auto& t : complex.triangles()) {
    pairs.insert({t.a, t.b});
    expect_on_bisector(sites, l.labels, pts, t, 1e-12 * L);
    if (t.b != E && t.a != E) continue;
    const Vec3 &a = pts[t.v[0]].position, &b = pts[t.v[1]].position, &c = pts[t.v[2]].position;
    for (const Vec3& q :
         {Vec3((a + b) / 2), Vec3((b + c) / 2), Vec3((c + a) / 2), Vec3((a + b + c) / 3)}) {
      // Along z the cylinder's slope is at most 0.1 here: the vertical gap is the distance
      // within 1%.
      chord = std::max(chord, std::abs(q.z() - ((q.x() - 1) * (q.x() - 1) + 1) / 2));
    }
  }
  EXPECT_EQ(pairs, (std::set<std::pair<SiteId, SiteId>>{{std::min(A, C), std::max(A, C)},
                                                        {std::min(A, E), std::max(A, E)}}));
  ASSERT_EQ(complex.segments().size(), 1u);
  const auto& s = complex.segments()[0];
  std::array<SiteId, 3> want{A, C, E};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(s.sites, want);
  for (auto v : {s.a, s.b}) {
    EXPECT_NEAR(pts[v].position.x(), 1.0, 1e-12);
    EXPECT_NEAR(pts[v].position.z(), 0.5, 1e-12);
  }
  EXPECT_GT(chord, 0.0);
  EXPECT_GT(complex.deviation(), 0.9 * chord);
  EXPECT_LT(complex.deviation(), 1.1 * chord);
}

// What the complex does not take: an edge nearest at a corner (its distance is not affine), and
// a corner where a kept pair ties (a sheet through a corner, which corner-label neighbours break
// by label order).
TEST(CellComplex, NotExactOrDegenerate) {
  const voronoi::Scene scene = three_planes();
  const voronoi::SiteSet sites(scene);
  const voronoi::PairFilter filter(sites, voronoi::VoronoiFilter::kAll);
  const double L = voronoi::diagram::scene_diagonal(sites);
  {
    // Beside C's slanted edge: the edge is the nearest site of the first corner.
    const Leaf l = leaf(sites, {Vec3(0.8, -3, 0.5), Vec3(0.9, -3, 0.5), Vec3(0.85, -2.9, 0.5),
                                Vec3(0.85, -2.95, 0.6)});
    ASSERT_EQ(sites.kind(l.corner[0].site), voronoi::SiteKind::kEdge);
    EXPECT_EQ(
        CellComplex(filter, Solver(sites, 1e-11 * L, &filter.carriers()), l.ptr, l.labels).status(),
        CellComplex::Status::kNotExact);
  }
  {
    // A corner on the bisector z = 0.5 of A and B, C farther.
    const Leaf l = leaf(sites, {Vec3(0.3, 0.05, 0.5), Vec3(0.35, 0.0, 0.45), Vec3(0.32, 0.1, 0.42),
                                Vec3(0.28, 0.02, 0.58)});
    EXPECT_EQ(
        CellComplex(filter, Solver(sites, 1e-11 * L, &filter.carriers()), l.ptr, l.labels).status(),
        CellComplex::Status::kRejected);
  }
}

}  // namespace
