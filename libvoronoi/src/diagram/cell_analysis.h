// One leaf of the polygonizer (internal to libvoronoi's diagram/): the points its corner labels
// call for (edge roots, face and cell solves, with the canonicity test) and its sheet polygons,
// Voronoi-edge segments and vertex. docs/polygonize.md has the cases.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "diagram/cell_solver.h"
#include "voronoi/polygonize.h"

namespace voronoi::diagram {

/// A point computed on one element of a cell.
struct CellPoint {
  PointKey key;
  Vec3 position = Vec3::Zero();
  double distance = 0.0;
  PointOrigin origin = PointOrigin::kEdge;
  bool exact = true;  // solved (not estimated)
  bool valid = true;  // exact, inside its element, no other corner label nearer
  bool present = false;
};

enum class CellStatus { kNoSurface, kCanonical, kNotCanonical };

/// Edge and face points already solved by neighbouring cells (of one block of leaves). A point
/// depends only on its element, so a hit gives the same bits as solving again.
struct CachedPoint {
  Vec3 position;
  PointOrigin origin;
  bool exact;
};
using ElementCache = std::unordered_map<PointKey, CachedPoint, PointKeyHash>;

/// Points by key, as a block of output or a patch gathers them.
using PointIndex = std::unordered_map<PointKey, std::uint32_t, PointKeyHash>;
/// Adds p to `points` once per key and returns its index; an exact point replaces an estimate
/// of the same key (a fallback neighbour's).
inline std::uint32_t add_by_key(std::vector<CellPoint>& points, PointIndex& index,
                                const CellPoint& p) {
  auto [it, inserted] = index.try_emplace(p.key, static_cast<std::uint32_t>(points.size()));
  if (inserted) {
    points.push_back(p);
  } else if (p.exact && !points[it->second].exact) {
    points[it->second] = p;
  }
  return it->second;
}

struct LocalTriangle {
  std::array<std::uint32_t, 3> v;  // indices into the cell's points (0..3 corners, 4..9 edges,
                                   // 10..13 faces, 14 cell)
  SiteId a, b;
};

/// Everything about one cell: its points and, when asked, its triangles, segments, vertex.
class CellAnalysis {
 public:
  static constexpr int kCornerBase = 0, kEdgeBase = 4, kFaceBase = 10, kCellIndex = 14;

  CellAnalysis(const Solver& solver, const PairFilter& filter,
               const std::array<const Corner*, 4>& corners, std::span<const SiteId> labels,
               ElementCache* cache = nullptr);

  int distinct() const { return nV_; }
  /// True when the corner labels are all the sites of the label set that can own a region of
  /// the cell: |L| = |V| with a flat facet's faces, diagonals and fan centres counted as one site
  /// and the diagonals and fan centres of facets no corner carries left out (no volume).
  bool corners_complete() const { return corners_complete_; }
  SiteId corner_label(int i) const { return lab_[i]; }

  /// True when no site of the label set beyond the corner labels (counted as in
  /// corners_complete) is nearest anywhere in the cell, proved piece by piece: the cell is cut
  /// by the points the corner labels call for into one piece per corner label S (marching
  /// tetrahedra), each inside the convex hull of its vertices; an extra site t is out when, at
  /// every vertex of every piece, the distance to S (to one closed face of S's facet: convex) is
  /// below the tangent plane of t's distance at the cell's centre (a lower bound of it, by
  /// convexity). Needs the cell's points (after solve) when there are two or more corner labels.
  bool extras_dominated() const;
  /// The same proof without the pieces: the cell is cut into sub-tetrahedra (two levels of eight)
  /// until in each one every extra site either has the sub-tetrahedron outside its domain
  /// (diagram/site_domains.h: beyond one of its planes) or its tangent plane at the centre above
  /// one convex upper bound of the nearest distance (a corner label's closed site, or one face or
  /// edge of its facet or chain) at the four corners. Used where the piece proof fails: closed
  /// distances tie where the extra's foot leaves it (beyond an edge, a face is as far as the
  /// edge), and a tangent at the cell's centre is low far from it.
  bool extras_dominated_in_subcells() const;
  /// A necessary condition for extras_dominated that needs only the corners: at most
  /// kMaxExtras extra sites, each above the distance of every corner by its tangent bound. False
  /// means the cell cannot become canonical however its points come out, so the refinement
  /// predicate need not solve them (solving such cells only to refine them cost the CAD parts
  /// 14% of their time for 0.4% fewer fallback cells).
  bool extras_may_be_dominated() const;

  bool any_kept_pair() const {
    for (int i = 0; i < nV_; ++i) {
      for (int j = i + 1; j < nV_; ++j) {
        if (filter_.keep(V_[i], V_[j])) return true;
      }
    }
    return false;
  }

  /// Computes every point the cell's corner labels call for; returns the cell's status.
  CellStatus solve(int* failed_faces = nullptr, int* failed_cells = nullptr);

  const CellPoint& point(int i) const { return pt_[i]; }

  /// Sheets of the kept pairs, as triangles over point indices (degenerate ones dropped).
  void triangles(std::vector<LocalTriangle>& out) const;

