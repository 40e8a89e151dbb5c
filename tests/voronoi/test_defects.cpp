// `info`'s defect counts on meshes whose defects were built on purpose.
#include <gtest/gtest.h>

#include "common/fixtures.h"
#include "voronoi/defects.h"

using namespace voronoi;
using vorotet_test::make_scene;

namespace {
DefectReport analyze(const Scene& s) {
  const SiteSet sites(s);
  return analyze_defects(s, sites);
}
}  // namespace

TEST(Defects, CleanBoxHasNone) {
  const DefectReport d = analyze(vorotet_test::subdivided_box(Vec3(0, 0, 0), Vec3(1, 1, 1), 3));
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
  const DefectReport d = analyze(vorotet_test::open_grid(4, 1.0));
  EXPECT_EQ(d.scene.boundary_edges, 16u);  // 4 sides x 4 segments
  EXPECT_FALSE(d.scene.closed());
  EXPECT_EQ(d.sign_method, SignMethod::kWindingNumber);
}

TEST(Defects, FlippedFaceIsInconsistent) {
  Scene s = vorotet_test::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  std::swap(s.triangles[0][1], s.triangles[0][2]);
  const DefectReport d = analyze(s);
  EXPECT_EQ(d.scene.inconsistent_edges, 3u);  // the flipped triangle's three edges
  EXPECT_TRUE(d.scene.closed());
  EXPECT_EQ(d.sign_method, SignMethod::kWindingNumber);
}

TEST(Defects, DuplicateAndDegenerate) {
  Scene s = vorotet_test::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  s.triangles.push_back(s.triangles[3]);                       // duplicate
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
  Scene a = vorotet_test::tetrahedron();
  std::vector<Vec3> V = a.vertices;
  std::vector<Tri> T = a.triangles;
  for (int i = 1; i < 4; ++i) V.push_back(Vec3(2, 2, 2) - (a.vertices[i] - a.vertices[0]) + Vec3::Zero());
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
  const Scene s = vorotet_test::combine({vorotet_test::box(Vec3(0, 0, 0), Vec3(2, 2, 2)),
                                         vorotet_test::box(Vec3(1, 1, 1), Vec3(3, 3, 3))});
  const DefectReport d = analyze(s);
  EXPECT_GT(d.self_intersecting_pairs, 0u);
  EXPECT_EQ(d.scene.components, 2u);
  EXPECT_EQ(d.objects.size(), 2u);
  EXPECT_TRUE(d.objects[0].closed() && d.objects[1].closed());
  EXPECT_EQ(d.sign_method, SignMethod::kWindingNumber);
  for (const auto& [t0, t1] : d.intersecting_triangles) EXPECT_LT(t0, t1);
}

TEST(Defects, CoplanarOverlapAcrossSharedEdgeIntersects) {
  // Two triangles on edge (0,1), both on the same side in the same plane: they overlap.
  Scene s = make_scene({{0, 0, 0}, {1, 0, 0}, {0.2, 1, 0}, {0.8, 1, 0}}, {{0, 1, 2}, {1, 0, 3}});
  EXPECT_EQ(analyze(s).self_intersecting_pairs, 1u);
  // Same plane, opposite sides: a flat crease-free pair, no intersection.
  Scene t = make_scene({{0, 0, 0}, {1, 0, 0}, {0.2, 1, 0}, {0.8, -1, 0}}, {{0, 1, 2}, {1, 0, 3}});
  EXPECT_EQ(analyze(t).self_intersecting_pairs, 0u);
}
