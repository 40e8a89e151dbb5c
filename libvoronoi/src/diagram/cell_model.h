// The piecewise-linear model of one leaf's Voronoi diagram (internal to libvoronoi's diagram/;
// DESIGN.md "Polygonization", the in-cell complex, step 1). Over a tetrahedron T and its label
// set, every site except those inside a flat facet (their regions have no volume) gets
//  - its carrier distance as an affine function on T: a face's signed distance to its plane
//    (exact; a face whose plane crosses T gets one model per side), the interpolant at T's four
//    corners of the distance to an edge's line or a vertex's point (off by about h^2 / (8 rho));
//  - its domain kept exact: the prism over a face, the slab of an edge (halfspaces).
// The nearest distance is the minimum over the sites whose domain holds x of their carrier
// distance, so the model's regions are T cut by the domain planes, and in each piece the lower
// envelope of the affine models active there. The model names the sites that may own a region of
// T (winners: a site wins where its lower bound is below every active site's upper bound, so a
// site that truly owns a region thicker than 1e-7 h is never missed) and the kept pairs whose
// model regions share a face (sheets) inside T. Not yet used by the polygonizer: as a canonicity
// test alone it cost 2-3x on CAD parts without removing their fallback (docs/polygonize.md, "The
// in-cell model"); the in-cell complex builds its sheets on it.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "diagram/convex_polytope.h"
#include "voronoi/polygonize.h"

namespace voronoi::diagram {

class CellModel {
 public:
  /// Builds the model of tetrahedron `corners` for `labels` (a sound set: it holds the nearest
  /// site of every point of T) and computes its regions. `filter` decides which pairs are kept.
  CellModel(const PairFilter& filter, const std::array<Vec3, 4>& corners,
            std::span<const SiteId> labels);

  /// False when the pieces exceeded the budget: nothing below is known then.
  bool complete() const { return complete_; }
  /// The sites owning a region of T of positive volume (ascending, distinct).
  const std::vector<SiteId>& winners() const { return winners_; }
  /// The kept pairs (a < b) whose model regions share a face of positive area in T.
  const std::vector<std::pair<SiteId, SiteId>>& kept_sheets() const { return sheets_; }

 private:
  struct ModelSite {
    SiteId site = kNoSite;
    Halfspace value;  // the affine model l(x) = value.at(x) (local coordinates): exact for a
                      // face, the interpolant (an upper bound, by convexity) for the others
    Halfspace lower;  // an affine lower bound: the value for a face, the tangent plane at the
                      // cell's centre for the others
    std::array<Halfspace, 4> domain{};
    int domain_size = 0;
  };

  void add_site(SiteId s);
  void split(const ConvexPolytope& piece, std::vector<int> candidates);
  void leaf(const ConvexPolytope& piece, const std::vector<int>& active);
  // l_r - l_m - shift (values).
  Halfspace difference(int r, int m, double shift) const;
  // upper_r - lower_m - shift: >= 0 where m may be nearer than r by `shift`.
  Halfspace reach(int r, int m, double shift) const;

  const PairFilter& filter_;
  std::array<Vec3, 4> p_;  // corners, local coordinates (p_[0] = 0)
  Vec3 origin_;
  Eigen::Matrix3d gradient_of_{};  // corner differences -> gradient of the interpolant
  double eps_ = 0.0, delta_ = 0.0;
  std::vector<ModelSite> sites_;
  std::vector<SiteId> winners_;
  std::vector<std::pair<SiteId, SiteId>> sheets_;
  int pieces_ = 0;
  bool complete_ = true;
};

}  // namespace voronoi::diagram
