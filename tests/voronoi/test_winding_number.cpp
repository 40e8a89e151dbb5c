// Hierarchical winding numbers against the direct sum: analytic values, the rigorous error bound,
// the certified inside() decision on closed, open and overlapping meshes and on CGAL demo
// meshes, determinism across thread counts, and the speedup over brute force.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "common/fixtures.h"
#include "shapes/shapes.h"
#include "voronoi/defects.h"
#include "voronoi/nearest.h"
#include "voronoi/read_scene.h"
#include "voronoi/winding_number.h"

using namespace voronoi;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A scene without the given triangles (vertices compacted, so every vertex stays used).
Scene without_triangles(const Scene& s, std::size_t first, std::size_t count) {
  std::vector<std::uint32_t> remap(s.vertices.size(), ~0u);
  std::vector<Vec3> v;
  std::vector<Tri> t;
  for (std::size_t i = 0; i < s.triangles.size(); ++i) {
    if (i >= first && i < first + count) continue;
    Tri tri = s.triangles[i];
    for (auto& c : tri) {
      if (remap[c] == ~0u) {
        remap[c] = static_cast<std::uint32_t>(v.size());
        v.push_back(s.vertices[c]);
      }
      c = remap[c];
    }
    t.push_back(tri);
  }
  return vorotet_shapes::make_scene(std::move(v), std::move(t), "open");
}

// Random points in the grown bbox, plus (a fifth as many) points just off the surface: a random
// point of a random triangle moved along its normal by +-[1e-4, 1e-2] L.
std::vector<Vec3> test_points(const Scene& s, std::size_t n, std::mt19937_64& rng) {
  std::vector<Vec3> pts = vorotet_test::random_points(s, n - n / 5, 0.1, rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, s.triangles.size() - 1);
  const double L = s.diagonal();
  while (pts.size() < n) {
    const Tri& t = s.triangles[pick(rng)];
    const Vec3 &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    double r1 = u(rng), r2 = u(rng);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const Vec3 nrm = (b - a).cross(c - a).normalized();
    const double off = L * std::pow(10.0, -4.0 + 2.0 * u(rng)) * (u(rng) < 0.5 ? -1 : 1);
    pts.push_back(a + r1 * (b - a) + r2 * (c - a) + off * nrm);
  }
  return pts;
}

struct Report {
  std::size_t points = 0, far = 0, agree = 0, agree_far = 0, raw_agree_far = 0;
  std::size_t bound_violations = 0, uncertain = 0;
  double max_error = 0.0, mean_error = 0.0, max_bound = 0.0;
  double fast_us = 0.0, inside_us = 0.0, brute_us = 0.0;
};

// Compares WindingNumber with winding_number_brute_force on n points of `s`; prints one line.
Report check_shape(const std::string& name, const Scene& s, std::size_t n, std::uint64_t seed) {
  const SiteSet sites(s);
  const WindingNumber wn(sites);
  EXPECT_TRUE(wn.error().ok());
  const NearestQuery nq(sites, SignMethod::kPseudonormal);
  std::mt19937_64 rng(seed);
  const std::vector<Vec3> pts = test_points(s, n, rng);
  const double L = s.diagonal();

  std::vector<double> brute(n), dist(n);
  std::vector<WindingNumberEstimate> est(n);
  std::vector<char> in(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    brute[i] = winding_number_brute_force(sites, pts[i]);
    dist[i] = nq.nearest_unsigned(pts[i]).distance;
    est[i] = wn.estimate(pts[i]);
    in[i] = wn.inside(pts[i]);
  });
  const std::vector<double> fast = wn.evaluate(pts);

  Report r;
  r.points = n;
  for (std::size_t i = 0; i < n; ++i) {
    const double err = std::abs(fast[i] - brute[i]);
    EXPECT_EQ(fast[i], est[i].value) << "estimate() and operator() differ at point " << i;
    r.max_error = std::max(r.max_error, err);
    r.mean_error += err / n;
    r.max_bound = std::max(r.max_bound, est[i].error_bound);
    r.bound_violations += err > est[i].error_bound + 1e-10;
    r.uncertain += std::abs(fast[i] - 0.5) <= est[i].error_bound;
    const bool truth = brute[i] >= 0.5;
    r.agree += (in[i] != 0) == truth;
    if (dist[i] > 1e-3 * L) {
      ++r.far;
      r.agree_far += (in[i] != 0) == truth;
      r.raw_agree_far += (fast[i] >= 0.5) == truth;
    }
  }
  // Serial timings (per point): fast value, certified inside(), brute force on a subset.
  volatile double sink = 0;
  auto t0 = Clock::now();
  for (const Vec3& p : pts) sink = sink + wn(p);
  r.fast_us = 1e6 * seconds_since(t0) / n;
  t0 = Clock::now();
  for (const Vec3& p : pts) sink = sink + wn.inside(p);
  r.inside_us = 1e6 * seconds_since(t0) / n;
  const std::size_t nb = std::min<std::size_t>(n, 400);
  t0 = Clock::now();
  for (std::size_t i = 0; i < nb; ++i) sink = sink + winding_number_brute_force(sites, pts[i]);
  r.brute_us = 1e6 * seconds_since(t0) / nb;

  std::printf(
      "[winding] %-22s faces %6u nodes %6zu | points %zu (far %zu): inside agrees %zu/%zu "
      "(far %zu/%zu; uncertified w>=0.5 far %zu/%zu) | |w-brute| max %.2e mean %.2e, bound max "
      "%.2e, violations %zu, certified refinements %zu | us/pt fast %.2f inside %.2f brute %.1f "
      "-> speedup %.0fx (inside %.0fx)\n",
      name.c_str(), sites.num_faces(), wn.num_nodes(), n, r.far, r.agree, n, r.agree_far, r.far,
      r.raw_agree_far, r.far, r.max_error, r.mean_error, r.max_bound, r.bound_violations,
      r.uncertain, r.fast_us, r.inside_us, r.brute_us, r.brute_us / r.fast_us,
      r.brute_us / r.inside_us);
  return r;
}

