// The adaptive tetrahedral grid: Kuhn simplices refined by conforming (Maubach) bisection, every
// corner carrying its exact nearest site, every leaf a sound label set. docs/tet-grid.md.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "voronoi/labeler.h"
#include "voronoi/sites.h"

namespace voronoi {

/// A corner's global key: its integer lattice coordinates at the finest level, 21 bits each
/// (i | j << 21 | k << 42). Never an allocation-order id, so boxes can be stitched by keys.
using CornerKey = std::uint64_t;
inline CornerKey corner_key(std::uint32_t i, std::uint32_t j, std::uint32_t k) {
  return CornerKey(i) | (CornerKey(j) << 21) | (CornerKey(k) << 42);
}
inline std::array<std::uint32_t, 3> corner_coords(CornerKey key) {
  return {std::uint32_t(key & 0x1FFFFF), std::uint32_t((key >> 21) & 0x1FFFFF),
          std::uint32_t((key >> 42) & 0x1FFFFF)};
}

/// What a corner knows: its exact nearest site (label), squared distance and closest point.
struct Corner {
  CornerKey key = 0;
  Vec3 position = Vec3::Zero();
  SiteId site = kNoSite;
  double sq_distance = 0.0;
  Vec3 closest = Vec3::Zero();
};

/// A cell of the grid (leaf or interior). Children come in pairs: first_child, first_child + 1.
struct Cell {
  std::array<std::uint32_t, 4> corner{};  ///< corner indices, in Maubach order x0..x3
  std::uint8_t tag = 3;                   ///< Maubach tag: the refinement edge is (x0, x_tag)
  std::uint8_t depth = 0;                 ///< bisections from a root Kuhn tetrahedron
  std::uint32_t parent = kNone;
  std::uint32_t first_child = kNone;  ///< kNone for a leaf
  std::uint32_t label_offset = 0;     ///< into TetGrid's label pool
  std::uint32_t label_count = 0;
  bool labeled = true;  ///< false: culled (TetGridOptions::cull), no set
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  bool leaf() const { return first_child == kNone; }
};

/// What a refinement predicate sees of a leaf.
struct CellView {
  const Cell& cell;
  std::array<const Corner*, 4> corners;
  std::span<const SiteId> labels;  ///< sound label set (empty for a culled cell)
  int distinct_corner_labels;      ///< |V(C)|
  bool exact() const { return labels.size() == static_cast<std::size_t>(distinct_corner_labels); }
};

struct TetGridOptions {
  /// Domain box; empty (the default) means the scene bbox grown by `margin` * L.
  Eigen::AlignedBox3d domain;
  double margin = 0.05;  ///< relative to the bbox diagonal L
  /// With the default domain: grow its min corner by (0.10355, 0.18301, 0.11803) base cubes, so
  /// the lattice is off the planes that round input coordinates and symmetric parts put it on
  /// (a grid corner on a bisector is a degenerate tie for the polygonizer).
  bool stagger = false;
  int base_cubes = 1;    ///< cubes along the longest domain axis at depth 0 (>= 1)
  int max_depth = 24;    ///< bisections below a root tet (3 per halving), <= 60
  /// Refine a leaf while this says yes (and depth < max_depth). Default: refine until exact.
  /// Must be a pure, thread-safe function of the cell view: each leaf is asked once.
  std::function<bool(const CellView&)> refine;
  /// Optional: a cell this says yes to, seeing its corners only (its view's labels are empty),
  /// is a leaf the consumer will not look into: it gets no label set (Cell::labeled false) and
  /// is not asked `refine` (the conforming closure may still split it; its descendants' sets are
  /// then filtered from the nearest labeled ancestor's, or from the base cube's below a culled
  /// root). Pure and thread-safe, like `refine`.
  std::function<bool(const CellView&)> cull;
  /// Filter a cell's set only at depths that are multiples of this (>= 1; 3 halves the cell
  /// size between filters); a cell between shares its nearest filtered ancestor's set (sound,
  /// larger, stored once). Fewer filters for consumers that ask for exact nearest sites only.
  int label_every = 1;
  int threads = 0;  ///< 0: TBB's default; the grid never depends on it
  /// > 0: a refinement round that would take the grid past this many cells (counting the
  /// bisections the round asks for, before their conforming closure) is not made; the grid
  /// stays as the last round left it, conforming, and TetGrid::budget_reached() says so.
  /// 0: no limit. A budget of memory for the consumer, never a depth limit.
  std::uint64_t max_cells = 0;
};

/// Where a TetGrid of these options lies, before it allocates anything: base cubes of side h0
/// covering the given domain box (or the sites' bbox grown by margin * L) from its min corner,
/// `cubes` along each axis, 6 root tetrahedra per cube; and the depth it refines to at most.
struct GridLayout {
  Vec3 origin = Vec3::Zero();
  double h0 = 1.0;
  std::array<std::uint32_t, 3> cubes{1, 1, 1};
  /// options.max_depth (clamped to [0, 60]), lowered when needed so that the lattice (2^ceil(D/3)
  /// units per base cube) keeps every coordinate below 2^21: what TetGrid::max_depth() is.
  int max_depth = 0;
  /// Root tetrahedra, 6 per base cube (what the grid allocates before any refinement).
  double root_cells() const { return 6.0 * cubes[0] * cubes[1] * cubes[2]; }
};
GridLayout grid_layout(const SiteSet& sites, const TetGridOptions& options);
/// The same for a given, non-empty domain box (TetGridOptions::domain).
GridLayout grid_layout(const Eigen::AlignedBox3d& domain, int base_cubes, int max_depth);

/// The adaptive grid. Built once by refining from the root Kuhn tetrahedra of the base cubes;
/// conforming (no hanging vertices) after every round. Label sets come from the hierarchical
/// labeler (each child's set filtered from its parent's, or from its nearest labeled ancestor's
/// below culled cells).
class TetGrid {
 public:
  /// Builds and refines the grid. Cost: proportional to the cells created times their sets.
  TetGrid(const SiteSet& sites, const TetGridOptions& options = {});

