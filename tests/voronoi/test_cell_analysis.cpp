// One leaf of the polygonizer (libvoronoi/src/diagram/cell_analysis.h): the proofs that the
// sites of a leaf's label set beyond its corner labels own no part of it
// (CellAnalysis::extras_dominated, and extras_dominated_in_subcells alone), against the
// brute-force labels of dense samples of real leaves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "diagram/cell_analysis.h"
#include "diagram/cell_solver.h"
#include "shapes/shapes.h"
#include "voronoi/polygonize.h"
#include "voronoi/read_scene.h"
#include "voronoi/tet_grid.h"

namespace {

using voronoi::SiteId;
using voronoi::Vec3;
using voronoi::diagram::CellAnalysis;
using voronoi::diagram::CellStatus;
using voronoi::diagram::Solver;

struct Counts {
  std::size_t extra = 0, proved = 0, by_subcells = 0, samples = 0, violations = 0;
};

// Every leaf with extra labels whose points are all valid: when extras_dominated says the extras
// own nothing, no sample of the leaf (84 lattice points, brute force among its sound set) may
// have an extra as its label. Samples where another non-flat site ties are skipped (they lie on
// a bisector; the tie rule, not a region, names them).
Counts check_leaves(const voronoi::SiteSet& sites, const voronoi::PairFilter& filter,
                    const voronoi::TetGrid& grid, std::size_t stride) {
  Counts n;
  const Solver solver(sites, 1e-11 * voronoi::diagram::scene_diagonal(sites), &filter.carriers());
  const auto leaves = grid.leaves();
  for (std::size_t k = 0; k < leaves.size(); k += stride) {
    const voronoi::CellView v = grid.view(leaves[k]);
    CellAnalysis cell(solver, filter, v.corners, v.labels);
    if (cell.corners_complete()) continue;
    ++n.extra;
    // The sub-cell proof alone (it needs no points) is checked as well as the whole test.
    const bool by_subcells = cell.extras_dominated_in_subcells();
    const bool proved =
        by_subcells ||
        (cell.distinct() == 1 ? cell.extras_dominated() : cell.solve() == CellStatus::kCanonical);
    if (!proved) continue;
    ++n.proved;
    n.by_subcells += by_subcells;
    std::array<Vec3, 4> c;
    for (int i = 0; i < 4; ++i) c[i] = v.corners[i]->position;
    for (int a = 0; a <= 6; ++a) {
      for (int b = 0; a + b <= 6; ++b) {
        for (int e = 0; a + b + e <= 6; ++e) {
          const Vec3 p = (a * c[0] + b * c[1] + e * c[2] + (6 - a - b - e) * c[3]) / 6.0;
          const SiteId s = sites.nearest_among(v.labels, p).site;
          if (filter.flat(s)) continue;
          const SiteId r = filter.carriers().representative(s);
          bool corner = false;
          for (int i = 0; i < 4; ++i) corner = corner || cell.corner_label(i) == r;
          ++n.samples;
          if (corner) continue;
          const double ds = std::sqrt(sites.squared_distance(s, p));
          bool tie = false;
          for (SiteId o : v.labels) {
            if (o == s || filter.flat(o) || filter.carriers().representative(o) == r) continue;
            tie = tie || std::sqrt(sites.squared_distance(o, p)) <= ds + 1e-9 * grid.lattice_unit();
          }
          if (!tie) ++n.violations;
        }
      }
    }
  }
  return n;
}

// Counts on a grid refined wherever a leaf has more than one label, printed.
Counts run(const std::string& name, const voronoi::Scene& scene, voronoi::VoronoiFilter kind,
           int base, std::size_t stride) {
  const voronoi::SiteSet sites(scene);
  const voronoi::PairFilter filter(sites, kind);
  voronoi::TetGridOptions g;
  g.base_cubes = base;
  g.max_depth = 6;
  g.refine = [](const voronoi::CellView& v) { return v.labels.size() > 1; };
  const voronoi::TetGrid grid(sites, g);
  const Counts n = check_leaves(sites, filter, grid, stride);
  std::printf(
      "[extras] %s: %zu leaves with extra labels, %zu proved (%zu by sub-cells), %zu samples, "
      "%zu violations\n",
      name.c_str(), n.extra, n.proved, n.by_subcells, n.samples, n.violations);
  return n;
}

// A generated CAD bracket (curved fillets and holes: edge and vertex sites) and the bundled L
// bracket (flat facets), non-incident. Fails if the proof drops a site that owns a sample of the
// leaf (an unsound bound), or proves nothing at all.
TEST(CellAnalysis, DominatedExtrasOwnNoSample) {
  const Counts bracket =
      run("bracket", vorotet_shapes::bracket(6), voronoi::VoronoiFilter::kNonIncident, 8, 4);
  EXPECT_GT(bracket.proved, 100u);
  EXPECT_GT(bracket.by_subcells, 100u);
  EXPECT_EQ(bracket.violations, 0u);
  auto rr = voronoi::read_scene(std::vector<std::string>{VOROTET_DATA "/l_bracket.off"});
  ASSERT_TRUE(rr.error.ok()) << rr.error.message;
  const Counts lb = run("l_bracket", rr.scene, voronoi::VoronoiFilter::kNonIncident, 12, 1);
  EXPECT_GT(lb.proved, 100u);
  EXPECT_GT(lb.by_subcells, 100u);
  EXPECT_EQ(lb.violations, 0u);
}

}  // namespace