  /// Largest distance from the kept sheets' triangles to their bisectors, estimated at each
  /// triangle's edge midpoints and centroid as |phi_a - phi_b| / |grad phi_a - grad phi_b| (the
  /// first-order distance to the zero set; the corners are on it). Pairs whose bisector is a
  /// plane (two faces or facets, two vertices) give 0 without evaluation. After solve().
  double sheet_deviation() const;

  /// Voronoi-edge segments (point indices, generators) with at least one kept pair.
  template <typename Emit>
  void segments(Emit&& emit) const {
    if (nV_ == 3) {
      int f1 = -1, f2 = -1;
      for (int f = 0; f < 4; ++f) {
        if (pt_[kFaceBase + f].present) (f1 < 0 ? f1 : f2) = f;
      }
      if (f1 >= 0 && f2 >= 0) emit(kFaceBase + f1, kFaceBase + f2, sorted3(V_[0], V_[1], V_[2]));
    } else if (nV_ == 4) {
      for (int f = 0; f < 4; ++f) {
        const int* fc = kFaces[f];
        emit(kFaceBase + f, kCellIndex, sorted3(lab_[fc[0]], lab_[fc[1]], lab_[fc[2]]));
      }
    }
  }

  std::array<SiteId, 4> all_labels_sorted() const {
    std::array<SiteId, 4> s{V_[0], V_[1], V_[2], V_[3]};
    std::sort(s.begin(), s.end());
    return s;
  }

  bool keeps_any_of(const std::array<SiteId, 3>& g) const {
    return filter_.keep(g[0], g[1]) || filter_.keep(g[0], g[2]) || filter_.keep(g[1], g[2]);
  }

 private:
  static std::array<SiteId, 3> sorted3(SiteId a, SiteId b, SiteId c) {
    std::array<SiteId, 3> s{a, b, c};
    std::sort(s.begin(), s.end());
    return s;
  }

  // A point is valid when exact, the feet of its generators lie in their closed sites (so it is
  // on their true bisector, not in a tie region), and no other corner label is nearer.
  template <std::size_t N>
  bool on_diagram(const std::array<SiteId, N>& g, const Vec3& x, double d) const;

  // Points keep the key of the element they were computed on, also when they land on a corner
  // or another element's point: the topology is that of the corner labels (ties broken by the
  // label order, a symbolic perturbation), so every sheet stays a manifold; only the geometry
  // coincides (zero-area triangles), never the connectivity.
  void solve_edge(int e, int i, int j);

  bool from_cache(CellPoint& p) const;
  void to_cache(const CellPoint& p) const;

  // A boundary point of the element (corner, edge or face point) that already solves its
  // equations: the element's point is put there.
  template <std::size_t N>
  bool try_snap(const std::array<SiteId, N>& g, std::initializer_list<int> boundary, CellPoint& p);

  // True when site s is nearer to the point than the point's own generators.
  bool nearer(SiteId s, const CellPoint& p) const;

  template <std::size_t N>
  void finish_point(CellPoint& p, const std::array<SiteId, N>& g) const;

  void solve_face(int f);

  void solve_face_uncached(int f);

  void solve_cell();

  Vec3 element_centroid(int i) const;

  // The tangent plane of extra site x's distance at the cell's centre, a lower bound of it by
  // convexity: d(p) >= d0 + g.(p - centre). None when the site passes through the centre.
  struct Tangent {
    Vec3 centre = Vec3::Zero(), g = Vec3::Zero();
    double d0 = 0.0;
    double at(const Vec3& p) const { return d0 + g.dot(p - centre); }
  };
  std::optional<Tangent> extra_tangent(int x) const;
  // The same at another point of the cell (a sub-cell's centre).
  std::optional<Tangent> extra_tangent(int x, const Vec3& centre) const;

  // Convex upper bounds of the nearest distance, per corner label (owner: its index in V_): the
  // label's closed site, or for a facet of several faces (a chain) each of its faces (edges)
  // among the labels. Returns how many (at most kMaxUpperSites).
  static constexpr int kMaxUpperSites = 48;
  struct UpperSites {
    std::array<SiteId, kMaxUpperSites> site;
    std::array<int, kMaxUpperSites> owner;
  };
  int upper_sites(UpperSites& out) const;

  // The polygon of sheet (A, B) in this cell: segments on the faces, closed through the cell.
  void sheet(SiteId A, SiteId B, std::vector<LocalTriangle>& out) const;

  const Solver solver_;  // scoped to the cell's labels
  const PairFilter& filter_;
  std::span<const SiteId> labels_;
  ElementCache* cache_;
  std::array<const Corner*, 4> c_;
  std::array<SiteId, 4> lab_{};
  std::array<SiteId, 4> V_{kNoSite, kNoSite, kNoSite, kNoSite};
  int nV_ = 0;
  bool corners_complete_ = false;
  static constexpr int kMaxExtras = 2;
  std::array<SiteId, kMaxExtras> extras_{};
  int ne_ = 0;  // kMaxExtras + 1: more
  std::array<CellPoint, 15> pt_{};
};

}  // namespace voronoi::diagram
