// Property tests that could catch an unsound filter: the brute-force label of every sampled
// point of a cell is in the cell's filtered set; children's sets are subsets of the parent's.
#include <gtest/gtest.h>

#include <random>

#include "common/fixtures.h"
#include "shapes/shapes.h"
#include "voronoi/labeler.h"
#include "voronoi/nearest.h"
#include "voronoi/read_scene.h"

using namespace voronoi;
using vorotet_shapes::make_scene;

namespace {

struct Tally {
  std::size_t points = 0, missing = 0, not_subset = 0, cells = 0;
  double sum_list = 0;
};

// Random point of the convex hull of the corners (random convex weights).
Vec3 random_in(std::span<const Vec3> corners, std::mt19937_64& rng) {
  std::exponential_distribution<double> e(1.0);
  Vec3 p = Vec3::Zero();
  double sum = 0;
  for (const Vec3& c : corners) {
    const double w = e(rng);
    p += w * c;
    sum += w;
  }
  return p / sum;
}

// Recursively shrinks a cell (a box, or a Kuhn tet of the first box) around random centres,
// filtering each level's set from the previous one (each child inside its parent), and checks
// soundness with `per_cell` random points per level plus the corners.
void descend(const SiteSet& sites, const Labeler& lab, const Vec3& lo, const Vec3& hi, int depth,
             bool tets, std::mt19937_64& rng, int per_cell, Tally& t) {
  std::vector<SiteId> list = lab.all_sites(), next;
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> corners;
  if (tets) {
    int perm[3] = {0, 1, 2};
    std::shuffle(perm, perm + 3, rng);
    Vec3 x = lo;
    corners.push_back(x);
    for (int k = 0; k < 3; ++k) {
      x[perm[k]] = hi[perm[k]];
      corners.push_back(x);
    }
  } else {
    for (int i = 0; i < 8; ++i) {
      corners.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                           i & 4 ? hi.z() : lo.z());
    }
  }
  for (int level = 0; level < depth; ++level) {
    lab.filter(corners, list, next);
    ++t.cells;
    t.sum_list += next.size();
    // Subset of the parent's set, in order.
    std::size_t j = 0;
    for (SiteId s : next) {
      while (j < list.size() && list[j] != s) ++j;
      if (j == list.size()) ++t.not_subset;
    }
    for (int i = 0; i < per_cell; ++i) {
      const Vec3 p = random_in(corners, rng);
      const Nearest n = nearest_brute_force(sites, p);
      ++t.points;
      if (!std::binary_search(next.begin(), next.end(), n.site)) ++t.missing;
    }
    for (const Vec3& c : corners) {  // the corners, where the bounds are tight
      const Nearest n = nearest_brute_force(sites, c);
      ++t.points;
      if (!std::binary_search(next.begin(), next.end(), n.site)) ++t.missing;
    }
    list.swap(next);
    // Child: the cell scaled by f in [0.5, 0.9] about a random point of it (so inside it; a
    // box stays an axis-aligned box).
    const double f = 0.5 + 0.4 * u(rng);
    const Vec3 q = random_in(corners, rng);
    for (Vec3& c : corners) c = q + f * (c - q);
  }
}

Tally run_shape(const Scene& s, std::uint64_t seed, int descents, int depth, int per_cell) {
  const SiteSet sites(s);
  const Labeler lab(sites);
  std::mt19937_64 rng(seed);
  Tally t;
  const auto b = s.bbox();
  const double L = s.diagonal();
  std::uniform_real_distribution<double> u(0, 1);
  for (int d = 0; d < descents; ++d) {
    const Vec3 pad = Vec3::Constant(0.2 * L);
    const Vec3 lo = b.min() - pad, hi = b.max() + pad;
    descend(sites, lab, lo, hi, depth, d % 2 == 1, rng, per_cell, t);
  }
  return t;
}

}  // namespace

TEST(Labeler, SoundOnGeneratedShapes) {
  const std::uint64_t seed = vorotet_test::seed_for("Labeler.SoundOnGeneratedShapes");
  std::size_t points = 0;
  for (const auto& [name, s] : vorotet_test::property_shapes()) {
    const Tally t = run_shape(s, seed, 40, 12, 25);
    EXPECT_EQ(t.missing, 0u) << name;
    EXPECT_EQ(t.not_subset, 0u) << name;
    points += t.points;
    std::printf("  %-18s cells %zu points %zu mean set %.1f\n", name.c_str(), t.cells, t.points,
                t.sum_list / t.cells);
  }
  EXPECT_GE(points, 100000u);
}

