// The adaptive tetrahedral grid: valid bisection (leaves tile the domain), conforming, sound
// label sets at sampled points, subsets down the tree, corner labels equal to brute force,
// identical for any thread count.
#include <gtest/gtest.h>

#include <atomic>
#include <random>

#include <tbb/task_arena.h>

#include "common/fixtures.h"
#include "shapes/shapes.h"
#include "voronoi/nearest.h"
#include "voronoi/read_scene.h"
#include "voronoi/tet_grid.h"
#include "voronoi/wavefront.h"

using namespace voronoi;

namespace {

double volume(const TetGrid& g, const Cell& c) {
  const Vec3& a = g.corners()[c.corner[0]].position;
  const Vec3& b = g.corners()[c.corner[1]].position;
  const Vec3& d = g.corners()[c.corner[2]].position;
  const Vec3& e = g.corners()[c.corner[3]].position;
  return std::abs((b - a).cross(d - a).dot(e - a)) / 6.0;
}

void check_grid(const Scene& s, const TetGridOptions& opt, std::uint64_t seed, int points,
                const char* name) {
  const SiteSet sites(s);
  const TetGrid g(sites, opt);
  SCOPED_TRACE(name);
  ASSERT_GT(g.leaves().size(), 0u);
  EXPECT_TRUE(g.conforming());
  // Leaves tile the domain.
  double vol = 0;
  for (std::uint32_t c : g.leaves()) vol += volume(g, g.cells()[c]);
  const Vec3 ext = g.domain().max() - g.domain().min();
  EXPECT_NEAR(vol, ext.prod(), 1e-9 * ext.prod());
  // Children's sets are subsets of their nearest labeled ancestor's (below a culled root:
  // of its base cube's, which is not public; soundness at random points checks them); culled
  // cells have none.
  std::size_t not_subset = 0, culled_with_set = 0;
  for (const Cell& c : g.cells()) {
    if (!c.labeled) culled_with_set += !g.labels(c).empty();
    if (c.parent == Cell::kNone || !c.labeled) continue;
    std::uint32_t a = c.parent;
    while (a != Cell::kNone && !g.cells()[a].labeled) a = g.cells()[a].parent;
    if (a == Cell::kNone) continue;
    const auto parent = g.labels(g.cells()[a]);
    for (SiteId id : g.labels(c))
      not_subset += !std::binary_search(parent.begin(), parent.end(), id);
  }
  EXPECT_EQ(not_subset, 0u);
  EXPECT_EQ(culled_with_set, 0u);
  // Corner labels and distances equal brute force, bit for bit.
  std::size_t wrong_corners = 0;
  for (const Corner& c : g.corners()) {
    const Nearest n = nearest_brute_force(sites, c.position);
    wrong_corners += n.site != c.site || n.distance != std::sqrt(c.sq_distance);
  }
  EXPECT_EQ(wrong_corners, 0u);
  // Soundness at random points: the brute-force label is in the located leaf's set.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::size_t missing = 0, outside = 0;
  for (int i = 0; i < points; ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = g.domain().min()[k] + u(rng) * ext[k];
    const std::uint32_t leaf = g.locate(p);
    if (leaf == Cell::kNone) {
      ++outside;
      continue;
    }
    if (!g.cells()[leaf].labeled) continue;  // culled: no set
    const auto L = g.labels(g.cells()[leaf]);
    missing += !std::binary_search(L.begin(), L.end(), nearest_brute_force(sites, p).site);
  }
  EXPECT_EQ(outside, 0u);
  EXPECT_EQ(missing, 0u);
}

}  // namespace

TEST(TetGrid, DefaultRefinementIsSoundAndConforming) {
  const std::uint64_t seed =
      vorotet_test::seed_for("TetGrid.DefaultRefinementIsSoundAndConforming");
  TetGridOptions opt;
  opt.max_depth = 12;
  check_grid(vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3)), opt, seed, 20000, "box");
  check_grid(vorotet_shapes::uv_sphere(Vec3(0, 0, 0), 1.0, 6, 10), opt, seed, 20000, "sphere");
  check_grid(vorotet_shapes::open_grid(3, 1.0), opt, seed, 20000, "open grid");
  check_grid(vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(2, 2, 2)),
                                      vorotet_shapes::box(Vec3(1, 1, 1), Vec3(3, 3, 3))}),
             opt, seed, 20000, "interpenetrating");
}

TEST(TetGrid, LocalRefinementStaysConforming) {
  // Refine only the cells touching a small ball: strongly graded, needs the closure.
  TetGridOptions opt;
  opt.max_depth = 18;
  opt.base_cubes = 2;
  opt.refine = [](const CellView& v) {
    const Vec3 target(0.3, 0.4, 0.2);
    for (const Corner* c : v.corners) {
      if ((c->position - target).norm() < 0.05) return true;
    }
    return (v.corners[0]->position - target).norm() < 0.3 && v.cell.depth < 9;
  };
  check_grid(vorotet_shapes::tetrahedron(), opt, 7, 20000, "graded");
}

