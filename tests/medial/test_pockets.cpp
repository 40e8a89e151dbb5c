// The offsets' pocket tests (libmedial/src/offset/pockets.h, docs/offset.md Refinement 2b)
// against independent answers: CGAL's exact triangle-tetrahedron intersection, the distance
// sampled densely over the leaf, and a slab whose distance field is known in closed form.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "offset/pockets.h"
#include "shapes/shapes.h"

namespace {

using voronoi::Scene;
using voronoi::SiteId;
using voronoi::Vec3;

/// A leaf of a grid over `sites` with the given corners: each corner's exact nearest site, and
/// every site as its label set (sound for any cell).
struct Leaf {
  std::array<voronoi::Corner, 4> corners;
  voronoi::Cell cell;
  std::vector<SiteId> labels;
  Leaf(const voronoi::SiteSet& sites, const std::array<Vec3, 4>& x) {
    for (SiteId s = 0; s < sites.size(); ++s) labels.push_back(s);
    for (int k = 0; k < 4; ++k) {
      const voronoi::SiteCandidate b = sites.nearest_among(labels, x[k]);
      corners[k].position = x[k];
      corners[k].site = b.site;
      corners[k].sq_distance = b.sq;
      corners[k].closest = b.point;
    }
  }
  voronoi::CellView view() const {
    return {cell, {&corners[0], &corners[1], &corners[2], &corners[3]}, labels, 0};
  }
};

double distance(const voronoi::SiteSet& sites, const std::vector<SiteId>& all, const Vec3& p) {
  return std::sqrt(sites.nearest_among(all, p).sq);
}

/// The largest distance to the input over points of the tet on a barycentric grid of step 1/n.
double sampled_max(const voronoi::SiteSet& sites, const Leaf& leaf, int n) {
  double best = 0.0;
  for (int a = 0; a <= n; ++a) {
    for (int b = 0; a + b <= n; ++b) {
      for (int c = 0; a + b + c <= n; ++c) {
        const int d = n - a - b - c;
        const Vec3 p = (a * leaf.corners[0].position + b * leaf.corners[1].position +
                        c * leaf.corners[2].position + d * leaf.corners[3].position) /
                       n;
        best = std::max(best, distance(sites, leaf.labels, p));
      }
    }
  }
  return best;
}

std::array<Vec3, 4> random_tet(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  std::array<Vec3, 4> x;
  for (auto& p : x) p = Vec3(u(rng), u(rng), u(rng));
  return x;
}

// Between two parallel faces z = 0 and z = 1 (each one big triangle facing the other), d is
// min(z, 1 - z): over a tet whose corners lie at z = 0.1, 0.2, 0.8, 0.9, its largest value is
// 0.5, which the bound finds exactly (the largest corner value of either face's distance, the
// bound the pocket test improved on, is 0.9).
TEST(Pockets, FarBoundIsExactBetweenTwoFlatFaces) {
  const Scene slab = vorotet_shapes::combine(
      {vorotet_shapes::make_scene({Vec3(-50, -50, 0), Vec3(50, -50, 0), Vec3(0, 80, 0)},
                                  {{0, 1, 2}}, "bottom"),
       vorotet_shapes::make_scene({Vec3(-50, -50, 1), Vec3(0, 80, 1), Vec3(50, -50, 1)},
                                  {{0, 1, 2}}, "top")});
  const voronoi::SiteSet sites(slab);
  const Leaf leaf(
      sites, {Vec3(0.1, 0.3, 0.1), Vec3(0.7, 0.2, 0.8), Vec3(0.2, 0.9, 0.2), Vec3(0.6, 0.6, 0.9)});
  EXPECT_NEAR(sampled_max(sites, leaf, 40), 0.5, 1e-12);
  EXPECT_TRUE(medial::detail::may_exceed(sites, leaf.view(), 0.5 - 1e-9));
  EXPECT_FALSE(medial::detail::may_exceed(sites, leaf.view(), 0.5 + 1e-9));
}

// Soundness on random input: whenever some point of the leaf is farther than R, the bound says
// so (R just under the sampled largest distance). Random triangles and tets around them.
TEST(Pockets, FarBoundNeverMissesAFartherPoint) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int told = 0, cases = 0;
  for (int scene_i = 0; scene_i < 20; ++scene_i) {
    std::vector<Vec3> v;
    std::vector<voronoi::Tri> t;
    for (int k = 0; k < 6; ++k) {
      for (int c = 0; c < 3; ++c) v.push_back(Vec3(u(rng), u(rng), u(rng)));
      t.push_back({std::uint32_t(3 * k), std::uint32_t(3 * k + 1), std::uint32_t(3 * k + 2)});
    }
    const Scene scene = vorotet_shapes::make_scene(v, t);
    const voronoi::SiteSet sites(scene);
    for (int tet_i = 0; tet_i < 20; ++tet_i) {
      const Leaf leaf(sites, random_tet(rng, -0.2, 1.2));
      const double far = sampled_max(sites, leaf, 12);
      ++cases;
      told += medial::detail::may_exceed(sites, leaf.view(), far * (1.0 - 1e-9));
    }
  }
  EXPECT_EQ(told, cases);
}

// The near test against CGAL's exact triangle-tetrahedron intersection: it may say "meets" only
// where the two are within its slack, and must whenever they meet. Random configurations meet
// about half the time and are never that close, so the answers agree exactly.
TEST(Pockets, MeetsInputAsCgalSays) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int meets = 0;
  for (int i = 0; i < 2000; ++i) {
    std::vector<Vec3> v;
    for (int c = 0; c < 3; ++c) v.push_back(Vec3(u(rng), u(rng), u(rng)));
    const Scene scene = vorotet_shapes::make_scene(v, {{0, 1, 2}});
    const voronoi::SiteSet sites(scene);
    const std::array<Vec3, 4> x = random_tet(rng, 0.0, 1.0);
    const Leaf leaf(sites, x);
    auto P = [](const Vec3& p) { return K::Point_3(p.x(), p.y(), p.z()); };
    const K::Tetrahedron_3 tet(P(x[0]), P(x[1]), P(x[2]), P(x[3]));
    const K::Triangle_3 tri(P(v[0]), P(v[1]), P(v[2]));
    const bool exact = CGAL::do_intersect(tri, tet);
    meets += exact;
    EXPECT_EQ(medial::detail::may_meet_input(sites, leaf.view(), 1e-12), exact) << "case " << i;
  }
  EXPECT_GT(meets, 200);
  EXPECT_LT(meets, 1800);
}

}  // namespace