TEST(Labeler, SoundOnDemoMeshes) {
  const auto paths = vorotet_test::demo_meshes({"elephant", "fandisk"});
  if (paths.empty()) GTEST_SKIP() << "CGAL demo meshes not unpacked (scripts/setup.sh)";
  const std::uint64_t seed = vorotet_test::seed_for("Labeler.SoundOnDemoMeshes");
  for (const auto& path : paths) {
    const std::vector<std::string> files{path};
    const ReadResult r = read_scene(files);
    ASSERT_TRUE(r.error.ok()) << r.error.describe();
    const Tally t = run_shape(r.scene, seed, 6, 14, 8);
    EXPECT_EQ(t.missing, 0u) << path;
    EXPECT_EQ(t.not_subset, 0u) << path;
  }
}

TEST(LabelerSlow, MillionPoints) {
  const std::uint64_t seed = vorotet_test::seed_for("LabelerSlow.MillionPoints");
  std::size_t points = 0;
  for (const auto& [name, s] : vorotet_test::property_shapes()) {
    const Tally t = run_shape(s, seed, 400, 14, 25);
    EXPECT_EQ(t.missing, 0u) << name;
    EXPECT_EQ(t.not_subset, 0u) << name;
    points += t.points;
  }
  for (const auto& path : vorotet_test::demo_meshes({"elephant", "fandisk", "knot1"})) {
    const std::vector<std::string> files{path};
    const ReadResult r = read_scene(files);
    ASSERT_TRUE(r.error.ok()) << r.error.describe();
    const Tally t = run_shape(r.scene, seed, 40, 14, 25);
    EXPECT_EQ(t.missing, 0u) << path;
    points += t.points;
  }
  std::printf("  %zu points checked\n", points);
  EXPECT_GE(points, 1000000u);
}

// DESIGN.md's counterexample to the paper's Lemma 5.1, in 3D. T's vertex at the origin, S's at
// (1.5, -0.5, 0), the thin cell [1, 1.01] x [0, 3] x [0, 0.01]. The paper's test (compare the
// distances at the cell point closest to T) drops T, yet (1, 3, 0) in the cell is nearer T.
TEST(Labeler, Lemma51CounterexampleRegression) {
  const Scene s = make_scene({{0, 0, 0}, {-1, 0, 0}, {-1, -0.1, 0},           // T's triangle
                              {1.5, -0.5, 0}, {2.5, -0.5, 0}, {2.5, -0.6, 0}},  // S's triangle
                             {{0, 1, 2}, {3, 4, 5}});
  const SiteSet sites(s);
  const Labeler lab(sites);
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back(i & 1 ? 1.01 : 1.0, i & 2 ? 3.0 : 0.0, i & 4 ? 0.01 : 0.0);
  }
  const SiteId T = 0, S = 3;  // vertex sites
  // The paper's TestLabel: c = cell point closest to T = (1, 0, 0).
  const Vec3 c(1, 0, 0);
  ASSERT_GT(sites.squared_distance(T, c), sites.squared_distance(S, c));  // it would drop T
  const Vec3 x(1, 3, 0);
  ASSERT_EQ(nearest_brute_force(sites, x).site, T);  // but T owns a point of the cell
  std::vector<SiteId> out;
  lab.filter(corners, lab.all_sites(), out);
  EXPECT_TRUE(std::binary_search(out.begin(), out.end(), T));
  EXPECT_TRUE(std::binary_search(out.begin(), out.end(), S));
}

TEST(Labeler, FiltersShrinkListsAwayFromFeatures) {
  // A cell over the middle of one box face, close to it: only that face can own its points
  // (the two coplanar triangles of the face and their diagonal remain at most).
  const Scene s = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const SiteSet sites(s);
  const Labeler lab(sites);
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back(i & 1 ? 0.3 : 0.2, i & 2 ? 0.25 : 0.2, i & 4 ? 1.2 : 1.1);
  }
  std::vector<SiteId> out;
  LabelerCounters counters;
  lab.filter(corners, lab.all_sites(), out, &counters);
  EXPECT_LE(out.size(), 3u);
  EXPECT_GE(out.size(), 1u);
  EXPECT_EQ(counters.tested, sites.size());
}
