// The in-cell complex of one leaf (internal to libvoronoi's diagram/; DESIGN.md "Polygonization",
// the in-cell complex): the Voronoi diagram restricted to the tetrahedron, computed from the
// leaf's whole label set instead of its corner labels, so that a region with no corner in the
// leaf, a Voronoi edge or vertex anywhere in it, come out exact without refining.
//
// Combinatorics from the piecewise-linear model (diagram/cell_model.h): a face of a flat facet
// stands for the facet (Carriers::representative), whose distance is the signed distance to its
// representative face's plane on the union of the prisms of its faces in the label set (exact);
// an edge (or straight chain) and a vertex get the interpolant at T's corners of the distance to
// their line or point, on the union of their domains (diagram/site_domains.h; exact). So the
// regions are T cut by the domains' walls and the facets' planes, and in each piece the lower
// envelope of the active affine models: convex polytopes clipped by halfspaces. Every vertex of
// a kept sheet on an element of T (a tet edge: two sites equidistant; a face: three; inside:
// four) is then solved on its element, linearly where its generators are facets (exact), else by
// Newton on the exact distances from the model's point, and checked: inside its element, each
// generator's foot in its closed site, no label of the set nearer. Where a curved model ends on
// a wall it shares with a site of its closure (a face's prism wall is its edge's domain wall,
// where their true distances are equal but their models are not), a vertex on that wall takes
// both as generators, so the sheets on either side meet on the same point.
//
// Sheets are convex polygons of those vertices, fanned; a curved sheet's triangles are chords of
// its true surface, and deviation() says how far (the refinement's tolerance test).
//
// A complex with a vertex that is not in general position (within 1e-7 of a lower element than
// its generators call for, a site within 1e-6 h of tying it) is rejected, and so is one whose
// sheets or Voronoi edges do not close (a sheet's side through T off every Voronoi edge), a fan
// triangle turned against the true sheet, or a planar sheet's triangle that another site
// undercuts inside (a region the model missed); the caller then polygonizes the leaf by its
// corner labels, or by a patch (diagram/leaf_patch.h). A point whose generators are the corner
// labels of its element gets that element's plain key, so it welds with the point a corner-label
// neighbour computes there; any other point carries its generators in its key (a degenerate one
// on T's boundary too: its faces are then incompatible, so the neighbours use their complexes,
// which find it). incompatible_faces() compares each face's points and the sheets' traces
// between them with what corner labels put there. The `all` filter
// keeps the sheet between a site and its own edge (a domain wall, which the curved model does
// not put where it is), so under it the complex is built only where faces alone own T.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "diagram/cell_analysis.h"
#include "diagram/convex_polytope.h"

namespace voronoi::diagram {

class CellComplex {
 public:
  enum class Status {
    kNotExact,   // outside the model's reach (too many sites, a facet not planar): not built
    kRejected,   // degenerate or not closed: polygonize by corner labels
    kNoSurface,  // no kept pair has a sheet in T
    kAccepted,
  };

  struct Segment {
    std::uint32_t a = 0, b = 0;  // indices into points()
    std::array<SiteId, 3> sites{};
  };
  struct Vertex {
    std::uint32_t v = 0;
    std::array<SiteId, 4> sites{};
  };

  /// Facets, and edges (or chains) and vertices whose domains meet T, past which the complex
  /// is not built (kNotExact): its pieces multiply (tessellated hole rims). bench_voronoi's
  /// parts at N = 48: 8 and 8 everywhere left 54.8k (bracket) and 48.6k (flange) fallback
  /// leaves where 4 and 3 leave 62.1k and 57.8k, for 1.7x and 1.5x the time (8.2 s against
  /// 4.8 s, 5.5 s against 3.7 s); so the extraction asks for kWide only where kDefault refused.
  struct Limits {
    int facets = 4;
    int curved = 3;
    static const Limits kDefault, kWide;
  };

  /// `solver`'s tolerance is the residual (absolute) a solved point must meet.
  CellComplex(const PairFilter& filter, const Solver& solver,
              const std::array<const Corner*, 4>& corners, std::span<const SiteId> labels,
              Limits limits = Limits::kDefault);

  Status status() const { return status_; }
  const std::vector<CellPoint>& points() const { return points_; }
  /// The kept sheets, fans over points() oriented from site a to site b (a < b).
  const std::vector<LocalTriangle>& triangles() const { return triangles_; }
  /// Voronoi-edge segments with at least one kept pair.
  const std::vector<Segment>& segments() const { return segments_; }
  /// Voronoi vertices inside T with at least one kept pair.
  const std::vector<Vertex>& vertices() const { return vertices_; }
  /// How far the kept sheets' triangles are from their true bisectors (at their edge midpoints
  /// and centroids, |phi_a - phi_b| over its gradient's length): 0 where every kept sheet is
  /// between facets (a plane).
  double deviation() const { return deviation_; }

