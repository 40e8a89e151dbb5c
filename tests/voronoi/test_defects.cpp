// `info`'s defect counts on meshes whose defects were built on purpose.
#include <cmath>

#include <gtest/gtest.h>

#include "common/fixtures.h"
#include "shapes/shapes.h"
#include "voronoi/defects.h"
#include "voronoi/orient.h"

using namespace voronoi;
using vorotet_shapes::make_scene;

namespace {
DefectReport analyze(const Scene& s) {
  const SiteSet sites(s);
  return analyze_defects(s, sites);
}
}  // namespace

TEST(Defects, CleanBoxHasNone) {
  const DefectReport d = analyze(vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 1, 1), 3));
  EXPECT_EQ(d.degenerate_faces, 0u);
  EXPECT_EQ(d.duplicate_faces, 0u);
  EXPECT_TRUE(d.scene.closed());
  EXPECT_TRUE(d.scene.manifold());
  EXPECT_TRUE(d.scene.consistently_oriented());
  EXPECT_EQ(d.scene.components, 1u);
  EXPECT_TRUE(d.self_intersections_checked);
  EXPECT_EQ(d.self_intersecting_pairs, 0u);
  EXPECT_EQ(d.sign_method, SignMethod::kPseudonormal);
}

TEST(Defects, OpenGridBoundary) {
  const DefectReport d = analyze(vorotet_shapes::open_grid(4, 1.0));
  EXPECT_EQ(d.scene.boundary_edges, 16u);  // 4 sides x 4 segments
  EXPECT_FALSE(d.scene.closed());
  EXPECT_EQ(d.sign_method, SignMethod::kWindingNumber);
}

TEST(Defects, FlippedFaceIsInconsistent) {
  Scene s = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  std::swap(s.triangles[0][1], s.triangles[0][2]);
  const DefectReport d = analyze(s);
  EXPECT_EQ(d.scene.inconsistent_edges, 3u);  // the flipped triangle's three edges
  EXPECT_TRUE(d.scene.closed());
  EXPECT_EQ(d.sign_method, SignMethod::kWindingNumber);
}

TEST(Defects, DuplicateAndDegenerate) {
  Scene s = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  s.triangles.push_back(s.triangles[3]);                                             // duplicate
  s.triangles.push_back({s.triangles[0][0], s.triangles[0][0], s.triangles[0][1]});  // degenerate
  s.triangle_object.resize(s.triangles.size(), 0);
  s.triangle_source.resize(s.triangles.size());
  s.objects[0].triangle_count = static_cast<std::uint32_t>(s.triangles.size());
  const DefectReport d = analyze(s);
  EXPECT_EQ(d.duplicate_faces, 1u);
  EXPECT_EQ(d.degenerate_faces, 1u);
  EXPECT_TRUE(d.scene.closed());  // topology counts face sites: duplicates once
}

TEST(Defects, NonManifoldEdgeAndVertex) {
  // Three triangles on one edge (a book with three pages).
  Scene book = make_scene({{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {-1, -1, 0}},
                          {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  DefectReport d = analyze(book);
  EXPECT_EQ(d.scene.non_manifold_edges, 1u);
  // Two tetrahedra touching at one vertex (a bow tie).
  Scene a = vorotet_shapes::tetrahedron();
  std::vector<Vec3> V = a.vertices;
  std::vector<Tri> T = a.triangles;
  for (int i = 1; i < 4; ++i)
    V.push_back(Vec3(2, 2, 2) - (a.vertices[i] - a.vertices[0]) + Vec3::Zero());
  // Second tet shares vertex 0 (1,1,1): its other corners mirrored through it.
  for (Tri t : a.triangles) {
    Tri u;
    for (int k = 0; k < 3; ++k) u[k] = t[k] == 0 ? 0 : t[k] + 3;
    T.push_back({u[0], u[2], u[1]});  // mirrored: flip to stay outward
  }
  d = analyze(make_scene(V, T));
  EXPECT_EQ(d.scene.non_manifold_vertices, 1u);
  EXPECT_EQ(d.scene.non_manifold_edges, 0u);
  EXPECT_EQ(d.scene.components, 2u);
  EXPECT_TRUE(d.scene.closed());
  EXPECT_EQ(d.self_intersecting_pairs, 0u);  // touching at the shared vertex only
}

TEST(Defects, InterpenetratingBoxesIntersect) {
  const Scene s = vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(2, 2, 2)),
                                           vorotet_shapes::box(Vec3(1, 1, 1), Vec3(3, 3, 3))});
  const DefectReport d = analyze(s);
  EXPECT_GT(d.self_intersecting_pairs, 0u);
  EXPECT_EQ(d.scene.components, 2u);
  EXPECT_EQ(d.objects.size(), 2u);
  EXPECT_TRUE(d.objects[0].closed() && d.objects[1].closed());
  EXPECT_EQ(d.sign_method, SignMethod::kWindingNumber);
  for (const auto& [t0, t1] : d.intersecting_triangles) EXPECT_LT(t0, t1);
}

