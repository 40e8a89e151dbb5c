// solid_union: overlapping closed solids replaced by their union's boundary, everything else
// kept; checked by volumes (analytic), topology and the defect report of the result.
#include <gtest/gtest.h>

#include "common/fixtures.h"
#include "shapes/shapes.h"
#include "voronoi/defects.h"
#include "voronoi/solid_union.h"

using namespace voronoi;
using vorotet_shapes::box;
using vorotet_shapes::combine;

namespace {

/// Signed volume enclosed by the triangles (divergence theorem).
double volume(const Scene& s, std::uint32_t first = 0, std::uint32_t count = ~0u) {
  double v = 0.0;
  const std::uint32_t end =
      std::min<std::uint64_t>(s.triangles.size(), std::uint64_t(first) + count);
  for (std::uint32_t t = first; t < end; ++t) {
    const Tri& f = s.triangles[t];
    v += s.vertices[f[0]].dot(s.vertices[f[1]].cross(s.vertices[f[2]])) / 6.0;
  }
  return v;
}
double object_volume(const Scene& s, std::size_t o) {
  return volume(s, s.objects[o].first_triangle, s.objects[o].triangle_count);
}

/// A closed, manifold, oriented mesh free of self-intersections (so pseudonormals are valid).
void expect_clean(const Scene& s) {
  const SiteSet sites(s);
  const DefectReport d = analyze_defects(s, sites);
  EXPECT_TRUE(d.scene.closed() && d.scene.manifold() && d.scene.consistently_oriented());
  EXPECT_EQ(d.self_intersecting_pairs, 0u);
  EXPECT_EQ(d.sign_method, SignMethod::kPseudonormal);
}

Scene reversed(Scene s) {
  for (Tri& t : s.triangles) std::swap(t[1], t[2]);
  return s;
}

}  // namespace

TEST(SolidUnion, DisjointSolidsStayAsTheyAre) {
  const Scene s = combine({box(Vec3(0, 0, 0), Vec3(1, 1, 1)), box(Vec3(2, 0, 0), Vec3(3, 1, 1))});
  const SolidUnionResult r = solid_union(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.merged_objects, 0u);
  EXPECT_TRUE(r.scene.triangles.empty());
}

TEST(SolidUnion, OverlappingBoxesBecomeTheirUnion) {
  const Scene s =
      combine({box(Vec3(0, 0, 0), Vec3(1, 1, 1)), box(Vec3(0.6, 0.3, 0.2), Vec3(1.5, 0.8, 1.3))});
  const SolidUnionResult r = solid_union(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.merged_objects, 2u);
  EXPECT_EQ(r.groups, 1u);
  ASSERT_EQ(r.scene.objects.size(), 1u);
  EXPECT_NEAR(volume(r.scene), 1.0 + 0.9 * 0.5 * 1.1 - 0.4 * 0.5 * 0.8, 1e-12);
  EXPECT_EQ(r.scene.triangle_object.size(), r.scene.triangles.size());
  EXPECT_EQ(r.scene.triangle_source.size(), r.scene.triangles.size());
  expect_clean(r.scene);
}

TEST(SolidUnion, ASolidInsideAnotherDisappears) {
  const Scene s =
      combine({box(Vec3(0.2, 0.2, 0.2), Vec3(0.4, 0.5, 0.6)), box(Vec3(0, 0, 0), Vec3(1, 1, 1))});
  const SolidUnionResult r = solid_union(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.merged_objects, 2u);
  ASSERT_EQ(r.scene.objects.size(), 1u);
  EXPECT_NEAR(volume(r.scene), 1.0, 1e-12);
  expect_clean(r.scene);
}

TEST(SolidUnion, VoidsOpenSurfacesAndOtherShellsAreKept) {
  // A hollow box (outer shell and an inward-facing inner one, one object), an open square
  // crossing a solid box, and a two-shell object whose second shell overlaps nothing.
  const Scene hollow = combine(
      {box(Vec3(0, 0, 0), Vec3(1, 1, 1)), reversed(box(Vec3(0.3, 0.3, 0.3), Vec3(0.7, 0.7, 0.7)))});
  Scene one = hollow;  // as one object with two shells
  one.objects.resize(1);
  one.objects[0].triangle_count = static_cast<std::uint32_t>(one.triangles.size());
  std::fill(one.triangle_object.begin(), one.triangle_object.end(), 0u);
  SolidUnionResult r = solid_union(one);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.merged_objects, 0u);

  // A box floating in the hollow box's void: inside the outer shell, yet not in the material.
  r = solid_union(combine({one, box(Vec3(0.4, 0.4, 0.4), Vec3(0.6, 0.6, 0.6))}));
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.merged_objects, 0u);

  Scene grid = vorotet_shapes::open_grid(3, 2.0);  // z = 0, crossing the box below
  const Scene crossed = combine({box(Vec3(0.5, 0.5, -0.5), Vec3(1.5, 1.5, 0.5)), grid});
  r = solid_union(crossed);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.merged_objects, 0u);

  // Object 0: a box overlapping object 1, and a far box. The union comes first, then object
  // 0 keeps its far shell.
  Scene two_shells =
      combine({box(Vec3(0, 0, 0), Vec3(1, 1, 1)), box(Vec3(5, 0, 0), Vec3(6, 2, 1))});
  two_shells.objects.resize(1);
  two_shells.objects[0].triangle_count = static_cast<std::uint32_t>(two_shells.triangles.size());
  std::fill(two_shells.triangle_object.begin(), two_shells.triangle_object.end(), 0u);
  const Scene mixed = combine({two_shells, box(Vec3(0.5, 0.5, 0.5), Vec3(1.5, 1.5, 1.5))});
  r = solid_union(mixed);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.merged_objects, 2u);
  ASSERT_EQ(r.scene.objects.size(), 2u);
  EXPECT_NEAR(object_volume(r.scene, 0), 2.0 - 0.125, 1e-12);
  EXPECT_NEAR(object_volume(r.scene, 1), 2.0, 1e-12);
  EXPECT_EQ(r.scene.objects[1].name, mixed.objects[0].name);
  EXPECT_EQ(r.scene.objects[1].triangle_count, 12u);
  expect_clean(r.scene);
}

TEST(SolidUnion, AChainOfOverlapsIsOneGroup) {
  // A meets B, B meets C, A and C apart: one union of three.
  const Scene s =
      combine({box(Vec3(0, 0, 0), Vec3(1, 1, 1)), box(Vec3(0.5, 0.25, 0.25), Vec3(2.5, 0.75, 0.75)),
               box(Vec3(2, 0, 0), Vec3(3, 1, 1))});
  const SolidUnionResult r = solid_union(s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.merged_objects, 3u);
  EXPECT_EQ(r.groups, 1u);
  ASSERT_EQ(r.scene.objects.size(), 1u);
  EXPECT_NEAR(volume(r.scene), 1.0 + 0.5 + 1.0 - 2 * 0.125, 1e-12);  // two overlaps of 0.125
  expect_clean(r.scene);
}