TEST(TetGrid, RefinementStopsAtTheCellBudget) {
  // Refine everything to depth 12: 6 * 2^13 - 6 = 49,146 cells per base cube without a budget.
  const Scene scene = vorotet_shapes::tetrahedron();
  const SiteSet sites(scene);
  TetGridOptions opt;
  opt.max_depth = 12;
  opt.refine = [](const CellView&) { return true; };
  const TetGrid full(sites, opt);
  EXPECT_FALSE(full.budget_reached());
  opt.max_cells = 5000;
  const TetGrid capped(sites, opt);
  EXPECT_TRUE(capped.budget_reached());
  EXPECT_LE(capped.cells().size(), 5000u);      // uniform rounds: no closure beyond the round
  EXPECT_GT(capped.cells().size(), 5000u / 3);  // the round before the one refused
  EXPECT_LT(capped.cells().size(), full.cells().size());
  EXPECT_TRUE(capped.conforming());
  opt.max_cells = full.cells().size();  // exactly enough: the same grid
  const TetGrid enough(sites, opt);
  EXPECT_FALSE(enough.budget_reached());
  EXPECT_EQ(enough.cells().size(), full.cells().size());
}

TEST(TetGrid, CulledCellsGetNoSetAndAreNotAsked) {
  // Cull every cell with a corner beyond x = 0.35 and refine the rest near a ball: the ball
  // straddles the cut, so the closure splits culled cells and their labeled descendants are
  // filtered from a labeled ancestor. Checks as for every grid, plus: refine never sees a
  // culled cell (roots included), some cells are culled (roots included) and some labeled
  // leaves lie below culled ancestors (roots included: their base cube's set stands in). Sets are
  // filtered every third depth (label_every): the cells between share their ancestor's, which must
  // be as sound.
  TetGridOptions opt;
  opt.max_depth = 15;
  opt.base_cubes = 2;
  opt.label_every = 3;
  std::atomic<int> culled_asked{0};
  opt.cull = [](const CellView& v) {
    EXPECT_TRUE(v.labels.empty());
    for (const Corner* c : v.corners) {
      if (c->position.x() > 0.35) return true;
    }
    return false;
  };
  opt.refine = [&](const CellView& v) {
    for (const Corner* c : v.corners) culled_asked += c->position.x() > 0.35;
    const Vec3 target(0.33, 0.3, 0.2);
    for (const Corner* c : v.corners) {
      if ((c->position - target).norm() < 0.1) return true;
    }
    return v.labels.size() > 1 && v.cell.depth < 6;
  };
  const Scene s = vorotet_shapes::tetrahedron();
  check_grid(s, opt, 11, 20000, "culled");
  EXPECT_EQ(culled_asked.load(), 0);
  const SiteSet sites(s);
  const TetGrid g(sites, opt);
  std::size_t culled = 0, culled_roots = 0, below_culled = 0, below_culled_root = 0, shared = 0,
              filtered_off_depth = 0;
  for (const Cell& c : g.cells()) {
    culled += !c.labeled;
    culled_roots += !c.labeled && c.parent == Cell::kNone;
    if (c.labeled && c.parent != Cell::kNone && !g.cells()[c.parent].labeled) ++below_culled;
    if (!c.labeled || c.parent == Cell::kNone) continue;
    std::uint32_t a = c.parent;
    while (a != Cell::kNone && !g.cells()[a].labeled) a = g.cells()[a].parent;
    if (a == Cell::kNone) {
      ++below_culled_root;
      continue;
    }
    const bool same =
        g.cells()[a].label_offset == c.label_offset && g.cells()[a].label_count == c.label_count;
    shared += same;
    filtered_off_depth += c.depth % 3 != 0 && !same;
  }
  EXPECT_GT(culled, 0u);
  EXPECT_GT(culled_roots, 0u);
  EXPECT_GT(below_culled, 0u);
  EXPECT_GT(below_culled_root, 0u);
  EXPECT_GT(shared, 0u);
  EXPECT_EQ(filtered_off_depth, 0u);
}

TEST(TetGrid, OneThreadMeansOneThroughout) {
  // `threads` = 1 confines every stage, the root labels included, to an arena of one thread:
  // the cull and the predicate see it from the roots on.
  TetGridOptions opt;
  opt.max_depth = 9;
  opt.base_cubes = 2;
  opt.threads = 1;
  std::atomic<int> widest{0}, asked{0};
  auto note = [&] {
    ++asked;
    int w = widest.load();
    const int now = tbb::this_task_arena::max_concurrency();
    while (now > w && !widest.compare_exchange_weak(w, now)) {
    }
  };
  opt.cull = [&](const CellView&) {
    note();
    return false;
  };
  opt.refine = [&](const CellView& v) {
    note();
    return v.labels.size() > 1 && v.cell.depth < 6;
  };
  const Scene s = vorotet_shapes::tetrahedron();
  const SiteSet sites(s);
  const TetGrid g(sites, opt);
  EXPECT_GT(asked.load(), 48);  // the 48 roots' culls and more
  EXPECT_EQ(widest.load(), 1);
}

