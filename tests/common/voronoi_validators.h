// Validators for the polygonized Voronoi diagram (voronoi::polygonize / voronoi_diagram).
//
// Every check is made against direct distance computations on the sites (SiteSet::squared_distance,
// the distance to a site's closure) and, for "is any other site nearer", against the brute-force
// nearest site (voronoi::nearest_brute_force), never against the grid's labels or the
// polygonizer's own solves. Each validator returns measured maxima and counts so a test can EXPECT
// on them, and keeps a few human-readable examples of what failed.
//
// Tolerances are relative to L, the bbox diagonal of the scene's vertices (DESIGN.md,
// Conventions).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "voronoi/nearest.h"
#include "voronoi/polygonize.h"
#include "voronoi/sites.h"

namespace vorotet_test {

/// What every validator needs: the sites, the scale L, the grid domain, the tolerance, and how
/// to find the sites near a point.
class DiagramOracle {
 public:
  /// `domain`: the grid's domain box (grid_domain() computes it for voronoi_diagram options).
  /// `use_bvh`: find candidate sites with NearestQuery::sites_near (a sound broad phase: every
  /// site whose closure is within r of p has its bbox within r of p) and evaluate their
  /// distances directly; otherwise scan every site (O(#sites) per query, the default for
  /// small scenes).
  DiagramOracle(const voronoi::SiteSet& sites, const Eigen::AlignedBox3d& domain,
                double tol = 1e-9, bool use_bvh = false);
  ~DiagramOracle();

  const voronoi::SiteSet& sites() const { return *sites_; }
  double L() const { return L_; }
  double tol() const { return tol_; }  ///< relative to L
  double abs_tol() const { return tol_ * L_; }
  const Eigen::AlignedBox3d& domain() const { return domain_; }

  /// Distance from p to the closure of site `id`; for a face, to its flat facet (the union of
  /// the closed faces of the facet it lies in, voronoi::Carriers with the default tolerance),
  /// for an edge of a straight chain to the chain: a sheet's site stands for its carrier
  /// (docs/polygonize.md, "Filters and carriers").
  double distance(voronoi::SiteId id, const voronoi::Vec3& p) const;
  /// The site itself, or the part of its facet or chain nearest to p.
  voronoi::SiteId nearest_part(voronoi::SiteId id, const voronoi::Vec3& p) const;
  /// voronoi::Carriers::representative: the lowest face of the facet (lowest edge of the chain)
  /// a site lies in, else itself.
  voronoi::SiteId representative(voronoi::SiteId id) const;
  /// Distance from p to the union of all sites: brute force, or (BVH mode) the minimum over
  /// the sites within `upper` of p, capped at `upper` (exact whenever the answer is < upper).
  double nearest_distance(const voronoi::Vec3& p, double upper) const;
  /// Every site with distance(id, p) <= r (ascending ids).
  std::vector<voronoi::SiteId> sites_within(const voronoi::Vec3& p, double r) const;
  /// Bit mask of the domain box faces p lies on within 1e-12 L: bit (2 axis + (max side)).
  int domain_faces(const voronoi::Vec3& p) const;

