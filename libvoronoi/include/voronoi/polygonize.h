// Polygonization of the labeled tetrahedral grid into the Voronoi diagram of the sites: bisector
// sheets tagged with their generator pair, Voronoi edges with three generators, Voronoi vertices
// with four (paper section 6, non-manifold marching tetrahedra). docs/polygonize.md.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "voronoi/ply_writer.h"
#include "voronoi/sites.h"
#include "voronoi/tet_grid.h"

namespace voronoi {

class WindingNumber;

/// Which generator pairs a consumer keeps.
enum class VoronoiFilter : std::uint8_t {
  kAll,          ///< every pair
  kFaces,        ///< face-face pairs only (the paper's Figure 6)
  kNonIncident,  ///< drop pairs whose carriers are incident (one bounds the other, or one facet)
  kMedial,       ///< non-incident and inside the closed solid (generalized winding number)
  kObjects,      ///< different owner objects (equidistant surfaces)
};
std::string_view to_string(VoronoiFilter f);
/// "all", "faces", "non-incident", "medial", "objects"; nullopt otherwise.
std::optional<VoronoiFilter> parse_voronoi_filter(std::string_view name);

/// Flat facets (DESIGN.md, "Flat facets"): maximal edge-connected sets of coplanar,
/// consistently oriented face sites. Straight chains: maximal runs of collinear edges joined at
/// vertices that no other edge leaves except edges inside facets (a straight crease or boundary
/// split by vertices, as CAD exporters and fillet tessellations make them); the union of a
/// chain's closed edges is one segment. Every site gets a carrier: the facet it lies inside (a
/// face, an edge between two faces of one facet, a vertex all of whose edges are such), the
/// chain it lies in (its edges and inner vertices), else itself.
class Carriers {
 public:
  /// `angle_tolerance` (radians): two faces across a manifold edge join one facet when their
  /// normals differ by at most this angle and each one's far vertex is within
  /// angle_tolerance * (edge length) of the other's plane; two edges at a vertex join one chain
  /// when their directions are opposite within this angle.
  explicit Carriers(const SiteSet& sites, double angle_tolerance = 1e-6);

  std::size_t num_facets() const { return facet_first_.size() - 1; }
  std::size_t num_chains() const { return chain_first_.size() - 1; }
  /// Facet of a face site.
  std::uint32_t facet_of_face(SiteId face) const;
  /// True when the site lies inside a facet (its carrier is that facet).
  bool in_facet(SiteId id) const { return (carrier_[id] & kKindBits) == kFacetBit; }
  /// True when the site is an edge or inner vertex of a straight chain.
  bool in_chain(SiteId id) const { return (carrier_[id] & kKindBits) == kChainBit; }
  /// An edge or vertex inside a flat facet (a diagonal, a fan centre) or an inner vertex of a
  /// straight chain: its region is a half-plane, a ray or a planar wedge, without volume.
  bool flat(SiteId id) const;
  /// Carrier code: facet index | kFacetBit, chain index | kChainBit, or the site id itself.
  std::uint32_t carrier(SiteId id) const { return carrier_[id]; }
  /// Carriers equal, or one carrier's closure holds the other.
  bool incident(SiteId a, SiteId b) const;
  /// The face sites of a facet (its index, without kFacetBit).
  std::span<const SiteId> facet_faces(std::uint32_t facet) const {
    return {facet_faces_.data() + facet_first_[facet],
            facet_faces_.data() + facet_first_[facet + 1]};
  }
  /// The edge sites of a chain (its index, without kChainBit), in order along it.
  std::span<const SiteId> chain_edges(std::uint32_t chain) const {
    return {chain_edges_.data() + chain_first_[chain],
            chain_edges_.data() + chain_first_[chain + 1]};
  }

