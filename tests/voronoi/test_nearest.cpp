// Nearest feature: hierarchy vs brute force (bit for bit), vs per-triangle closed distances
// (an independent code path), label ties, signs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <tbb/parallel_for.h>

#include "common/fixtures.h"
#include "shapes/shapes.h"
#include "voronoi/defects.h"
#include "voronoi/nearest.h"
#include "voronoi/read_scene.h"

using namespace voronoi;

namespace {

// Independent oracle: the minimum over all closed triangles of closest_on_triangle.
double oracle_distance(const Scene& s, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Tri& t : s.triangles) {
    best = std::min(best, closest_on_triangle(p, s.vertices[t[0]], s.vertices[t[1]],
                                              s.vertices[t[2]]).sq_distance);
  }
  return std::sqrt(best);
}

struct Mismatches {
  std::size_t site = 0, distance = 0, oracle = 0;
};

Mismatches compare_on(const Scene& s, std::size_t n, std::uint64_t seed, bool with_oracle,
                      bool use_grid = false) {
  const SiteSet sites(s);
  NearestOptions options;
  options.use_grid = use_grid;
  const NearestQuery q(sites, SignMethod::kPseudonormal, options);
  std::mt19937_64 rng(seed);
  const std::vector<Vec3> pts = vorotet_test::random_points(s, n, 0.1, rng);
  const double L = s.diagonal();
  std::vector<char> bad_site(n, 0), bad_dist(n, 0), bad_oracle(n, 0);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    const Nearest a = q.nearest_unsigned(pts[i]);
    const Nearest b = nearest_brute_force(sites, pts[i]);
    bad_site[i] = a.site != b.site || a.triangle != b.triangle || a.object != b.object;
    bad_dist[i] = a.distance != b.distance || a.closest != b.closest;
    if (with_oracle) bad_oracle[i] = std::abs(a.distance - oracle_distance(s, pts[i])) > 1e-12 * L;
  });
  Mismatches m;
  for (std::size_t i = 0; i < n; ++i) {
    m.site += bad_site[i];
    m.distance += bad_dist[i];
    m.oracle += bad_oracle[i];
  }
  return m;
}

}  // namespace

TEST(Nearest, MatchesBruteForceOnGeneratedShapes) {
  const std::uint64_t seed = vorotet_test::seed_for("Nearest.MatchesBruteForceOnGeneratedShapes");
  const std::vector<Scene> shapes = {
      vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 2, 3), 4),
      vorotet_shapes::uv_sphere(Vec3(0.3, 0.2, 0.1), 2.0, 12, 24),
      vorotet_shapes::open_grid(10, 5.0),
      vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(2, 2, 2)),
                               vorotet_shapes::uv_sphere(Vec3(2, 2, 2), 1.0, 8, 16)}),
      // Large coordinates with small features.
      vorotet_shapes::uv_sphere(Vec3(1e6, -2e6, 3e6), 0.01, 8, 16),
  };
  std::size_t total = 0;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const Mismatches m = compare_on(shapes[k], 20000, seed + k, true, k % 2 == 1);
    EXPECT_EQ(m.site, 0u) << "shape " << k;
    EXPECT_EQ(m.distance, 0u) << "shape " << k;
    EXPECT_EQ(m.oracle, 0u) << "shape " << k;
    total += 20000;
  }
  EXPECT_EQ(total, 100000u);
}

TEST(Nearest, MatchesBruteForceOnDemoMeshes) {
  const auto paths = vorotet_test::demo_meshes({"fandisk", "elephant", "knot1", "mushroom"});
  if (paths.empty()) GTEST_SKIP() << "CGAL demo meshes not unpacked (scripts/setup.sh)";
  const std::uint64_t seed = vorotet_test::seed_for("Nearest.MatchesBruteForceOnDemoMeshes");
  for (const auto& path : paths) {
    const std::vector<std::string> files{path};
    const ReadResult r = read_scene(files);
    ASSERT_TRUE(r.error.ok()) << r.error.describe();
    const Mismatches m = compare_on(r.scene, 2500, seed, true, false);
    EXPECT_EQ(m.site, 0u) << path;
    EXPECT_EQ(m.distance, 0u) << path;
    EXPECT_EQ(m.oracle, 0u) << path;
  }
}

TEST(NearestSlow, HundredThousandPointsOnDemoMeshes) {
  const auto paths = vorotet_test::demo_meshes({"fandisk", "armadillo", "bunny00"});
  if (paths.empty()) GTEST_SKIP() << "CGAL demo meshes not unpacked (scripts/setup.sh)";
  const std::uint64_t seed = vorotet_test::seed_for("NearestSlow.HundredThousandPointsOnDemoMeshes");
  for (const auto& path : paths) {
    const std::vector<std::string> files{path};
    const ReadResult r = read_scene(files);
    ASSERT_TRUE(r.error.ok()) << r.error.describe();
    const Mismatches m = compare_on(r.scene, 100000, seed, false, true);
    EXPECT_EQ(m.site, 0u) << path;
    EXPECT_EQ(m.distance, 0u) << path;
  }
}