// A fan of flat triangles around one vertex (every pair's boxes meet there) and one upright
// triangle on the same vertex whose opposite edge pierces one fan triangle beyond it: exactly
// that pair intersects, whichever of the two is tested against the other's opposite edge.
// Fails if the boxes that rule out most shared-vertex pairs of a fan rule out a crossing one.
TEST(Defects, FanAroundAVertexFindsTheOneCrossing) {
  constexpr int n = 64;
  std::vector<Vec3> V{Vec3(0, 0, 0)};
  for (int i = 0; i <= n; ++i) {
    const double t = M_PI * i / n;
    V.push_back(Vec3(std::cos(t), std::sin(t), 0));
  }
  std::vector<std::array<std::uint32_t, 3>> F;
  for (std::uint32_t i = 0; i < n; ++i) F.push_back({0, i + 1, i + 2});
  for (const int k : {0, 17, n - 1}) {
    SCOPED_TRACE(k);
    const double t = M_PI * (k + 0.5) / n;  // inside fan triangle k's wedge
    std::vector<Vec3> W = V;
    W.push_back(Vec3(0.5 * std::cos(t), 0.5 * std::sin(t), 0.3));
    W.push_back(Vec3(0.5 * std::cos(t), 0.5 * std::sin(t), -0.3));
    auto G = F;
    G.push_back({0, std::uint32_t(W.size() - 2), std::uint32_t(W.size() - 1)});
    const DefectReport d = analyze(make_scene(W, G));
    EXPECT_EQ(d.self_intersecting_pairs, 1u);
    ASSERT_EQ(d.intersecting_triangles.size(), 1u);
    EXPECT_EQ(d.intersecting_triangles[0].first, std::uint32_t(k));
    EXPECT_EQ(d.intersecting_triangles[0].second, std::uint32_t(n));
  }
  EXPECT_EQ(analyze(make_scene(V, F)).self_intersecting_pairs, 0u);
}

TEST(Defects, CoplanarOverlapAcrossSharedEdgeIntersects) {
  // Two triangles on edge (0,1), both on the same side in the same plane: they overlap.
  Scene s = make_scene({{0, 0, 0}, {1, 0, 0}, {0.2, 1, 0}, {0.8, 1, 0}}, {{0, 1, 2}, {1, 0, 3}});
  EXPECT_EQ(analyze(s).self_intersecting_pairs, 1u);
  // Same plane, opposite sides: a flat crease-free pair, no intersection.
  Scene t = make_scene({{0, 0, 0}, {1, 0, 0}, {0.2, 1, 0}, {0.8, -1, 0}}, {{0, 1, 2}, {1, 0, 3}});
  EXPECT_EQ(analyze(t).self_intersecting_pairs, 0u);
}

// ------------------------------------------------------------------------------------------------
// orient_solids (voronoi/orient.h): the oriented scene against the mesh it was shuffled from.
// ------------------------------------------------------------------------------------------------

namespace {
/// Flips every triangle whose bit in `mask` is set (a fixed pattern, not random).
Scene flipped(Scene s, std::uint64_t mask) {
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    if ((mask >> (t % 64)) & 1) std::swap(s.triangles[t][1], s.triangles[t][2]);
  }
  return s;
}

/// Outer box [0,3]^3 outward and an inner box [1,2]^3 facing inward: one hollow object.
Scene hollow_box() {
  Scene outer = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(3, 3, 3));
  const Scene inner = flipped(vorotet_shapes::box(Vec3(1, 1, 1), Vec3(2, 2, 2)), ~0ull);
  std::vector<Vec3> V = outer.vertices;
  std::vector<Tri> T = outer.triangles;
  const auto base = static_cast<std::uint32_t>(V.size());
  V.insert(V.end(), inner.vertices.begin(), inner.vertices.end());
  for (Tri t : inner.triangles) T.push_back({t[0] + base, t[1] + base, t[2] + base});
  return make_scene(std::move(V), std::move(T));
}
}  // namespace

TEST(Orient, ShuffledBoxIsOrientedOutward) {
  const Scene box = vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 1, 1), 2);
  const Scene shuffled = flipped(box, 0x9e3779b97f4a7c15ull);
  ASSERT_FALSE(analyze(shuffled).scene.consistently_oriented());
  const OrientResult r = orient_solids(shuffled);
  EXPECT_EQ(r.reoriented_objects, 1u);
  EXPECT_EQ(r.unorientable_objects, 0u);
  EXPECT_EQ(r.scene.triangles, box.triangles);  // exactly the outward box
  std::uint64_t differ = 0;
  for (std::size_t t = 0; t < box.triangles.size(); ++t) {
    differ += shuffled.triangles[t] != box.triangles[t];
  }
  EXPECT_EQ(r.flipped_triangles, differ);
  EXPECT_EQ(analyze(r.scene).sign_method, SignMethod::kPseudonormal);
}

TEST(Orient, ShuffledHollowBoxKeepsItsVoid) {
  const Scene hollow = hollow_box();
  const OrientResult r = orient_solids(flipped(hollow, 0x5555aaaa0f0f3c3cull));
  EXPECT_EQ(r.reoriented_objects, 1u);
  EXPECT_EQ(r.scene.triangles, hollow.triangles);  // outer outward, inner inward
  // One face of each shell turned (triangles 0 and 12).
  Scene one = hollow;
  for (std::size_t t : {0, 12}) std::swap(one.triangles[t][1], one.triangles[t][2]);
  EXPECT_EQ(orient_solids(one).scene.triangles, hollow.triangles);
}

