// Voronoi sites of a scene: vertices, open edges and open faces, with owners and incidence.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "voronoi/geometry.h"
#include "voronoi/scene.h"

namespace voronoi {

using SiteId = std::uint32_t;
inline constexpr SiteId kNoSite = std::numeric_limits<SiteId>::max();

/// One site. `v` holds its vertex indices (scene vertex ids): 1 for a vertex, 2 for an edge
/// (ascending), 3 for a face (in the orientation of its representative triangle).
struct Site {
  SiteKind kind = SiteKind::kVertex;
  std::uint32_t object = 0;    ///< owner object (index into Scene::objects)
  std::uint32_t triangle = 0;  ///< lowest-index scene triangle the site lies on
  std::array<std::uint32_t, 3> v{};
};

/// The running nearest site of a query point: what every label search keeps.
struct SiteCandidate {
  double sq = std::numeric_limits<double>::infinity();  ///< squared distance
  SiteId site = kNoSite;
  SiteKind kind = SiteKind::kFace;
  Vec3 point = Vec3::Zero();  ///< closest point, in the site's relative interior
};

/// The sites of a scene. Ids: vertices first (site id == scene vertex id), then edges (sorted by
/// their vertex pair), then faces (in triangle order). A degenerate (zero-area, exact test)
/// triangle contributes no face site (its edges cover it); duplicated triangles (same vertex
/// set, either orientation) contribute one face site. Immutable once built; cheap to query.
class SiteSet {
 public:
  SiteSet() = default;
  /// Builds the sites of `scene`. Cost O(n log n) in the number of triangles.
  explicit SiteSet(const Scene& scene);

  std::size_t size() const { return sites_.size(); }
  std::uint32_t num_vertices() const { return first_edge_; }
  std::uint32_t num_edges() const { return first_face_ - first_edge_; }
  std::uint32_t num_faces() const {
    return static_cast<std::uint32_t>(sites_.size()) - first_face_;
  }
  SiteId first_edge() const { return first_edge_; }
  SiteId first_face() const { return first_face_; }

  const Site& site(SiteId id) const { return sites_[id]; }
  SiteKind kind(SiteId id) const { return sites_[id].kind; }
  std::uint32_t owner(SiteId id) const { return sites_[id].object; }

  /// Edges and faces a vertex bounds; faces an edge bounds (ascending site ids).
  std::span<const SiteId> vertex_edges(SiteId vertex) const;
  std::span<const SiteId> vertex_faces(SiteId vertex) const;
  std::span<const SiteId> edge_faces(SiteId edge) const;

  /// The seven sites of scene triangle t: its vertices (a, b, c), its edges (ab, bc, ca; kNoSite
  /// where two corners coincide) and its face (kNoSite when degenerate).
  const std::array<SiteId, 7>& triangle_sites(std::uint32_t t) const { return tri_sites_[t]; }
  /// True when scene triangle t has zero area (exact predicate).
  bool triangle_degenerate(std::uint32_t t) const { return tri_sites_[t][6] == kNoSite; }

  /// Position of vertex site / endpoints of a site.
  const Vec3& point(std::uint32_t scene_vertex) const { return (*vertices_)[scene_vertex]; }

  /// Squared distance from p to the closure of site `id` (convex and 1-Lipschitz after sqrt).
  double squared_distance(SiteId id, const Vec3& p) const;
  /// Closest point of the closure of site `id` to p (the point squared_distance measures to).
  Vec3 closest_point(SiteId id, const Vec3& p) const;

  /// Interior candidate: true when the closest point of the site's closure to p lies in the
  /// site's relative interior (always for a vertex); `sq`, `point` receive it. Computed from the
  /// site's canonical vertex order, so every caller gets bitwise the same value.
  bool candidate(SiteId id, const Vec3& p, double& sq, Vec3& point) const;

  /// Offers site `id` to the running best for p: taken when its interior candidate exists and
  /// comes first in label_less order. The one place every label search decides.
  void offer(SiteCandidate& best, SiteId id, const Vec3& p) const;
  /// The label of p among `ids` (kNoSite when none has an interior candidate). Equals the
  /// brute-force label bit for bit whenever `ids` holds it. `hint`: a site likely to be near p
  /// (a neighbour's label), tried first so that the others are pruned sooner; the result is the
  /// same with or without it whenever `ids` holds the label.
  SiteCandidate nearest_among(std::span<const SiteId> ids, const Vec3& p,
                              SiteId hint = kNoSite) const;

  /// Unit angle-weighted pseudonormal (Baerentzen & Aanaes) of a site: a face's normal, an edge's
  /// mean of its faces' normals, a vertex's angle-weighted mean. Zero where undefined (an edge
  /// or vertex that bounds no face). Meaningful for closed, consistently oriented meshes.
  const Vec3& pseudonormal(SiteId id) const { return pseudonormals_[id]; }

 private:
  const std::vector<Vec3>* vertices_ = nullptr;
  std::vector<Site> sites_;
  SiteId first_edge_ = 0;
  SiteId first_face_ = 0;
  std::vector<std::uint32_t> ve_offset_, ve_;  // vertex -> edges (CSR)
  std::vector<std::uint32_t> vf_offset_, vf_;  // vertex -> faces
  std::vector<std::uint32_t> ef_offset_, ef_;  // edge (local index) -> faces
  std::vector<std::array<SiteId, 7>> tri_sites_;
  std::vector<Vec3> pseudonormals_;
  struct Sphere {
    Vec3 center;
    double radius;
  };
  std::vector<Sphere> spheres_;    // per site: a ball holding its closure (nearest_among's pruning)
  std::vector<double> face_slab_;  // per face: its corners' largest distance off its plane
};

/// Deterministic total order of labels: smaller squared distance, then vertex before edge
/// before face, then lower site id. Used wherever a nearest site is chosen.
inline bool label_less(double sq_a, SiteKind kind_a, SiteId id_a, double sq_b, SiteKind kind_b,
                       SiteId id_b) {
  if (sq_a != sq_b) return sq_a < sq_b;
  if (kind_a != kind_b) return kind_a < kind_b;
  return id_a < id_b;
}

}  // namespace voronoi
