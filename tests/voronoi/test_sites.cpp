// Site ids, kinds, owners, incidence, degenerate and duplicated faces.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "common/fixtures.h"
#include "shapes/shapes.h"
#include "voronoi/nearest.h"
#include "voronoi/sites.h"

using namespace voronoi;
using vorotet_shapes::make_scene;

TEST(Sites, BoxCountsAndIncidence) {
  const Scene s = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3));
  const SiteSet sites(s);
  // Euler: V - E + F = 2 for the triangulated box: 8 - 18 + 12.
  EXPECT_EQ(sites.num_vertices(), 8u);
  EXPECT_EQ(sites.num_edges(), 18u);
  EXPECT_EQ(sites.num_faces(), 12u);
  EXPECT_EQ(sites.size(), 38u);
  // Ids: vertices, then edges, then faces.
  for (SiteId id = 0; id < sites.size(); ++id) {
    const SiteKind expect =
        id < 8 ? SiteKind::kVertex : (id < 26 ? SiteKind::kEdge : SiteKind::kFace);
    EXPECT_EQ(sites.kind(id), expect);
  }
  // Every edge bounds two faces on a closed mesh; every face lists it back.
  for (SiteId e = sites.first_edge(); e < sites.first_face(); ++e) {
    ASSERT_EQ(sites.edge_faces(e).size(), 2u);
    for (SiteId f : sites.edge_faces(e)) {
      const auto& fv = sites.site(f).v;
      int hits = 0;
      for (auto v : fv) hits += v == sites.site(e).v[0] || v == sites.site(e).v[1];
      EXPECT_EQ(hits, 2);
    }
  }
  // Incidence sums: each edge has two endpoints, each face three corners.
  std::size_t ve = 0, vf = 0;
  for (SiteId v = 0; v < sites.num_vertices(); ++v) {
    ve += sites.vertex_edges(v).size();
    vf += sites.vertex_faces(v).size();
  }
  EXPECT_EQ(ve, 2u * sites.num_edges());
  EXPECT_EQ(vf, 3u * sites.num_faces());
  // Triangle -> sites: the face site of triangle t is t (no degenerate, no duplicate).
  for (std::uint32_t t = 0; t < s.triangles.size(); ++t) {
    EXPECT_EQ(sites.triangle_sites(t)[6], sites.first_face() + t);
    EXPECT_EQ(sites.site(sites.first_face() + t).triangle, t);
  }
}

TEST(Sites, DegenerateFaceContributesNoFaceSite) {
  // Triangle 1 is collinear (zero area), triangle 2 has a repeated corner.
  Scene s =
      make_scene({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}}, {{0, 1, 2}, {0, 1, 3}, {2, 2, 0}});
  const SiteSet sites(s);
  EXPECT_EQ(sites.num_faces(), 1u);
  EXPECT_TRUE(sites.triangle_degenerate(1));
  EXPECT_TRUE(sites.triangle_degenerate(2));
  EXPECT_FALSE(sites.triangle_degenerate(0));
  // Edges: 01, 02, 12, 03, 13 (the repeated-corner triangle adds none new).
  EXPECT_EQ(sites.num_edges(), 5u);
  EXPECT_EQ(sites.triangle_sites(2)[3], kNoSite);  // edge (2,2)
}

TEST(Sites, DuplicatedFaceContributesOneSite) {
  Scene s = make_scene({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {2, 1, 0}, {1, 2, 0}});
  const SiteSet sites(s);
  EXPECT_EQ(sites.num_faces(), 1u);
  EXPECT_EQ(sites.triangle_sites(1)[6], sites.triangle_sites(0)[6]);
  EXPECT_EQ(sites.triangle_sites(2)[6], sites.triangle_sites(0)[6]);
  EXPECT_EQ(sites.site(sites.first_face()).triangle, 0u);
}

TEST(Sites, OwnersFollowObjects) {
  const Scene s = vorotet_shapes::combine(
      {vorotet_shapes::tetrahedron(), vorotet_shapes::box(Vec3(3, 0, 0), Vec3(4, 1, 1))});
  const SiteSet sites(s);
  EXPECT_EQ(sites.num_vertices(), 12u);
  for (SiteId id = 0; id < sites.size(); ++id) {
    const auto& site = sites.site(id);
    EXPECT_EQ(site.object, s.triangle_object[site.triangle]);
    const bool in_box = sites.point(site.v[0]).x() > 2;
    EXPECT_EQ(site.object, in_box ? 1u : 0u);
  }
}