  /// Bit f (faces in kFaces order over the corners in ascending keys) set when the kept sheets
  /// meet face f other than a corner-label cell would have them (a region crossing it with no
  /// corner on it): a neighbour across it must then use its complex too, or the sheets crack.
  unsigned incompatible_faces() const { return incompatible_; }
  /// The element key of face f (its ascending corner keys), as a face point's plain key.
  /// `by_key`: a leaf's corners in ascending keys.
  static PointKey face_key(const std::array<const Corner*, 4>& by_key, int f) {
    PointKey k;
    k.dim = 2;
    k.k = {by_key[kFaces[f][0]]->key, by_key[kFaces[f][1]]->key, by_key[kFaces[f][2]]->key, 0};
    return k;
  }
  PointKey face_key(int f) const { return face_key(c_, f); }

 private:
  // A facet (or lone face) on one side of its plane, or an edge, chain or vertex: one affine
  // distance.
  struct Carrier {
    SiteId rep = kNoSite;
    int side = 1;
    Halfspace value;  // the signed distance, >= 0 on this side (local coordinates); the
                      // interpolant of the distance to the line or point when curved
    bool curved = false;
    int domain = -1;  // index in domains_
  };
  // A site's domain near T: the domains of its parts among the labels (a facet's faces' prisms,
  // a chain's edges' domains, a vertex's cone), each convex, and the walls of the boundary of
  // their union, the planes pieces are split by.
  struct Domain {
    SiteId rep = kNoSite;
    Halfspace plane{Vec3::Zero(), 1.0};  // a facet's plane (unit normal); else positive
    std::vector<std::vector<Halfspace>> parts;
    std::vector<Halfspace> walls;        // boundary walls that cross T, and the plane if it does
    int plane_wall = -1;                 // the plane's index in walls
    std::array<int, 2> carrier{-1, -1};  // per side (+, -)
  };
  static constexpr int kMaxGenerators = 6;  // sites (a face's corner below a sheet: its face,
                                            // two edges and vertex with the site across)
  static constexpr int kMaxTies = 12;       // carriers (a facet's two sides count twice)
  struct Vert {
    PointKey key;
    int dim = 0;                            // 1 edge, 2 face, 3 cell
    std::array<int, 4> corner{};            // the element's corners (sorted order), dim + 1 of them
    std::array<int, kMaxTies> gen{};        // carrier indices
    std::array<int, kMaxTies> partner{};    // tied by a wall shared with this gen, not by the
                                            // model (-1)
    int count = 0;
    std::array<Halfspace, 4> walls{};  // the shared walls it lies on (exact linear equations)
    int nwalls = 0;
    std::array<SiteId, kMaxGenerators> reps{};  // their sites (ascending, distinct), kNoSite after
    int sites = 0;                              // dim + 1, more where degenerate
    Vec3 m = Vec3::Zero();                      // local coordinates: the model's point
    Vec3 x = Vec3::Zero();                      // and the solved one
    double d = 0.0;                             // its distance to the generators
  };

  bool add_facet(SiteId rep, std::span<const SiteId> faces);
  void add_curved(SiteId rep, std::span<const SiteId> parts);
  void split(const ConvexPolytope& piece, const std::vector<int>& candidates);
  void leaf(const ConvexPolytope& piece, std::vector<int> live);
  bool crosses(const Halfspace& h) const;  // T has corners on both sides of h
  bool in_domain(int carrier, const Vec3& x, double slack) const;
  // The barycentric coordinates of x (local) over c_ (in order).
  std::array<double, 4> barycentric(const Vec3& x) const {
    const Vec3 l = to_bary_ * x;
    return {1.0 - l.sum(), l[0], l[1], l[2]};
  }
  bool classify(const Vec3& x, int a, int b);
  bool solve(Vert& v) const;
  bool newton(Vert& v, const Vec3& origin, const Eigen::MatrixXd& E, std::span<const SiteId> g,
              Eigen::VectorXd u) const;
  bool solve_on_edge(Vert& v, SiteId a, SiteId b) const;
  bool in_element_on_diagram(Vert& v) const;
  bool on_diagram(Vert& v) const;
  bool assemble();
  unsigned compare_faces() const;

  const PairFilter& filter_;
  Solver solver_;  // scoped to the labels
  std::span<const SiteId> labels_;
  double tol_ = 0.0;
  std::array<const Corner*, 4> c_{};  // ascending keys
  std::array<SiteId, 4> lab_{};       // corner labels (representatives)
  Vec3 origin_ = Vec3::Zero();
  std::array<Vec3, 4> p_{};  // corners, local coordinates
  Eigen::Matrix3d to_bary_ = Eigen::Matrix3d::Zero();
  double h_ = 0.0, eps_ = 0.0;
  std::vector<Domain> domains_;
  std::vector<Carrier> carriers_;
  std::vector<std::pair<int, int>> pairs_;  // kept carrier pairs seen (a < b), per candidate
  std::vector<std::vector<Vec3>> candidates_;
  std::vector<Vert> verts_;
  int pieces_ = 0;
  bool ok_ = true;
  double deviation_ = 0.0;
  unsigned incompatible_ = 0;

  Status status_ = Status::kNotExact;
  std::vector<CellPoint> points_;
  std::vector<LocalTriangle> triangles_;
  std::vector<Segment> segments_;
  std::vector<Vertex> vertices_;
};

inline constexpr CellComplex::Limits CellComplex::Limits::kDefault{4, 3};
inline constexpr CellComplex::Limits CellComplex::Limits::kWide{8, 8};

}  // namespace voronoi::diagram
