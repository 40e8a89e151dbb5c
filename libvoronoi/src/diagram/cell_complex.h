// The in-cell complex of one leaf (internal to libvoronoi's diagram/; DESIGN.md "Polygonization",
// the in-cell complex): the Voronoi diagram restricted to the tetrahedron, computed from the
// leaf's whole label set instead of its corner labels, so that a region with no corner in the
// leaf, a Voronoi edge or vertex anywhere in it, come out exact without refining.
//
// Built today for the leaves where the piecewise-linear model (diagram/cell_model.h) is the exact
// distance: every label that owns volume is a face. A face of a flat facet stands for the facet
// (Carriers::representative), whose distance is the signed distance to its representative face's
// plane on the union of the prisms of its faces in the label set (a face of the facet outside the
// set owns nothing of T: the set is sound). So the regions are T cut by the walls of those prisms
// and by the facets' planes, and in each piece the lower envelope of the active planes: convex
// polytopes clipped by halfspaces. Every vertex of a kept sheet is then solved from its linear
// equations on its element (a tet edge: two sites equidistant; a face: three; inside: four) and
// checked: inside its element, in its generators' domains, no label nearer.
//
// A complex with a vertex that is not in general position (within 1e-7 of a lower element than
// its generators call for, more generators than its element takes, a site within 1e-6 h of tying
// it) is rejected, and so is one whose sheets or Voronoi edges do not close; the caller then
// polygonizes the leaf by its corner labels as before. A point whose generators are the corner
// labels of its element gets that element's plain key, so it welds with the point a corner-label
// neighbour computes there; any other point carries its generators in its key.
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
    kNotExact,   // a label owning volume is not a face (or a facet is not planar): not built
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

  /// `tol`: the residual tolerance (absolute) a solved point must meet.
  CellComplex(const PairFilter& filter, const std::array<const Corner*, 4>& corners,
              std::span<const SiteId> labels, double tol);

  Status status() const { return status_; }
  const std::vector<CellPoint>& points() const { return points_; }
  /// The kept sheets, fans over points() oriented from site a to site b (a < b).
  const std::vector<LocalTriangle>& triangles() const { return triangles_; }
  /// Voronoi-edge segments with at least one kept pair.
  const std::vector<Segment>& segments() const { return segments_; }
  /// Voronoi vertices inside T with at least one kept pair.
  const std::vector<Vertex>& vertices() const { return vertices_; }

  /// Bit f (faces in kFaces order over the corners in ascending keys) set when the kept sheets
  /// meet face f other than a corner-label cell would have them (a region crossing it with no
  /// corner on it): a neighbour across it must then use its complex too, or the sheets crack.
  unsigned incompatible_faces() const { return incompatible_; }
  /// The element key of face f (its ascending corner keys), as a face point's plain key.
  PointKey face_key(int f) const {
    PointKey k;
    k.dim = 2;
    k.k = {c_[kFaces[f][0]]->key, c_[kFaces[f][1]]->key, c_[kFaces[f][2]]->key, 0};
    return k;
  }

 private:
  // A facet (or lone face) on one side of its plane: one affine distance.
  struct Carrier {
    SiteId rep = kNoSite;
    int side = 1;
    Halfspace value;  // the signed distance, >= 0 on this side (local coordinates)
  };
  // A facet's domain near T: its faces' prisms (inward walls per face) and the walls of the
  // boundary of their union, the planes pieces are split by.
  struct Domain {
    SiteId rep = kNoSite;
    Halfspace plane;  // the representative face's plane (unit normal)
    std::vector<std::array<Halfspace, 3>> faces;
    std::vector<Halfspace> walls;        // boundary walls that cross T, and the plane if it does
    int plane_wall = -1;                 // the plane's index in walls
    std::array<int, 2> carrier{-1, -1};  // per side (+, -)
  };
  static constexpr int kMaxGenerators = 4;
  struct Vert {
    PointKey key;
    int dim = 0;                            // 1 edge, 2 face, 3 cell
    std::array<int, 4> corner{};            // the element's corners (sorted order), dim + 1 of them
    std::array<int, kMaxGenerators> gen{};  // carrier indices: dim + 1, more where degenerate
    int count = 0;
    Vec3 x = Vec3::Zero();  // local coordinates, solved
  };

  bool add_facet(SiteId rep, std::span<const SiteId> faces);
  void split(const ConvexPolytope& piece, const std::vector<int>& candidates);
  void leaf(const ConvexPolytope& piece, std::vector<int> live);
  bool in_domain(int carrier, const Vec3& x, double slack) const;
  bool classify(const Vec3& x, int a, int b);
  bool solve(Vert& v) const;
  bool assemble();
  unsigned compare_faces() const;

  const PairFilter& filter_;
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
  unsigned incompatible_ = 0;

  Status status_ = Status::kNotExact;
  std::vector<CellPoint> points_;
  std::vector<LocalTriangle> triangles_;
  std::vector<Segment> segments_;
  std::vector<Vertex> vertices_;
};

}  // namespace voronoi::diagram
