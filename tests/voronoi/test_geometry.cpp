// Point-triangle distance kernels against analytic answers (all 7 regions) and sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/fixtures.h"
#include "shapes/shapes.h"
#include "voronoi/geometry.h"

using namespace voronoi;

namespace {
// Right triangle in z = 0: A = (0,0,0), B = (1,0,0), C = (0,1,0).
const Vec3 A(0, 0, 0), B(1, 0, 0), C(0, 1, 0);

struct Case {
  Vec3 p;
  TriangleRegion region;
  Vec3 closest;
  double distance;
};
}  // namespace

TEST(Geometry, SevenRegionsAnalytic) {
  const double h = 0.5;  // height above the plane for the face case
  const std::vector<Case> cases = {
      {{0.2, 0.3, h}, TriangleRegion::kFace, {0.2, 0.3, 0}, h},
      {{-1, -2, 3}, TriangleRegion::kVertexA, A, std::sqrt(1.0 + 4 + 9)},
      {{2, -1, 0}, TriangleRegion::kVertexB, B, std::sqrt(2.0)},
      {{-1, 3, -1}, TriangleRegion::kVertexC, C, std::sqrt(1.0 + 4 + 1)},
      {{0.5, -2, 1}, TriangleRegion::kEdgeAB, {0.5, 0, 0}, std::sqrt(5.0)},
      // Edge BC: x + y = 1; point (1, 1, 0) projects to (0.5, 0.5, 0) at distance sqrt(0.5).
      {{1, 1, 2}, TriangleRegion::kEdgeBC, {0.5, 0.5, 0}, std::sqrt(0.5 + 4)},
      {{-3, 0.25, 0}, TriangleRegion::kEdgeCA, {0, 0.25, 0}, 3.0},
  };
  for (const Case& c : cases) {
    const TriangleClosest r = closest_on_triangle(c.p, A, B, C);
    EXPECT_EQ(r.region, c.region) << c.p.transpose();
    EXPECT_NEAR((r.point - c.closest).norm(), 0.0, 1e-15) << c.p.transpose();
    EXPECT_NEAR(std::sqrt(r.sq_distance), c.distance, 1e-15) << c.p.transpose();
  }
}

TEST(Geometry, TiesPreferVertexThenEdge) {
  // Exactly on a vertex and on an edge: the lower-dimensional feature wins.
  EXPECT_EQ(closest_on_triangle(B, A, B, C).region, TriangleRegion::kVertexB);
  EXPECT_EQ(closest_on_triangle(Vec3(0.5, 0, 0), A, B, C).region, TriangleRegion::kEdgeAB);
  // Beyond vertex B along the AB line: the closest point is B itself, not an edge point.
  EXPECT_EQ(closest_on_triangle(Vec3(3, 0, 0), A, B, C).region, TriangleRegion::kVertexB);
}

TEST(Geometry, DegenerateTriangleHasNoFaceRegion) {
  const Vec3 a(0, 0, 0), b(1, 1, 1), c(2, 2, 2);
  const TriangleClosest r = closest_on_triangle(Vec3(1, 0, 0), a, b, c);
  EXPECT_NE(r.region, TriangleRegion::kFace);
  double sq;
  Vec3 q;
  EXPECT_FALSE(open_triangle_candidate(Vec3(1, 0, 0), a, b, c, sq, q));
  // Distance to the segment [a, c]: point (1,0,0), line through 0 with direction (1,1,1)/sqrt3.
  EXPECT_NEAR(std::sqrt(r.sq_distance), std::sqrt(1.0 - 1.0 / 3.0), 1e-15);
}

TEST(Geometry, AgainstSampledMinimum) {
  std::mt19937_64 rng(vorotet_test::seed_for("Geometry.AgainstSampledMinimum"));
  std::uniform_real_distribution<double> u(-2, 2);
  const int kSamples = 300;  // barycentric grid on the triangle
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p(u(rng), u(rng), u(rng));
    const TriangleClosest r = closest_on_triangle(p, a, b, c);
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= kSamples; ++i) {
      for (int j = 0; i + j <= kSamples; ++j) {
        const double s = double(i) / kSamples, t = double(j) / kSamples;
        const Vec3 q = a + s * (b - a) + t * (c - a);
        best = std::min(best, (p - q).squaredNorm());
      }
    }
    // Exact answer never above the sampled minimum, and within the sampling resolution of it.
    const double spacing = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}) / kSamples;
    EXPECT_LE(std::sqrt(r.sq_distance), std::sqrt(best) + 1e-12) << "trial " << trial;
    EXPECT_GE(std::sqrt(r.sq_distance), std::sqrt(best) - spacing) << "trial " << trial;
    // The closest point lies on the triangle (barycentrics in [0, 1]).
    const Vec3 n = (b - a).cross(c - a);
    EXPECT_NEAR((r.point - a).dot(n) / n.norm(), 0.0, 1e-12);
  }
}

TEST(Geometry, SolidAngleOfClosedSurface) {
  const auto s = vorotet_shapes::tetrahedron();
  auto wn = [&](const Vec3& p) {
    double sum = 0;
    for (const auto& t : s.triangles) {
      sum += solid_angle(p, s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]);
    }
    return sum / (4 * M_PI);
  };
  EXPECT_NEAR(wn(Vec3(0.1, 0.05, -0.1)), 1.0, 1e-12);
  EXPECT_NEAR(wn(Vec3(3, 1, 2)), 0.0, 1e-12);
}