  const SiteSet& sites() const { return *sites_; }
  const Labeler& labeler() const { return labeler_; }
  std::span<const Cell> cells() const { return cells_; }
  std::span<const Corner> corners() const { return corners_; }
  std::span<const std::uint32_t> leaves() const { return leaves_; }
  std::span<const SiteId> labels(const Cell& c) const {
    return {labels_.data() + c.label_offset, c.label_count};
  }
  CellView view(std::uint32_t cell) const;

  /// Corner index of a key, or Cell::kNone.
  std::uint32_t find_corner(CornerKey key) const;
  /// World position of lattice coordinates.
  Vec3 lattice_point(std::uint32_t i, std::uint32_t j, std::uint32_t k) const;
  /// The deepest refinement allowed: TetGridOptions::max_depth, or less (GridLayout::max_depth).
  int max_depth() const { return max_depth_; }
  /// Lattice unit (finest spacing) and origin.
  double lattice_unit() const { return unit_; }
  const Vec3& origin() const { return origin_; }
  const Eigen::AlignedBox3d& domain() const { return domain_; }

  /// Leaf cell containing p, or Cell::kNone when p is outside the domain. O(depth).
  std::uint32_t locate(const Vec3& p) const;

  /// True when no leaf has a corner at the midpoint of one of its edges (no hanging vertex).
  bool conforming() const;
  /// True when refinement stopped at TetGridOptions::max_cells with leaves still to refine.
  bool budget_reached() const { return budget_reached_; }

 private:
  void bisect(std::uint32_t cell, std::vector<std::uint32_t>& new_cells,
              std::vector<std::uint32_t>& new_corners);
  std::uint32_t corner_at(const std::array<std::uint32_t, 3>& ijk,
                          std::vector<std::uint32_t>& new_corners);
  void label_new(std::span<const std::uint32_t> new_cells, std::span<const std::uint32_t> corners,
                 const TetGridOptions& options);
  /// The set of c, or of its nearest labeled ancestor when c is culled, or of its base cube
  /// when no ancestor is labeled (sound for c).
  std::span<const SiteId> labels_or_ancestor(std::uint32_t c) const;
  bool child_contains(const Cell& parent, const Vec3& p) const;
  /// Index of a base cube (x fastest); its root tetrahedra are 6 i .. 6 i + 5.
  std::uint32_t cube_index(const std::array<std::uint32_t, 3>& c) const {
    return (c[2] * cubes_[1] + c[1]) * cubes_[0] + c[0];
  }

  const SiteSet* sites_;
  Labeler labeler_;
  Eigen::AlignedBox3d domain_;
  Vec3 origin_ = Vec3::Zero();
  double unit_ = 1.0;
  std::array<std::uint32_t, 3> cubes_{1, 1, 1};
  std::uint32_t cube_side_ = 1;  // base cube side in lattice units
  int max_depth_ = 0;
  bool budget_reached_ = false;
  std::vector<Cell> cells_;      // roots first: 6 per base cube, cube-major
  std::vector<Corner> corners_;
  std::unordered_map<CornerKey, std::uint32_t> corner_index_;
  std::vector<SiteId> labels_;
  std::vector<std::uint32_t> leaves_;         // ascending cell index
  std::vector<std::uint32_t> corner_source_;  // corner -> a cell whose set holds its label
  // Base cube -> its set in labels_ (offset, count), stored when one of its roots is culled.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> cube_labels_;
};

}  // namespace voronoi