  /// The site that stands for `id` in the diagram: the lowest face of its facet when `id` lies
  /// in one (a face, or an edge or vertex inside the facet), the lowest edge of its chain when
  /// it lies in one, else `id` itself. The regions of a facet's faces, diagonals and fan centres
  /// are one region, the facet's; those of a chain's edges and inner vertices, the chain's.
  SiteId representative(SiteId id) const {
    const std::uint32_t c = carrier_[id];
    switch (c & kKindBits) {
      case kFacetBit:
        return facet_faces_[facet_first_[c & ~kKindBits]];
      case kChainBit:
        return chain_rep_[c & ~kKindBits];
      default:
        return id;
    }
  }
  /// The faces of the facet `face` lies in (just `face` for a facet of one face).
  std::span<const SiteId> facet_of(SiteId face) const { return facet_faces(facet_of_face(face)); }
  /// For a face of a facet of several faces or an edge of a chain, the closed sites whose union
  /// is its carrier (the facet's faces, the chain's edges); empty otherwise.
  std::span<const SiteId> parts(SiteId id) const {
    const std::uint32_t c = carrier_[id];
    if ((c & kKindBits) == kChainBit && sites_->kind(id) == SiteKind::kEdge) {
      return chain_edges(c & ~kKindBits);
    }
    if ((c & kKindBits) == kFacetBit && sites_->kind(id) == SiteKind::kFace) {
      const auto faces = facet_faces(c & ~kKindBits);
      if (faces.size() > 1) return faces;
    }
    return {};
  }

  static constexpr std::uint32_t kFacetBit = 0x80000000u;
  static constexpr std::uint32_t kChainBit = 0x40000000u;
  static constexpr std::uint32_t kKindBits = kFacetBit | kChainBit;

 private:
  bool site_in_facet_closure(SiteId site, std::uint32_t facet) const;
  // incident() for sites whose carriers are not chains.
  bool incident_unchained(SiteId a, SiteId b) const;
  void build_chains(double angle_tolerance);
  const SiteSet* sites_;
  std::vector<std::uint32_t> carrier_;
  std::vector<std::uint32_t> face_facet_;   // face local index -> facet
  std::vector<std::uint32_t> facet_first_;  // CSR over facet faces (site ids)
  std::vector<SiteId> facet_faces_;
  std::vector<std::uint32_t> chain_first_{0};  // CSR over chain edges (site ids)
  std::vector<SiteId> chain_edges_;
  std::vector<SiteId> chain_rep_;  // lowest edge of each chain
};

/// The pair filter of a consumer, and what it means for refinement.
class PairFilter {
 public:
  /// `inside` is required for kMedial (and ignored otherwise); it must outlive the filter.
  PairFilter(const SiteSet& sites, VoronoiFilter filter, const WindingNumber* inside = nullptr,
             double facet_angle_tolerance = 1e-6);

  VoronoiFilter kind() const { return kind_; }
  const SiteSet& sites() const { return *sites_; }
  const Carriers& carriers() const { return carriers_; }
  /// True when the sheet between a and b is kept (before the medial inside test).
  bool keep(SiteId a, SiteId b) const;
  /// Carriers::flat: the site's region has no volume, so it has no sheet of positive area with
  /// any site; `non-incident` and `medial` drop its pairs.
  bool flat(SiteId id) const { return carriers_.flat(id); }
  /// True when some pair of `labels` is kept.
  bool keeps_any(std::span<const SiteId> labels) const;
  /// False when the cell provably holds nothing the filter keeps beyond the pairs (kMedial: the
  /// cell is wholly outside the solid). Conservative: true when unsure.
  bool cell_may_hold(const CellView& cell) const;
  /// kMedial: point inside the solid (certified winding number). True for other filters.
  bool inside(const Vec3& p) const;