TEST(Nearest, LabelTiesOnSharedVerticesAndEdges) {
  const Scene s = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const SiteSet sites(s);
  const NearestQuery q(sites, SignMethod::kPseudonormal);
  // Beyond a corner along its diagonal: every incident edge and face is equally near at the
  // corner; the label is the vertex.
  Nearest n = q.nearest(Vec3(2, 2, 2));
  EXPECT_EQ(n.kind, SiteKind::kVertex);
  EXPECT_EQ(n.closest, Vec3(1, 1, 1));
  EXPECT_DOUBLE_EQ(n.distance, std::sqrt(3.0));
  // Off the middle of a box edge: the two faces' closest points are on the edge: label the edge.
  n = q.nearest(Vec3(0.5, 2, 2));
  EXPECT_EQ(n.kind, SiteKind::kEdge);
  EXPECT_EQ(sites.site(n.site).v[0] != sites.site(n.site).v[1], true);
  EXPECT_NEAR((n.closest - Vec3(0.5, 1, 1)).norm(), 0.0, 1e-15);
  // On a face diagonal (shared edge of two coplanar triangles): the diagonal edge, not a face.
  n = q.nearest(Vec3(0.5, 0.5, 3));
  EXPECT_EQ(n.kind, SiteKind::kEdge);
  EXPECT_DOUBLE_EQ(n.distance, 2.0);
  // Inside, equidistant to two opposite faces: lowest id wins, and brute force agrees.
  const Vec3 centre(0.5, 0.5, 0.5);
  n = q.nearest(centre);
  const Nearest b = nearest_brute_force(sites, centre);
  EXPECT_EQ(n.site, b.site);
  EXPECT_DOUBLE_EQ(n.distance, 0.5);
  EXPECT_LT(n.signed_distance, 0.0);
}

TEST(Nearest, SignsOnClosedAndDefectiveMeshes) {
  Scene s = vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 1, 1), 2);
  std::mt19937_64 rng(vorotet_test::seed_for("Nearest.SignsOnClosedAndDefectiveMeshes"));
  const auto pts = vorotet_test::random_points(s, 2000, 0.2, rng);
  auto inside = [](const Vec3& p) { return (p.array() > 0).all() && (p.array() < 1).all(); };
  for (int variant = 0; variant < 2; ++variant) {
    if (variant == 1) std::swap(s.triangles[0][1], s.triangles[0][2]);  // one flipped face
    const SiteSet sites(s);
    const DefectReport d = analyze_defects(s, sites);
    EXPECT_EQ(d.sign_method, variant == 0 ? SignMethod::kPseudonormal : SignMethod::kWindingNumber);
    const NearestQuery q(sites, d.sign_method);
    std::size_t wrong = 0, excused = 0;
    for (const Vec3& p : pts) {
      const Nearest n = q.nearest(p);
      EXPECT_EQ(std::abs(n.signed_distance), n.distance);
      if ((n.signed_distance < 0) == inside(p)) continue;
      // A flipped face changes the winding number by 2 * omega / (4 pi), omega its solid angle
      // at p: the sign can only be wrong where |omega| >= pi (p close to the flipped face).
      const auto& t = s.triangles[0];
      const double omega = solid_angle(p, s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]);
      if (variant == 1 && std::abs(omega) >= M_PI * (1 - 1e-9)) {
        ++excused;
      } else {
        ++wrong;
      }
    }
    std::printf("  variant %d: %zu points near the flipped face signed wrong (expected)\n",
                variant, excused);
    EXPECT_EQ(wrong, 0u) << "variant " << variant;
  }
}

TEST(Nearest, GridAndHierarchyAgreeBitForBit) {
  const std::uint64_t seed = vorotet_test::seed_for("Nearest.GridAndHierarchyAgreeBitForBit");
  const Scene s =
      vorotet_shapes::combine({vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 2, 3), 3),
                               vorotet_shapes::uv_sphere(Vec3(3, 1, 1), 0.5, 8, 12)});
  const SiteSet sites(s);
  NearestOptions grid;
  grid.use_grid = true;
  const NearestQuery a(sites, SignMethod::kPseudonormal, grid);
  const NearestQuery b(sites, SignMethod::kPseudonormal);
  std::mt19937_64 rng(seed);
  std::size_t differ = 0;
  for (const Vec3& p : vorotet_test::random_points(s, 50000, 0.3, rng)) {  // some outside
    const Nearest x = a.nearest(p), y = b.nearest(p);
    differ += x.site != y.site || x.distance != y.distance || x.signed_distance != y.signed_distance ||
              x.closest != y.closest;
  }
  EXPECT_EQ(differ, 0u);
}