void expect_good(const Report& r) {
  EXPECT_EQ(r.agree_far, r.far) << "inside() disagrees with brute force away from the surface";
  EXPECT_EQ(r.agree, r.points) << "inside() disagrees with brute force";
  EXPECT_EQ(r.bound_violations, 0u) << "the rigorous error bound was exceeded";
  EXPECT_LT(r.max_error, 2e-2);
}

Scene two_boxes() {
  return vorotet_shapes::combine(
      {vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(2, 1, 1), 3),
       vorotet_shapes::subdivided_box(Vec3(1, 0.5, 0.5), Vec3(3, 2, 2), 3)});
}

// A subdivided unit box with all 2 n^2 triangles of its x = 0 side removed.
Scene box_without_side(int n) {
  return without_triangles(vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 1, 1), n), 0,
                           2 * n * n);
}

}  // namespace

TEST(WindingNumber, EmptyAndInvalidOptions) {
  const WindingNumber empty;
  EXPECT_EQ(empty(Vec3(1, 2, 3)), 0.0);
  EXPECT_FALSE(empty.inside(Vec3(1, 2, 3)));

  const Scene s = vorotet_shapes::tetrahedron();
  const SiteSet sites(s);
  for (const WindingNumberOptions bad :
       {WindingNumberOptions{.beta = 1.0}, WindingNumberOptions{.beta = std::nan("")},
        WindingNumberOptions{.order = 3}, WindingNumberOptions{.leaf_size = 0}}) {
    const WindingNumber wn(sites, bad);
    EXPECT_EQ(wn.error().status, Status::kInvalidArgument);
    EXPECT_EQ(wn.options().beta, 2.0);
    EXPECT_EQ(wn.options().order, 2);
    EXPECT_TRUE(wn.inside(Vec3(0, 0, 0)));
  }
}

TEST(WindingNumber, TetrahedronInsideOutside) {
  const Scene s = vorotet_shapes::tetrahedron();
  const SiteSet sites(s);
  const WindingNumber wn(sites, {.leaf_size = 1});
  EXPECT_NEAR(wn(Vec3(0, 0, 0)), 1.0, 1e-12);
  EXPECT_NEAR(wn(Vec3(0.1, -0.2, 0.05)), 1.0, 1e-12);
  EXPECT_NEAR(wn(Vec3(3, 3, 3)), 0.0, 1e-3);
  EXPECT_NEAR(wn(Vec3(100, -50, 20)), 0.0, 1e-8);
  EXPECT_TRUE(wn.inside(Vec3(0, 0, 0)));
  EXPECT_FALSE(wn.inside(Vec3(3, 3, 3)));
}