 private:
  const SiteSet* sites_;
  VoronoiFilter kind_;
  const WindingNumber* inside_;
  Carriers carriers_;
};

/// Tolerances of the numerical solves, relative to the scene's bbox diagonal L.
struct PolygonizeTolerances {
  double residual = 1e-11;  ///< |d_A - d_B| at an accepted point, relative to L; also the snap
                            ///< distance to an element's boundary point that already solves it
};

/// Default of VoronoiOptions::tolerance, relative to L.
inline constexpr double kDefaultSheetTolerance = 1e-3;

/// Refinement predicate for TetGridOptions::refine: refine while the cell holds a kept pair and
/// is not canonical (|L| != |V|, a flat facet's parts counted as one site, or an edge, face or
/// cell point is missing, leaves its element or has another site of L nearer), or is canonical
/// with a sheet triangle farther than `tolerance` L from its bisector (at its edge midpoints and
/// centroid; planar sheets never refine for it). Pure function of the cell view. `filter` must
/// outlive it. A leaf the corner labels fail stops refining once its in-cell complex is accepted
/// and its curved sheets' chords are within the tolerance.
std::function<bool(const CellView&)> voronoi_refinement(const PairFilter& filter,
                                                        const PolygonizeTolerances& tol = {},
                                                        double tolerance = kDefaultSheetTolerance);

/// Where a welded output point came from.
enum class PointOrigin : std::uint8_t {
  kCorner = 0,  ///< a grid corner that lies on the bisectors (snapped)
  kEdge = 1,    ///< root of d_A - d_B on a tet edge
  kFace = 2,    ///< d_A = d_B = d_C on a tet face (a Voronoi edge crossing)
  kCell = 3,    ///< d_A = d_B = d_C = d_D inside a tet (a Voronoi vertex)
};

/// The polygonized diagram: a labeled, welded, non-manifold soup.
struct VoronoiSurface {
  struct Point {
    Vec3 position;
    double distance = 0.0;  ///< distance to the generators (of the lowest-id generator)
    PointOrigin origin = PointOrigin::kEdge;
    bool exact = true;  ///< false for a fall-back estimate (not on the bisectors)
  };
  struct Triangle {
    std::array<std::uint32_t, 3> v{};  ///< oriented so the normal points from site a to site b
    SiteId a = kNoSite, b = kNoSite;   ///< generators, a < b
    bool fallback = false;             ///< from a cell polygonized by its corner labels only
  };
  struct Segment {  ///< a piece of a Voronoi edge (three regions meet)
    std::array<std::uint32_t, 2> v{};
    std::array<SiteId, 3> sites{};  ///< ascending
    bool fallback = false;
  };
  struct Vertex {  ///< a Voronoi vertex (four regions meet)
    std::uint32_t v = 0;
    std::array<SiteId, 4> sites{};  ///< ascending
    bool fallback = false;
  };
  std::vector<Point> points;
  std::vector<Triangle> triangles;
  std::vector<Segment> segments;
  std::vector<Vertex> vertices;
};

struct PolygonizeStats {
  std::uint64_t cells = 0;            ///< grid cells created (interior + leaves)
  std::uint64_t leaves = 0;           ///< leaf cells visited by the extraction
  std::uint64_t surface_cells = 0;    ///< leaves with a kept pair among their corner labels
  std::uint64_t canonical_cells = 0;  ///< of those, canonical (exact output)
  std::uint64_t fallback_cells = 0;   ///< of those, polygonized by corner labels at the depth limit
  std::uint64_t complex_cells = 0;    ///< of the canonical ones, by their in-cell complex (exact)
  std::uint64_t patched_cells = 0;    ///< of the fallback ones, estimated from their faces by a
                                      ///< patch (diagram/leaf_patch.h) where a neighbour's
                                      ///< complex needs it
  std::uint64_t failed_face_solves = 0;  ///< face points estimated (no solution on the face)
  std::uint64_t failed_cell_solves = 0;  ///< cell points estimated
  std::uint64_t triangles = 0;
  std::uint64_t segments = 0;
  std::uint64_t vertices = 0;
  std::uint64_t grid_triangles = 0;  ///< triangles before planar sheets were merged
  std::uint64_t planar_sheets = 0;   ///< planar regions retriangulated (merge_planar_sheets)
  double seconds_grid = 0.0;
  double seconds_extract = 0.0;
  double seconds_total = 0.0;
};

struct PolygonizeOptions {
  PolygonizeTolerances tolerances;
  int threads = 0;  ///< 0: TBB's default; the output never depends on it
  /// Retriangulate each planar sheet (two face sites, or two vertex sites: their bisector is a
  /// plane) from its boundary: no vertices inside it, straight boundary runs as one edge. The
  /// kept vertices are the grid's exact points; fallback and curved sheets are left as they are.
  bool merge_planar_sheets = true;
};

struct VoronoiResult {
  Error error;  ///< kInvalidArgument for options out of range; then the rest is empty
  VoronoiSurface surface;
  PolygonizeStats stats;
};

/// Extracts the kept sheets of `filter` from every leaf of `grid`. Canonical leaves give exact
/// points; other leaves are polygonized by their corner labels (fall-back, counted). Points are
/// welded by global lattice keys: same output bytes for any thread count, no cracks.
VoronoiResult polygonize(const TetGrid& grid, const PairFilter& filter,
                         const PolygonizeOptions& options = {});

/// The whole job: grid refined by voronoi_refinement(filter), then polygonize.
struct VoronoiOptions {
  VoronoiFilter filter = VoronoiFilter::kAll;
  int resolution = 16;         ///< base cubes along the longest domain axis
  int max_depth = 12;          ///< bisections below a base cube's Kuhn tetrahedra (3 per halving)
  /// Relative to L: a canonical leaf refines while its sheet triangles are farther than this from
  /// their bisectors (below max_depth); curved sheets follow it, planar ones never refine for it.
  double tolerance = kDefaultSheetTolerance;
  double margin = 0.05;        ///< domain = bbox grown by margin * L (ignored when `domain` is set)
  Eigen::AlignedBox3d domain;  ///< empty: from margin
  /// With the default domain, shift the lattice off the input's round coordinates and symmetry
  /// planes (TetGridOptions::stagger): on CAD parts it takes a tenth to a third of the cells.
  bool stagger = true;
  /// Refine to max_depth everywhere (a uniform grid, the paper's non-adaptive setting).
  bool uniform = false;
  double facet_angle_tolerance = 1e-6;
  /// > 0: the grid may hold at most about this many cells (TetGridOptions::max_cells); a
  /// refinement that would pass it fails (kInvalidArgument, as the offsets' budget) instead of
  /// exhausting memory.
  std::uint64_t max_cells = 0;
  PolygonizeOptions polygonize;
};
/// The grid voronoi_diagram builds for these options (without its refinement predicate): the
/// domain, margin, resolution, depth and threads.
TetGridOptions grid_options(const VoronoiOptions& options);

/// kInvalidArgument naming the first option out of its range (by its field name), else kOk:
/// resolution >= 1, max_depth in [0, 60], margin >= 0, domain empty or finite with min < max,
/// threads in [0, 1024], facet_angle_tolerance >= 0, tolerance > 0, tolerances.residual > 0
/// (all finite).
Error check_options(const VoronoiOptions& options);
/// check_options, then refuses a grid that would start with more than 2e9 cells (the root
/// tetrahedra, or every leaf of a uniform grid), then the grid and polygonize.
VoronoiResult voronoi_diagram(const SiteSet& sites, const VoronoiOptions& options);

/// PLY soup of the sheets: per-vertex `distance` (double) and `exact` (uint 0/1), per-face
/// `site_a site_b kind_a kind_b object_a object_b fallback` (uint).
PlySoup sheets_to_ply(const VoronoiSurface& surface, const SiteSet& sites);
/// PLY of the Voronoi edges: the surface's points, edges with `site_a site_b site_c`, and the
/// Voronoi vertices as a per-vertex `generators` count (4 at a vertex, else 0).
PlySoup edges_to_ply(const VoronoiSurface& surface, const SiteSet& sites);

/// The Voronoi-edge segments chained into polylines (maximal runs of one generator triple).
struct VoronoiPolyline {
  std::vector<std::uint32_t> points;
  std::array<SiteId, 3> sites{};
  bool closed = false;
};
std::vector<VoronoiPolyline> voronoi_polylines(const VoronoiSurface& surface);

}  // namespace voronoi