TEST(Orient, InsideOutSolidsTurnAndConsistentOnesStay) {
  // Consistent and outward, or hollow (outer out, inner in): as given.
  EXPECT_EQ(orient_solids(vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1))).flipped_triangles, 0u);
  EXPECT_EQ(orient_solids(hollow_box()).flipped_triangles, 0u);
  // Consistent but inside out (CGAL's beam.off is one): every face turns.
  const Scene box = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const OrientResult a = orient_solids(flipped(box, ~0ull));
  EXPECT_EQ(a.flipped_triangles, 12u);
  EXPECT_EQ(a.scene.triangles, box.triangles);
  // An inside-out hollow part: outer shell in, void out. Turned, it is the hollow part.
  const OrientResult h = orient_solids(flipped(hollow_box(), ~0ull));
  EXPECT_EQ(h.scene.triangles, hollow_box().triangles);
  // Open: nothing to orient towards.
  const OrientResult b = orient_solids(flipped(vorotet_shapes::open_grid(3, 1.0), 0x5ull));
  EXPECT_EQ(b.flipped_triangles, 0u);
  EXPECT_EQ(b.reoriented_objects, 0u);
}

TEST(Orient, EachObjectOnItsOwn) {
  // Two objects: a shuffled box, and a box inside it that is its own consistent, outward
  // object (a solid to merge with the first, not a void of it): only the first changes.
  const Scene outer = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(3, 3, 3));
  const Scene inner = vorotet_shapes::box(Vec3(1, 1, 1), Vec3(2, 2, 2));
  const Scene both = vorotet_shapes::combine({flipped(outer, 0x3ull), inner});
  const OrientResult r = orient_solids(both);
  EXPECT_EQ(r.reoriented_objects, 1u);
  EXPECT_EQ(r.flipped_triangles, 2u);
  EXPECT_EQ(r.scene.triangles, vorotet_shapes::combine({outer, inner}).triangles);
  // An inside-out box as its own object inside another object's box: a void of that one, kept.
  const Scene void_object = vorotet_shapes::combine({outer, flipped(inner, ~0ull)});
  EXPECT_EQ(orient_solids(void_object).flipped_triangles, 0u);
}

// ------------------------------------------------------------------------------------------------
// check_closed_mesh against meshes broken on purpose.
// ------------------------------------------------------------------------------------------------

TEST(MeshCheck, BoxIsValidAndEachBreakIsNamed) {
  const Scene box = vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 1, 1), 2);
  const MeshCheck ok = check_closed_mesh(box.vertices, box.triangles);
  EXPECT_TRUE(ok.valid()) << ok.describe();
  EXPECT_EQ(ok.describe(), "valid");
  EXPECT_EQ(ok.topology.components, 1u);

  std::vector<Tri> holed(box.triangles.begin() + 1, box.triangles.end());
  const MeshCheck hole = check_closed_mesh(box.vertices, holed);
  EXPECT_FALSE(hole.valid());
  EXPECT_EQ(hole.topology.boundary_edges, 3u);
  EXPECT_EQ(hole.describe(), "3 boundary edges");

  const Scene turned = flipped(box, 0x1ull);
  const MeshCheck inconsistent = check_closed_mesh(turned.vertices, turned.triangles);
  EXPECT_EQ(inconsistent.topology.inconsistent_edges, 3u);
  EXPECT_FALSE(inconsistent.valid());

  // A vertex pushed through the opposite face: the faces around it cross that face.
  std::vector<Vec3> pushed = box.vertices;
  std::uint32_t corner = 0;
  for (std::uint32_t v = 0; v < pushed.size(); ++v) {
    if (pushed[v].isApprox(Vec3(0, 0, 0))) corner = v;
  }
  pushed[corner] = Vec3(1.5, 1.5, 1.5);
  const MeshCheck crossed = check_closed_mesh(pushed, box.triangles);
  EXPECT_TRUE(crossed.topology.closed());
  EXPECT_GT(crossed.self_intersecting_pairs, 0u);
  EXPECT_FALSE(crossed.valid());
  EXPECT_FALSE(crossed.intersecting_triangles.empty());
}

TEST(MeshCheck, AgreesWithAnalyzeDefects) {
  // Two interpenetrating boxes, as one triangle list: the same pairs as the scene's report.
  const Scene two =
      vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1)),
                               vorotet_shapes::box(Vec3(0.5, 0.5, 0.5), Vec3(2, 2, 2))});
  const DefectReport d = analyze(two);
  const MeshCheck c = check_closed_mesh(two.vertices, two.triangles, 1000);
  EXPECT_EQ(c.self_intersecting_pairs, d.self_intersecting_pairs);
  EXPECT_GT(c.self_intersecting_pairs, 0u);
  EXPECT_EQ(c.topology.components, 2u);
  EXPECT_TRUE(c.topology.closed());
}