 private:
  const voronoi::SiteSet* sites_;
  Eigen::AlignedBox3d domain_;
  double L_ = 1.0;
  double tol_ = 1e-9;
  std::unique_ptr<voronoi::NearestQuery> bvh_;
  std::unique_ptr<voronoi::Carriers> carriers_;
};

/// Bbox diagonal of the sites' vertices (== Scene::diagonal()).
double site_diagonal(const voronoi::SiteSet& sites);

/// The domain TetGrid builds for voronoi_diagram(sites, options): options.domain or the vertex
/// bbox grown by margin * L, extended to whole base cubes (resolution along the longest axis).
/// Mirrors TetGrid's documented construction (base cubes from the box's min corner).
Eigen::AlignedBox3d grid_domain(const voronoi::SiteSet& sites,
                                const voronoi::VoronoiOptions& options);

/// 1. Bisector check of the sheets. For every triangle not flagged fallback, each of its three
/// corners p with generators a, b: gap = |d_a(p) - d_b(p)| / L (on the bisector) and
/// nearer = (min(d_a, d_b) - d(p)) / L with d the brute-force distance to all sites (no other
/// site nearer). Also the point's `distance` field against d_a of the lowest-id generator.
/// Closure distances tie on whole regions (where the closest point of a closed edge is its
/// endpoint, of a closed face on its boundary: beyond a crease, an incident vertex or edge), so
/// the gap alone cannot see a sheet placed inside such a region. A point of the closure of
/// VR(s) has its foot on the affine hull of s (line or plane) inside closed s, i.e.
/// dist(aff s, p) = d_s(p). foot = max over both generators of |d_s(p) - dist(aff s, p)| / L.
/// (Exact on true sheets; large on a sheet of a vertex and its own face, which share only a
/// line, or of two faces beyond their common crease, which are separated by the edge's region.)
/// A point counts as a violation when gap, nearer, foot or the field error > tol.
struct BisectorReport {
  std::size_t triangles = 0;        ///< non-fallback triangles checked
  std::size_t fallback_triangles = 0;
  std::size_t points = 0;           ///< corner evaluations (a point shared by k triangles: k)
  std::size_t inexact_points = 0;   ///< corners of non-fallback triangles flagged exact = false
  double max_gap = 0.0;             ///< max |d_a - d_b| / L
  double max_nearer = 0.0;          ///< max (min(d_a, d_b) - d) / L (0 when nothing is nearer)
  double max_distance_field = 0.0;  ///< max |Point::distance - d_a| / L
  double max_foot = 0.0;            ///< max over corners and generators of foot (see above)
  std::size_t foot_violations = 0;  ///< corners with foot > tol
  std::size_t bad_pairs = 0;        ///< triangles with a >= b or a site id out of range
  std::size_t violations = 0;       ///< corners failing one of the checks
  std::vector<std::string> examples;
};
BisectorReport check_bisectors(const DiagramOracle& oracle, const voronoi::VoronoiSurface& s);

/// 2. Voronoi edges (segments) and vertices, non-fallback only: every endpoint / vertex
/// equidistant to all its generators (max pairwise gap / L) and no site nearer.
struct JunctionReport {
  std::size_t segments = 0, vertices = 0;  ///< non-fallback ones checked
  std::size_t fallback_segments = 0, fallback_vertices = 0;
  double max_segment_gap = 0.0;   ///< max over endpoints of max_ij |d_i - d_j| / L (3 sites)
  double max_vertex_gap = 0.0;    ///< same for the 4 sites of a Voronoi vertex
  double max_nearer = 0.0;        ///< max (min_i d_i - d) / L
  double max_foot = 0.0;          ///< max foot gap over the generators (see BisectorReport)
  std::size_t bad_sites = 0;      ///< generator lists not strictly ascending
  std::size_t violations = 0;
  std::vector<std::string> examples;
};
JunctionReport check_junctions(const DiagramOracle& oracle, const voronoi::VoronoiSurface& s);

/// 3. Watertightness in the sense of the diagram. Triangles are grouped by generator pair (a
/// sheet); each undirected edge is counted per sheet. An edge used once (a sheet boundary edge)
/// must lie on a Voronoi edge (some third site c != a, b with |d_c - d_a| <= tol L at both
/// endpoints, the same c), on one face of the domain box (both endpoints, within 1e-12 L), or
/// on the input surface (both endpoints at distance <= tol L). Boundary edges of fallback
/// triangles or with an inexact endpoint cannot be located exactly: they are counted apart
/// (`unchecked_boundary_edges`) unless `check_fallback` is set.
struct WatertightReport {
  std::size_t sheets = 0;
  std::size_t triangles = 0;
  std::size_t degenerate_triangles = 0;  ///< a repeated corner index
  std::size_t edges = 0;                 ///< (sheet, undirected edge) pairs
  std::size_t boundary_edges = 0;        ///< used once within their sheet
  std::size_t unchecked_boundary_edges = 0;
  std::size_t on_voronoi_edge = 0, on_domain = 0, on_surface = 0;
  std::size_t violations = 0;            ///< boundary edges on none of the three
  std::size_t nonmanifold_edges = 0;     ///< used more than twice within one sheet
  std::size_t duplicate_triangles = 0;   ///< same pair and same three points as another one
  std::vector<std::string> examples;
};
WatertightReport check_watertight(const DiagramOracle& oracle, const voronoi::VoronoiSurface& s,
                                  bool check_fallback = false);

/// 4. Orientation. Within each sheet a shared edge must be traversed in opposite directions by
/// its two triangles; and each triangle's normal n must point from a to b: with
/// f = d_a - d_b and c the centroid, f(c + eps n) > f(c - eps n) (eps = 1e-3 of the longest
/// edge). Zero-area triangles are skipped and counted.
struct OrientationReport {
  std::size_t triangles = 0;         ///< checked (non-degenerate)
  std::size_t degenerate = 0;        ///< zero area (skipped)
  std::size_t inconsistent_edges = 0;  ///< shared edges traversed the same way twice in a sheet
  std::size_t wrong_normals = 0;
  std::size_t wrong_normals_incident = 0;  ///< of those, on pairs whose site closures touch
  bool include_fallback = false;
  std::vector<std::string> examples;
};
OrientationReport check_orientation(const DiagramOracle& oracle,
                                    const voronoi::VoronoiSurface& s,
                                    bool include_fallback = false);

/// 5. Determinism: sheets_to_ply and edges_to_ply encoded for threads = 1 and threads = 2.
struct DeterminismReport {
  bool sheets_equal = false, edges_equal = false;
  std::size_t sheet_bytes_1 = 0, sheet_bytes_2 = 0;
  std::size_t edge_bytes_1 = 0, edge_bytes_2 = 0;
  std::size_t first_difference = 0;  ///< byte offset of the first sheet-file difference
  bool encode_ok = false;
};
DeterminismReport check_determinism(const voronoi::SiteSet& sites,
                                    voronoi::VoronoiOptions options);

/// Everything 1-4 on one diagram.
struct DiagramReport {
  BisectorReport bisectors;
  JunctionReport junctions;
  WatertightReport watertight;
  OrientationReport orientation;
};
DiagramReport check_diagram(const DiagramOracle& oracle, const voronoi::VoronoiSurface& s);

/// One line summarizing a report (for SCOPED_TRACE / failure messages).
std::string summary(const DiagramReport& r);

/// True when sites a and b share a scene vertex (their closures touch).
bool closures_touch(const voronoi::SiteSet& sites, voronoi::SiteId a, voronoi::SiteId b);
/// Distance from p to the affine hull of a site (point, line or plane).
double affine_distance(const voronoi::SiteSet& sites, voronoi::SiteId id, const voronoi::Vec3& p);
/// |d_s(p) - affine_distance(s, p)| / L: zero iff the foot of p on aff(s) lies in closed s.
double foot_gap(const DiagramOracle& oracle, voronoi::SiteId s, const voronoi::Vec3& p);

/// Area of a triangle of the surface.
double triangle_area(const voronoi::VoronoiSurface& s, const voronoi::VoronoiSurface::Triangle& t);

}  // namespace vorotet_test