// A flat square [0,2]^2 seen from (1, 1, h): solid angle 4 asin(1 / (1 + h^2)); the grid's
// normal is +z, so w = -sign(h) asin(1 / (1 + h^2)) / pi.
TEST(WindingNumber, SquareAnalytic) {
  const Scene s = vorotet_shapes::open_grid(16, 2.0);
  const SiteSet sites(s);
  const WindingNumber wn(sites);
  for (double h : {1e-3, 0.01, 0.1, 0.5, 1.0, 3.0, 10.0, 100.0, 1e4}) {
    for (double sgn : {1.0, -1.0}) {
      const Vec3 p(1, 1, sgn * h);
      const double exact = -sgn * std::asin(1.0 / (1.0 + h * h)) / std::numbers::pi;
      const WindingNumberEstimate e = wn.estimate(p);
      EXPECT_NEAR(winding_number_brute_force(sites, p), exact, 1e-12) << "h " << h;
      EXPECT_LE(std::abs(e.value - exact), e.error_bound + 1e-12) << "h " << h;
      // One expanded node at t = r / rho up to 1/beta: a few percent of its value at most.
      EXPECT_NEAR(e.value, exact, 0.02 * std::abs(exact) + 1e-6) << "h " << h;
      std::printf("[winding] square h %+8.3g: w %+.6f error %.2e bound %.2e\n", sgn * h, exact,
                  std::abs(e.value - exact), e.error_bound);
      EXPECT_FALSE(wn.inside(p));  // |w| < 1/2 everywhere off an open sheet
    }
  }
}

// Higher order and larger beta must reduce the error; every order's bound must hold.
TEST(WindingNumber, OrderAndBetaConverge) {
  const std::uint64_t seed = vorotet_test::seed_for("WindingNumber.OrderAndBetaConverge");
  const Scene s = vorotet_shapes::uv_sphere(Vec3(0.2, -0.1, 0.3), 1.0, 24, 48);
  const SiteSet sites(s);
  std::mt19937_64 rng(seed);
  const std::vector<Vec3> pts = test_points(s, 2000, rng);
  std::vector<double> brute(pts.size());
  tbb::parallel_for(std::size_t(0), pts.size(),
                    [&](std::size_t i) { brute[i] = winding_number_brute_force(sites, pts[i]); });
  auto mean_error = [&](const WindingNumberOptions& o) {
    const WindingNumber wn(sites, o);
    double sum = 0.0;
    std::size_t violations = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const WindingNumberEstimate e = wn.estimate(pts[i]);
      const double err = std::abs(e.value - brute[i]);
      sum += err;
      violations += err > e.error_bound + 1e-10;
    }
    EXPECT_EQ(violations, 0u) << "order " << o.order << " beta " << o.beta;
    std::printf("[winding] sphere order %d beta %.1f: mean |w - brute| %.3e\n", o.order, o.beta,
                sum / pts.size());
    return sum / pts.size();
  };
  const double e0 = mean_error({.order = 0}), e1 = mean_error({.order = 1});
  const double e2 = mean_error({.order = 2}), e2b = mean_error({.beta = 4.0, .order = 2});
  EXPECT_LT(e1, e0);
  EXPECT_LT(e2, e1);
  EXPECT_LT(e2b, e2);
}

TEST(WindingNumber, AgreesWithBruteForceOnGeneratedShapes) {
  const std::uint64_t seed =
      vorotet_test::seed_for("WindingNumber.AgreesWithBruteForceOnGeneratedShapes");
  const Scene closed_box = vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 2, 3), 6);
  expect_good(check_shape("box 6x6", closed_box, 10000, seed));
  expect_good(
      check_shape("box minus 1 triangle", without_triangles(closed_box, 7, 1), 10000, seed + 1));
  expect_good(check_shape("box minus a side", box_without_side(6), 10000, seed + 2));
  expect_good(check_shape("uv sphere 32x64", vorotet_shapes::uv_sphere(Vec3(0, 0, 0), 1.0, 32, 64),
                          10000, seed + 3));
  expect_good(check_shape("two boxes overlapping", two_boxes(), 10000, seed + 4));
}

// One test per mesh, so ctest can run them side by side (bunny00's brute force dominates).
void check_demo_mesh(const std::string& name) {
  const std::uint64_t seed = vorotet_test::seed_for("WindingNumber.DemoMesh." + name);
  const auto paths = vorotet_test::demo_meshes({name});
  if (paths.empty()) {
    GTEST_SKIP() << "no data/cgal/" << name << ".off (run data/fetch_cgal_meshes.sh)";
  }
  const ReadResult rr = read_scene(paths);
  ASSERT_TRUE(rr.error.ok()) << rr.error.describe();
  expect_good(check_shape(name, rr.scene, 10000, seed));
}
TEST(WindingNumber, DemoMeshFandisk) { check_demo_mesh("fandisk"); }
TEST(WindingNumber, DemoMeshElephant) { check_demo_mesh("elephant"); }
TEST(WindingNumberSlow, DemoMeshBunny00) { check_demo_mesh("bunny00"); }

