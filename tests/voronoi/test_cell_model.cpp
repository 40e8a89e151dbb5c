// The in-cell model (libvoronoi/src/diagram/cell_model.h) and the convex clipper under it,
// against answers computed another way: the vertices of clipped tetrahedra by hand, and the
// model's winning sites against the brute-force labels of dense samples of real leaves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

#include "diagram/cell_model.h"
#include "diagram/convex_polytope.h"
#include "shapes/shapes.h"
#include "voronoi/polygonize.h"
#include "voronoi/tet_grid.h"

namespace {

using voronoi::SiteId;
using voronoi::Vec3;
using voronoi::diagram::CellModel;
using voronoi::diagram::ConvexPolytope;
using voronoi::diagram::Halfspace;

// The distinct vertices of a polytope (within 1e-12), sorted.
std::vector<Vec3> vertices(const ConvexPolytope& p) {
  std::vector<Vec3> out;
  for (std::size_t f = 0; f < p.num_faces(); ++f) {
    for (const Vec3& x : p.face(f)) {
      bool seen = false;
      for (const Vec3& y : out) seen = seen || (x - y).norm() < 1e-12;
      if (!seen) out.push_back(x);
    }
  }
  std::sort(out.begin(), out.end(), [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  return out;
}

ConvexPolytope unit_tet() {
  return ConvexPolytope::tetrahedron(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1));
}

TEST(ConvexPolytope, ClipKeepsTheCornerTetrahedron) {
  ConvexPolytope p = unit_tet();
  p.clip({Vec3(1, 0, 0), -0.5}, 1e-12);  // x >= 0.5
  const std::vector<Vec3> expected{Vec3(0.5, 0, 0), Vec3(0.5, 0, 0.5), Vec3(0.5, 0.5, 0),
                                   Vec3(1, 0, 0)};
  const auto got = vertices(p);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_LT((got[i] - expected[i]).norm(), 1e-15);
  EXPECT_EQ(p.num_faces(), 4u);
}

TEST(ConvexPolytope, ClipOffTheCornerLeavesAPrism) {
  ConvexPolytope p = unit_tet();
  p.clip({Vec3(-1, 0, 0), 0.5}, 1e-12);  // x <= 0.5: five faces, six vertices
  EXPECT_EQ(p.num_faces(), 5u);
  EXPECT_EQ(vertices(p).size(), 6u);
  double lo, hi;
  p.range({Vec3(1, 0, 0), 0.0}, lo, hi);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_DOUBLE_EQ(hi, 0.5);
}

TEST(ConvexPolytope, MissAndWholeCut) {
  ConvexPolytope p = unit_tet();
  p.clip({Vec3(1, 1, 1), 1.0}, 1e-12);  // x + y + z >= -1: all of it
  EXPECT_EQ(vertices(p).size(), 4u);
  p.clip({Vec3(1, 1, 1), -1.0}, 1e-12);  // x + y + z >= 1: only the far face, no volume
  EXPECT_TRUE(p.empty());
}

TEST(ConvexPolytope, SectionIsTheCrossSection) {
  const ConvexPolytope p = unit_tet();
  const auto s = p.section({Vec3(0, 0, 1), -0.25}, 1e-12);  // z = 0.25
  ASSERT_EQ(s.size(), 3u);
  double area = 0.0;
  for (std::size_t i = 1; i + 1 < s.size(); ++i)
    area += 0.5 * (s[i] - s[0]).cross(s[i + 1] - s[0]).norm();
  EXPECT_NEAR(area, 0.5 * 0.75 * 0.75, 1e-15);
  EXPECT_TRUE(p.section({Vec3(0, 0, 1), -2.0}, 1e-12).empty());
}

// The brute-force label of p among the sites (every site: an independent answer).
SiteId true_label(const voronoi::SiteSet& sites, const Vec3& p) {
  std::vector<SiteId> all(sites.size());
  for (SiteId s = 0; s < sites.size(); ++s) all[s] = s;
  return sites.nearest_among(all, p).site;
}

// A third region with no corner in the cell: two large parallel faces (z = 0 facing up, z = 2
// facing down) and a small face at z = 1.9 over [0.4, 0.6]^2. The tetrahedron's corners lie at
// z = 0.5 and z = 1.5, outside the small face's prism, so they are labelled by the large faces
// only; the small face owns the slab above its prism between z = 1.45 and 1.9 inside the cell.
TEST(CellModel, FindsARegionWithoutACorner) {
  const voronoi::Scene scene = vorotet_shapes::make_scene(
      {Vec3(-10, -10, 0), Vec3(10, -10, 0), Vec3(0, 10, 0), Vec3(-10, -10, 2), Vec3(0, 10, 2),
       Vec3(10, -10, 2), Vec3(0.4, 0.4, 1.9), Vec3(0.6, 0.4, 1.9), Vec3(0.5, 0.6, 1.9)},
      {{0, 1, 2}, {3, 4, 5}, {6, 8, 7}}, "slabs");
  const voronoi::SiteSet sites(scene);
  const voronoi::PairFilter filter(sites, voronoi::VoronoiFilter::kAll);
  const std::array<Vec3, 4> corners{Vec3(-1, -1, 0.5), Vec3(2, -1, 0.5), Vec3(0.5, 2, 0.5),
                                    Vec3(0.5, 0.3, 1.5)};
  std::set<SiteId> corner_labels;
  for (const Vec3& c : corners) corner_labels.insert(true_label(sites, c));
  ASSERT_EQ(corner_labels.size(), 2u);
  std::vector<SiteId> all(sites.size());
  for (SiteId s = 0; s < sites.size(); ++s) all[s] = s;
  const CellModel model(filter, corners, all);
  ASSERT_TRUE(model.complete());
  const SiteId small_face = sites.first_face() + 2;
  const auto& w = model.winners();
  EXPECT_TRUE(std::binary_search(w.begin(), w.end(), small_face));
  for (SiteId c : corner_labels) EXPECT_TRUE(std::binary_search(w.begin(), w.end(), c));
  // Every label of dense samples of the cell is a winner of the model.
  for (int a = 0; a <= 10; ++a) {
    for (int b = 0; a + b <= 10; ++b) {
      for (int c = 0; a + b + c <= 10; ++c) {
        const int d = 10 - a - b - c;
        const Vec3 p = (a * corners[0] + b * corners[1] + c * corners[2] + d * corners[3]) / 10.0;
        const SiteId s = true_label(sites, p);
        EXPECT_TRUE(std::binary_search(w.begin(), w.end(), s)) << "site " << s;
      }
    }
  }
}

// On real leaves of a CAD part near its surface: the model's winners against the labels of 84
// samples per leaf (brute force among the leaf's sound set, which holds every point's label).
// Samples where two sites tie are skipped (they lie on a bisector; the part's faces are
// axis-aligned like the grid, so whole tet faces are bisectors). A site the samples find must be
// a winner; "same set" (winners = sampled sites) also counts regions the samples step over.
TEST(CellModel, WinnersMatchSampledLabelsOnABracket) {
  const voronoi::Scene scene = vorotet_shapes::bracket(6);
  const voronoi::SiteSet sites(scene);
  const voronoi::PairFilter filter(sites, voronoi::VoronoiFilter::kNonIncident);
  voronoi::TetGridOptions g;
  g.base_cubes = 8;
  g.max_depth = 6;
  g.refine = [](const voronoi::CellView& v) { return v.labels.size() > 1; };
  const voronoi::TetGrid grid(sites, g);
  std::size_t cells = 0, same = 0, missed = 0, complete = 0;
  const auto leaves = grid.leaves();
  for (std::size_t k = 0; k < leaves.size(); k += 4) {  // every fourth leaf: fast under ASan
    const voronoi::CellView v = grid.view(leaves[k]);
    if (v.labels.size() <= static_cast<std::size_t>(v.distinct_corner_labels)) continue;
    std::array<Vec3, 4> c;
    for (int i = 0; i < 4; ++i) c[i] = v.corners[i]->position;
    const CellModel model(filter, c, v.labels);
    ++cells;
    if (!model.complete()) continue;
    ++complete;
    std::set<SiteId> sampled;
    for (int a = 0; a <= 6; ++a) {
      for (int b = 0; a + b <= 6; ++b) {
        for (int k = 0; a + b + k <= 6; ++k) {
          const int d = 6 - a - b - k;
          const Vec3 p = (a * c[0] + b * c[1] + k * c[2] + d * c[3]) / 6.0;
          const SiteId s = sites.nearest_among(v.labels, p).site;
          if (filter.flat(s)) continue;
          // A sample where another (non-flat) site ties lies on a bisector: its label is the
          // tie rule's, not a region's (the part's faces are axis-aligned, like the grid).
          const double ds = std::sqrt(sites.squared_distance(s, p));
          bool tie = false;
          for (SiteId o : v.labels) {
            if (o == s || filter.flat(o)) continue;
            tie = tie || std::sqrt(sites.squared_distance(o, p)) <= ds + 1e-9 * grid.lattice_unit();
          }
          if (!tie) sampled.insert(s);
        }
      }
    }
    const std::set<SiteId> won(model.winners().begin(), model.winners().end());
    same += won == sampled;
    for (SiteId s : sampled) missed += !won.count(s);
  }
  std::printf(
      "[model] %zu leaves with extra labels, %zu complete, same set %.1f%%, sampled labels "
      "the model missed: %zu\n",
      cells, complete, 100.0 * same / std::max<std::size_t>(1, complete), missed);
  ASSERT_GT(cells, 10000u);
  EXPECT_GE(complete, cells * 99 / 100);
  // The model is conservative (lower bounds for curved sites): it never misses a sampled region,
  // and names extra winners near edges and vertices (measured 41.7% same set on base 8, depth 6).
  EXPECT_EQ(missed, 0u);
  EXPECT_GE(same, complete * 35 / 100);
}

}  // namespace