TEST(TetGrid, SameGridForOneAndTwoThreads) {
  const Scene s = vorotet_shapes::uv_sphere(Vec3(0.1, 0, 0), 1.0, 6, 12);
  const SiteSet sites(s);
  TetGridOptions opt;
  opt.max_depth = 12;
  opt.threads = 1;
  const TetGrid a(sites, opt);
  opt.threads = 2;
  const TetGrid b(sites, opt);
  ASSERT_EQ(a.cells().size(), b.cells().size());
  ASSERT_EQ(a.corners().size(), b.corners().size());
  for (std::size_t i = 0; i < a.cells().size(); ++i) {
    const auto la = a.labels(a.cells()[i]), lb = b.labels(b.cells()[i]);
    ASSERT_TRUE(std::equal(la.begin(), la.end(), lb.begin(), lb.end())) << "cell " << i;
  }
  for (std::size_t i = 0; i < a.corners().size(); ++i) {
    ASSERT_EQ(a.corners()[i].key, b.corners()[i].key);
    ASSERT_EQ(a.corners()[i].site, b.corners()[i].site);
  }
}

// The wavefront labeler against the hierarchical one on the same uniform grid: identical
// corner labels and distances (bit for bit), and sound sets at random points.
TEST(Wavefront, AgreesWithHierarchicalBitForBit) {
  const std::uint64_t seed = vorotet_test::seed_for("Wavefront.AgreesWithHierarchicalBitForBit");
  const std::vector<std::pair<const char*, Scene>> shapes = {
      {"box", vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 2, 3), 2)},
      {"sphere", vorotet_shapes::uv_sphere(Vec3(0, 0, 0), 1.0, 6, 10)},
      {"open grid", vorotet_shapes::open_grid(3, 1.0)},
      {"two objects",
       vorotet_shapes::combine(
           {vorotet_shapes::tetrahedron(), vorotet_shapes::box(Vec3(1.5, 0, 0), Vec3(2, 1, 1))})},
  };
  for (const auto& [name, s] : shapes) {
    SCOPED_TRACE(name);
    const SiteSet sites(s);
    TetGridOptions opt;
    opt.max_depth = 9;  // 8^3 cubes per base cube
    opt.base_cubes = 2;
    opt.refine = [](const CellView&) { return true; };
    const TetGrid g(sites, opt);
    const WavefrontResult w = wavefront_labels(g);
    ASSERT_TRUE(w.error.ok()) << w.error.describe();
    std::size_t differ = 0;
    for (std::size_t i = 0; i < g.corners().size(); ++i) {
      differ += w.corner_site[i] != g.corners()[i].site ||
                w.corner_sq_distance[i] != g.corners()[i].sq_distance;
    }
    EXPECT_EQ(differ, 0u);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    const Vec3 ext = g.domain().max() - g.domain().min();
    std::size_t missing = 0;
    for (int i = 0; i < 20000; ++i) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) p[k] = g.domain().min()[k] + u(rng) * ext[k];
      const std::uint32_t leaf = g.locate(p);
      const auto it = std::lower_bound(g.leaves().begin(), g.leaves().end(), leaf);
      const auto& L = w.leaf_labels[it - g.leaves().begin()];
      missing += !std::binary_search(L.begin(), L.end(), nearest_brute_force(sites, p).site);
    }
    EXPECT_EQ(missing, 0u);
  }
}

// 10^6 random points over the property shapes and demo meshes, located in adaptive grids.
TEST(TetGridSlow, MillionPointsInLeaves) {
  const std::uint64_t seed = vorotet_test::seed_for("TetGridSlow.MillionPointsInLeaves");
  TetGridOptions opt;
  opt.max_depth = 15;
  std::size_t total = 0;
  for (const auto& [name, s] : vorotet_test::property_shapes()) {
    check_grid(s, opt, seed, 130000, name.c_str());
    total += 130000;
  }
  for (const auto& path : vorotet_test::demo_meshes({"elephant", "fandisk"})) {
    const std::vector<std::string> files{path};
    const ReadResult r = read_scene(files);
    ASSERT_TRUE(r.error.ok()) << r.error.describe();
    TetGridOptions o;
    o.max_depth = 12;
    check_grid(r.scene, o, seed, 60000, path.c_str());
    total += 60000;
  }
  EXPECT_GE(total, 1000000u);
}
