// Distance fields: every sample equals the brute-force exact distance (as float), bands,
// signs, determinism across thread counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "common/fixtures.h"
#include "shapes/shapes.h"
#include "voronoi/distance_field.h"
#include "voronoi/nearest.h"

using namespace voronoi;

namespace {

void expect_exact(const Scene& s, int resolution, double band, bool with_sites) {
  const SiteSet sites(s);
  DistanceFieldOptions opt;
  opt.grid = grid_for(s, resolution, 0.0, 0.1);
  opt.band = band;
  opt.closest_site = with_sites;
  const DistanceFieldResult r = distance_field(s, sites, opt);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  ASSERT_EQ(r.values.size(), opt.grid.size());
  std::size_t wrong = 0, inside_band = 0;
  const auto& g = opt.grid;
  for (int k = 0; k < g.dims[2]; ++k) {
    for (int j = 0; j < g.dims[1]; ++j) {
      for (int i = 0; i < g.dims[0]; ++i) {
        const std::size_t idx = (std::size_t(k) * g.dims[1] + j) * g.dims[0] + i;
        const Nearest n = nearest_brute_force(sites, g.point(i, j, k));
        const bool in_band = band == 0.0 || n.distance <= band * g.spacing;
        inside_band += in_band;
        const float expect = in_band ? static_cast<float>(n.distance) : r.background;
        wrong += r.values[idx] != expect;
        if (with_sites) wrong += r.sites[idx] != (in_band ? n.site : kNoSite);
      }
    }
  }
  EXPECT_EQ(wrong, 0u) << "resolution " << resolution << " band " << band;
  if (band > 0) {
    EXPECT_GT(inside_band, 0u);
  }
  EXPECT_GT(r.stats.leaves, 0u);
}

}  // namespace

TEST(DistanceField, DenseEqualsBruteForce) {
  expect_exact(vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 2, 3), 2), 24, 0.0, true);
  expect_exact(vorotet_shapes::uv_sphere(Vec3(0, 0, 0), 1.0, 8, 12), 20, 0.0, true);
  expect_exact(vorotet_shapes::open_grid(3, 1.0), 16, 0.0, false);
}

TEST(DistanceField, BandEqualsBruteForceInsideAndBackgroundOutside) {
  expect_exact(vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 2, 3), 2), 32, 3.0, true);
  expect_exact(vorotet_shapes::uv_sphere(Vec3(0, 0, 0), 1.0, 8, 12), 28, 2.0, false);
}

TEST(DistanceField, SignedBoxMatchesAnalytic) {
  const Scene s = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const SiteSet sites(s);
  DistanceFieldOptions opt;
  opt.grid = grid_for(s, 21, 0.0, 0.25);
  opt.signed_field = true;
  opt.sign = SignMethod::kPseudonormal;
  const DistanceFieldResult r = distance_field(s, sites, opt);
  ASSERT_TRUE(r.error.ok());
  const auto& g = opt.grid;
  std::size_t wrong = 0;
  for (int k = 0; k < g.dims[2]; ++k) {
    for (int j = 0; j < g.dims[1]; ++j) {
      for (int i = 0; i < g.dims[0]; ++i) {
        const Vec3 p = g.point(i, j, k);
        // Signed distance to the unit box.
        const Vec3 q = (p - Vec3::Constant(0.5)).cwiseAbs() - Vec3::Constant(0.5);
        const double sd = q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
        const std::size_t idx = (std::size_t(k) * g.dims[1] + j) * g.dims[0] + i;
        wrong += std::abs(r.values[idx] - sd) > 1e-6;
      }
    }
  }
  EXPECT_EQ(wrong, 0u);
}

TEST(DistanceField, SameBytesForOneAndTwoThreads) {
  const Scene s = vorotet_shapes::uv_sphere(Vec3(0.1, 0.2, 0.3), 1.0, 10, 16);
  const SiteSet sites(s);
  DistanceFieldOptions opt;
  opt.grid = grid_for(s, 40, 0.0, 0.1);
  opt.closest_site = true;
  opt.signed_field = true;
  opt.threads = 1;
  const DistanceFieldResult a = distance_field(s, sites, opt);
  opt.threads = 2;
  const DistanceFieldResult b = distance_field(s, sites, opt);
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_EQ(std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(float)), 0);
  EXPECT_EQ(a.sites, b.sites);
  EXPECT_EQ(a.stats.leaves, b.stats.leaves);
}

TEST(DistanceField, RejectsEmptyGrid) {
  const Scene s = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const SiteSet sites(s);
  DistanceFieldOptions opt;
  EXPECT_EQ(distance_field(s, sites, opt).error.status, Status::kInvalidArgument);
}