// Each Taylor term is right: far from a curved open patch (one expanded node) the error of
// order k falls like rho^-(k+3), so doubling rho divides it by about 2^(k+3).
TEST(WindingNumber, ExpansionErrorDecaysWithOrder) {
  // The top five stacks of a sphere: an open, curved cap with a nonzero normal sum.
  const Scene sphere = vorotet_shapes::uv_sphere(Vec3(0.1, 0.2, -0.3), 1.0, 12, 16);
  const std::size_t cap_triangles = 16 + 2 * 16 * 4;
  const Scene cap =
      without_triangles(sphere, cap_triangles, sphere.triangles.size() - cap_triangles);
  const SiteSet sites(cap);
  const Vec3 dir = Vec3(0.3, -0.5, 0.8).normalized();
  for (int order = 0; order <= 2; ++order) {
    const WindingNumber wn(sites, {.order = order});
    double previous = 0.0;
    for (double rho : {16.0, 32.0, 64.0, 128.0}) {
      const Vec3 p = Vec3(0.1, 0.2, 0.7) + rho * dir;
      const double err = std::abs(wn(p) - winding_number_brute_force(sites, p));
      const double bound = wn.estimate(p).error_bound;
      EXPECT_LE(err, bound) << "order " << order << " rho " << rho;
      if (previous > 0.0) {
        std::printf("[winding] cap order %d rho %4.0f: error %.3e (ratio %.1f, expected ~%d)\n",
                    order, rho, err, previous / err, 1 << (order + 3));
        EXPECT_GT(previous / err, 0.7 * (1 << (order + 3))) << "order " << order << " rho " << rho;
      }
      previous = err;
    }
  }
}

// Points on both sides of the w = 1/2 level set across a box's missing side, as close to it as
// 1e-9 in w: the approximate value alone gets some of them wrong, inside() must not.
TEST(WindingNumber, CertifiedNearHalfLevelSet) {
  const std::uint64_t seed = vorotet_test::seed_for("WindingNumber.CertifiedNearHalfLevelSet");
  const Scene s = box_without_side(6);
  const SiteSet sites(s);
  const WindingNumber wn(sites);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  std::size_t total = 0, agree = 0, raw_agree = 0;
  double t_inside = 0.0, t_brute = 0.0;
  for (int line = 0; line < 60; ++line) {
    // The segment from (-1, y, z) to (0.5, y, z) crosses w = 1/2 once (w rises 0 -> 1).
    const double y = u(rng), z = u(rng);
    auto at = [&](double t) { return Vec3(-1.0 + 1.5 * t, y, z); };
    double lo = 0.0, hi = 1.0;
    ASSERT_LT(winding_number_brute_force(sites, at(lo)), 0.5);
    ASSERT_GT(winding_number_brute_force(sites, at(hi)), 0.5);
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (winding_number_brute_force(sites, at(mid)) < 0.5 ? lo : hi) = mid;
    }
    for (double off = 1e-2; off > 1e-10; off *= 0.1) {
      for (double sgn : {-1.0, 1.0}) {
        const Vec3 p = at(0.5 * (lo + hi) + sgn * off);
        auto t0 = Clock::now();
        const double b = winding_number_brute_force(sites, p);
        t_brute += seconds_since(t0);
        t0 = Clock::now();
        const bool in = wn.inside(p);
        t_inside += seconds_since(t0);
        ++total;
        agree += in == (b >= 0.5);
        raw_agree += (wn(p) >= 0.5) == (b >= 0.5);
      }
    }
  }
  std::printf(
      "[winding] near w = 1/2: inside() agrees %zu/%zu, uncertified value %zu/%zu; "
      "inside %.1f us/pt, brute %.1f us/pt\n",
      agree, total, raw_agree, total, 1e6 * t_inside / total, 1e6 * t_brute / total);
  EXPECT_EQ(agree, total);
}

// Same answers, bit for bit, for 1 and 2 threads and for serial calls.
TEST(WindingNumber, DeterministicAcrossThreadCounts) {
  const std::uint64_t seed =
      vorotet_test::seed_for("WindingNumber.DeterministicAcrossThreadCounts");
  const Scene s = two_boxes();
  std::mt19937_64 rng(seed);
  const std::vector<Vec3> pts = test_points(s, 5000, rng);
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const SiteSet sites(s);
    const WindingNumber wn(sites);
    std::vector<double> v = wn.evaluate(pts);
    std::vector<char> in(pts.size());
    tbb::parallel_for(std::size_t(0), pts.size(),
                      [&](std::size_t i) { in[i] = wn.inside(pts[i]); });
    for (std::size_t i = 0; i < pts.size(); i += 97) {
      const double w = wn(pts[i]);
      EXPECT_EQ(std::memcmp(&v[i], &w, sizeof w), 0);
    }
    return std::make_pair(v, in);
  };
  const auto a = run(1), b = run(2);
  ASSERT_EQ(a.first.size(), b.first.size());
  EXPECT_EQ(std::memcmp(a.first.data(), b.first.data(), a.first.size() * sizeof(double)), 0);
  EXPECT_EQ(a.second, b.second);
}