TEST(Sites, PseudonormalsOfBoxPointOutward) {
  const Scene s = vorotet_shapes::box(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  const SiteSet sites(s);
  for (SiteId v = 0; v < sites.num_vertices(); ++v) {
    // A cube corner's angle-weighted pseudonormal is the diagonal direction.
    const Vec3 expect = sites.point(v).normalized();
    EXPECT_NEAR((sites.pseudonormal(v) - expect).norm(), 0.0, 1e-12);
  }
  for (SiteId f = sites.first_face(); f < sites.size(); ++f) {
    const auto& v = sites.site(f).v;
    const Vec3 centroid = (sites.point(v[0]) + sites.point(v[1]) + sites.point(v[2])) / 3;
    EXPECT_GT(sites.pseudonormal(f).dot(centroid), 0.0);
  }
}

TEST(Sites, NearestAmongPrunedAndHintedIsTheBruteForceLabel) {
  // nearest_among skips sites whose bounding sphere is farther than the best so far and offers a
  // hint first: neither may change the answer, bit for bit, in any id order, near or far from
  // the surface (ties: points on the sphere's axis are equidistant to a fan of faces).
  const Scene s = vorotet_shapes::uv_sphere(Vec3(0.1, -0.2, 0.3), 1.0, 7, 11);
  const SiteSet sites(s);
  std::vector<SiteId> ids(sites.size());
  for (SiteId i = 0; i < sites.size(); ++i) ids[i] = i;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::uniform_int_distribution<SiteId> any(0, static_cast<SiteId>(sites.size() - 1));
  std::vector<Vec3> points = {Vec3(0.1, -0.2, 0.3), Vec3(0.1, -0.2, 2.0), Vec3(0.1, -0.2, -1.5)};
  for (int i = 0; i < 400; ++i) points.push_back(Vec3(u(rng), u(rng), u(rng)));
  for (const Vec3& p : points) {
    const Nearest brute = nearest_brute_force(sites, p);
    std::shuffle(ids.begin(), ids.end(), rng);
    for (SiteId hint : {kNoSite, any(rng), brute.site}) {
      const SiteCandidate got = sites.nearest_among(ids, p, hint);
      ASSERT_EQ(got.site, brute.site) << "hint " << hint;
      ASSERT_EQ(std::sqrt(got.sq), brute.distance);
    }
  }
}

TEST(Sites, NearestAmongFaceBoundKeepsSliversHugeFacesAndFarCoordinates) {
  // nearest_among also skips a face when a lower bound from its plane and ball (the slab its
  // corners span about the plane, for rounding) exceeds the best so far. Faces where that bound
  // is delicate: needles and slivers (normals from near-parallel edges), a face 1e6 times larger
  // than the gaps to it, all 1e6 from the origin; points at 1e-9 to 1e2 from them, many on
  // ties between coplanar faces. The answer must stay the brute force's, bit for bit.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 far(1e6, -2e6, 3e5);
  std::vector<Vec3> v;
  std::vector<Tri> t;
  auto add = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const auto i = static_cast<std::uint32_t>(v.size());
    v.push_back(far + a);
    v.push_back(far + b);
    v.push_back(far + c);
    t.push_back({i, i + 1, i + 2});
  };
  add(Vec3(-1e3, -1e3, 0), Vec3(1e3, -1e3, 0), Vec3(0, 1e3, 0));  // huge
  add(Vec3(-1e3, -1e3, 0), Vec3(0, 1e3, 0), Vec3(-1e3, 1e3, 0));  // coplanar neighbour
  for (int i = 0; i < 60; ++i) {
    const Vec3 a(u(rng), u(rng), u(rng)), d = Vec3(u(rng), u(rng), u(rng)).normalized();
    const Vec3 side = d.cross(Vec3(u(rng), u(rng), u(rng))).normalized();
    const double height = std::pow(10.0, -1.0 - 7.0 * (i % 8) / 7.0);  // 0.1 .. 1e-8
    add(a, a + d, a + 0.5 * d + height * side);                        // sliver
    add(a, a + 1e-3 * d, a + 2.0 * side);                              // needle
  }
  const Scene s = make_scene(v, t);
  const SiteSet sites(s);
  std::vector<SiteId> ids(sites.size());
  for (SiteId i = 0; i < sites.size(); ++i) ids[i] = i;
  std::size_t checked = 0;
  for (int i = 0; i < 3000; ++i) {
    // Near a random corner, at a random scale, or above the huge face.
    const Vec3 x = v[static_cast<std::size_t>(i) % v.size()];
    const double scale = std::pow(10.0, -9.0 + 11.0 * (i % 12) / 11.0);
    const Vec3 p = i % 5 == 0 ? Vec3(far + Vec3(300.0 * u(rng), 300.0 * u(rng), scale * u(rng)))
                              : Vec3(x + scale * Vec3(u(rng), u(rng), u(rng)));
    const Nearest brute = nearest_brute_force(sites, p);
    std::shuffle(ids.begin(), ids.end(), rng);
    const SiteCandidate got = sites.nearest_among(ids, p);
    ASSERT_EQ(got.site, brute.site) << "point " << i;
    ASSERT_EQ(std::sqrt(got.sq), brute.distance) << "point " << i;
    ++checked;
  }
  EXPECT_EQ(checked, 3000u);
}
