#include "voronoi/sites.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "detail/exact.h"

namespace voronoi {
namespace {

// Compressed rows from (row, value) pairs; rows sorted, values ascending within a row.
void build_csr(std::uint32_t rows, std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
               std::vector<std::uint32_t>& offset, std::vector<std::uint32_t>& values) {
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  offset.assign(rows + 1, 0);
  for (const auto& [r, v] : pairs) ++offset[r + 1];
  for (std::uint32_t r = 0; r < rows; ++r) offset[r + 1] += offset[r];
  values.resize(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) values[i] = pairs[i].second;
}

double angle_between(const Vec3& u, const Vec3& w) {
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

}  // namespace

SiteSet::SiteSet(const Scene& scene) : vertices_(&scene.vertices) {
  const auto nv = static_cast<std::uint32_t>(scene.vertices.size());
  const auto nt = static_cast<std::uint32_t>(scene.triangles.size());

  // Vertex sites: one per scene vertex (the reader drops unreferenced vertices).
  sites_.resize(nv);
  std::vector<std::uint32_t> vertex_triangle(nv, std::numeric_limits<std::uint32_t>::max());
  for (std::uint32_t t = nt; t-- > 0;) {
    for (std::uint32_t v : scene.triangles[t]) vertex_triangle[v] = t;
  }
  for (std::uint32_t v = 0; v < nv; ++v) {
    Site& s = sites_[v];
    s.kind = SiteKind::kVertex;
    s.v = {v, v, v};
    s.triangle =
        vertex_triangle[v] == std::numeric_limits<std::uint32_t>::max() ? 0 : vertex_triangle[v];
    s.object = scene.triangle_object.empty() ? 0 : scene.triangle_object[s.triangle];
  }

  // Edge sites: unique unordered pairs of distinct vertices, sorted.
  struct EdgeRef {
    std::uint32_t lo, hi, tri;
    bool operator<(const EdgeRef& o) const {
      return lo != o.lo ? lo < o.lo : (hi != o.hi ? hi < o.hi : tri < o.tri);
    }
  };
  std::vector<EdgeRef> refs;
  refs.reserve(3 * std::size_t(nt));
  for (std::uint32_t t = 0; t < nt; ++t) {
    const Tri& tri = scene.triangles[t];
    for (int i = 0; i < 3; ++i) {
      std::uint32_t a = tri[i], b = tri[(i + 1) % 3];
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      refs.push_back({a, b, t});
    }
  }
  std::sort(refs.begin(), refs.end());
  first_edge_ = nv;
  for (std::size_t i = 0; i < refs.size(); ++i) {
    if (i > 0 && refs[i].lo == refs[i - 1].lo && refs[i].hi == refs[i - 1].hi) continue;
    Site s;
    s.kind = SiteKind::kEdge;
    s.v = {refs[i].lo, refs[i].hi, refs[i].hi};
    s.triangle = refs[i].tri;  // lowest triangle index: refs are sorted by tri within a pair
    s.object = scene.triangle_object.empty() ? 0 : scene.triangle_object[s.triangle];
    sites_.push_back(s);
  }
  first_face_ = static_cast<SiteId>(sites_.size());
  auto edge_id = [&](std::uint32_t a, std::uint32_t b) -> SiteId {
    if (a == b) return kNoSite;
    if (a > b) std::swap(a, b);
    // Edges occupy [first_edge_, first_face_), sorted by (lo, hi).
    auto it = std::lower_bound(sites_.begin() + first_edge_, sites_.begin() + first_face_,
                               std::make_pair(a, b),
                               [](const Site& s, const std::pair<std::uint32_t, std::uint32_t>& k) {
                                 return s.v[0] != k.first ? s.v[0] < k.first : s.v[1] < k.second;
                               });
    return static_cast<SiteId>(it - sites_.begin());
  };

  // Face sites: non-degenerate triangles, one per distinct vertex set, in triangle order.
  tri_sites_.resize(nt);
  std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>> keys;  // sorted set -> t
  keys.reserve(nt);
  for (std::uint32_t t = 0; t < nt; ++t) {
    std::array<std::uint32_t, 3> k = scene.triangles[t];
    std::sort(k.begin(), k.end());
    keys.push_back({k, t});
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::uint32_t> representative(nt);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const bool same = i > 0 && keys[i].first == keys[i - 1].first;
    representative[keys[i].second] = same ? representative[keys[i - 1].second] : keys[i].second;
  }
  std::vector<SiteId> face_of_representative(nt, kNoSite);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const Tri& tri = scene.triangles[t];
    auto& ts = tri_sites_[t];
    ts = {tri[0],
          tri[1],
          tri[2],
          edge_id(tri[0], tri[1]),
          edge_id(tri[1], tri[2]),
          edge_id(tri[2], tri[0]),
          kNoSite};
    const bool degenerate =
        tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] ||
        detail::collinear(scene.vertices[tri[0]], scene.vertices[tri[1]], scene.vertices[tri[2]]);
    if (degenerate) continue;
    const std::uint32_t r = representative[t];
    if (face_of_representative[r] == kNoSite) {
      // r <= t, and r is non-degenerate too (same vertex set), so r was handled first.
      Site s;
      s.kind = SiteKind::kFace;
      s.v = scene.triangles[r];
      s.triangle = r;
      s.object = scene.triangle_object.empty() ? 0 : scene.triangle_object[r];
      face_of_representative[r] = static_cast<SiteId>(sites_.size());
      sites_.push_back(s);
    }
    ts[6] = face_of_representative[r];
  }

  // Incidence.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (SiteId e = first_edge_; e < first_face_; ++e) {
    pairs.push_back({sites_[e].v[0], e});
    pairs.push_back({sites_[e].v[1], e});
  }
  build_csr(nv, pairs, ve_offset_, ve_);
  pairs.clear();
  for (SiteId f = first_face_; f < sites_.size(); ++f) {
    for (std::uint32_t v : sites_[f].v) pairs.push_back({v, f});
  }
  build_csr(nv, pairs, vf_offset_, vf_);
  pairs.clear();
  for (SiteId f = first_face_; f < sites_.size(); ++f) {
    const auto& v = sites_[f].v;
    for (int i = 0; i < 3; ++i) pairs.push_back({edge_id(v[i], v[(i + 1) % 3]) - first_edge_, f});
  }
  build_csr(first_face_ - first_edge_, pairs, ef_offset_, ef_);

  // Pseudonormals: faces by their orientation, edges by the plain sum of their faces' normals
  // (each face's angle at an edge is pi), vertices by the angle-weighted sum.
  pseudonormals_.assign(sites_.size(), Vec3::Zero());
  const auto& X = scene.vertices;
  for (SiteId f = first_face_; f < sites_.size(); ++f) {
    const auto& v = sites_[f].v;
    const Vec3 n = (X[v[1]] - X[v[0]]).cross(X[v[2]] - X[v[0]]).normalized();
    pseudonormals_[f] = n;
    for (int i = 0; i < 3; ++i) {
      const Vec3& p = X[v[i]];
      const double angle = angle_between(X[v[(i + 1) % 3]] - p, X[v[(i + 2) % 3]] - p);
      pseudonormals_[v[i]] += angle * n;
      pseudonormals_[edge_id(v[i], v[(i + 1) % 3])] += n;
    }
  }
  for (SiteId s = 0; s < first_face_; ++s) {
    const double len = pseudonormals_[s].norm();
    pseudonormals_[s] = len > 0.0 ? Vec3(pseudonormals_[s] / len) : Vec3::Zero();
  }
  // Bounding spheres: the centroid of the site's corners and the farthest corner from it.
  spheres_.resize(sites_.size());
  for (SiteId id = 0; id < sites_.size(); ++id) {
    const Site& st = sites_[id];
    const int n = st.kind == SiteKind::kVertex ? 1 : st.kind == SiteKind::kEdge ? 2 : 3;
    Vec3 c = Vec3::Zero();
    for (int i = 0; i < n; ++i) c += X[st.v[i]];
    c /= n;
    double r = 0.0;
    for (int i = 0; i < n; ++i) r = std::max(r, (X[st.v[i]] - c).norm());
    spheres_[id] = {c, r};
  }
  // Face slabs: how far a face's corners are off the plane through its centroid normal to its
  // pseudonormal (rounding; the face, their hull, lies within it).
  face_slab_.assign(sites_.size() - first_face_, 0.0);
  for (SiteId f = first_face_; f < sites_.size(); ++f) {
    for (std::uint32_t v : sites_[f].v) {
      face_slab_[f - first_face_] = std::max(
          face_slab_[f - first_face_], std::abs(pseudonormals_[f].dot(X[v] - spheres_[f].center)));
    }
  }
}

std::span<const SiteId> SiteSet::vertex_edges(SiteId v) const {
  return {ve_.data() + ve_offset_[v], ve_offset_[v + 1] - ve_offset_[v]};
}
std::span<const SiteId> SiteSet::vertex_faces(SiteId v) const {
  return {vf_.data() + vf_offset_[v], vf_offset_[v + 1] - vf_offset_[v]};
}
std::span<const SiteId> SiteSet::edge_faces(SiteId e) const {
  const std::uint32_t i = e - first_edge_;
  return {ef_.data() + ef_offset_[i], ef_offset_[i + 1] - ef_offset_[i]};
}

double SiteSet::squared_distance(SiteId id, const Vec3& p) const {
  const Site& s = sites_[id];
  const auto& X = *vertices_;
  switch (s.kind) {
    case SiteKind::kVertex:
      return (p - X[s.v[0]]).squaredNorm();
    case SiteKind::kEdge:
      return squared_distance_segment(p, X[s.v[0]], X[s.v[1]]);
    case SiteKind::kFace:
      return closest_on_triangle(p, X[s.v[0]], X[s.v[1]], X[s.v[2]]).sq_distance;
  }
  return 0.0;
}

Vec3 SiteSet::closest_point(SiteId id, const Vec3& p) const {
  const Site& s = sites_[id];
  const auto& X = *vertices_;
  switch (s.kind) {
    case SiteKind::kVertex:
      return X[s.v[0]];
    case SiteKind::kEdge: {
      double t = 0.0;
      squared_distance_segment(p, X[s.v[0]], X[s.v[1]], &t);
      return X[s.v[0]] + t * (X[s.v[1]] - X[s.v[0]]);
    }
    case SiteKind::kFace:
      return closest_on_triangle(p, X[s.v[0]], X[s.v[1]], X[s.v[2]]).point;
  }
  return p;
}

bool SiteSet::candidate(SiteId id, const Vec3& p, double& sq, Vec3& point) const {
  const Site& s = sites_[id];
  const auto& X = *vertices_;
  switch (s.kind) {
    case SiteKind::kVertex:
      point = X[s.v[0]];
      sq = (p - point).squaredNorm();
      return true;
    case SiteKind::kEdge:
      return open_segment_candidate(p, X[s.v[0]], X[s.v[1]], sq, point);
    case SiteKind::kFace:
      return open_triangle_candidate(p, X[s.v[0]], X[s.v[1]], X[s.v[2]], sq, point);
  }
  return false;
}

void SiteSet::offer(SiteCandidate& best, SiteId id, const Vec3& p) const {
  double sq;
  Vec3 q;
  if (!candidate(id, p, sq, q)) return;
  const SiteKind k = kind(id);
  if (best.site == kNoSite || label_less(sq, k, id, best.sq, best.kind, best.site)) {
    best = {sq, id, k, q};
  }
}

SiteCandidate SiteSet::nearest_among(std::span<const SiteId> ids, const Vec3& p,
                                     SiteId hint) const {
  SiteCandidate best;
  // A site whose bounding sphere is farther than the best so far cannot come first: skipped
  // (by a relative margin far above rounding, so the result is the same bit for bit). The hint,
  // offered first, only makes that bound tight sooner: any site's candidate is a true distance,
  // so it cannot displace the label when `ids` holds it.
  double reach = std::numeric_limits<double>::infinity();  // sqrt(best.sq), with the margin
  auto take = [&](SiteId id) {
    offer(best, id, p);
    if (best.site != kNoSite) reach = std::sqrt(best.sq) * (1.0 + 1e-9) + 1e-300;
  };
  if (hint != kNoSite) take(hint);
  for (SiteId id : ids) {
    const Sphere& b = spheres_[id];
    const Vec3 v = p - b.center;
    const double far = reach + b.radius;
    if (v.squaredNorm() > far * far) continue;
    if (id >= first_face_) {
      // A face lies in its ball and in a slab about its plane (normal n, half-width w), so
      // d^2 >= (|n.v| - w)+^2 + (|v - (n.v) n| - radius)+^2, for any unit n; slack 1e-12 of
      // the lengths covers rounding. Far tighter than the ball when p is farther from the face
      // than the face is wide: most faces the ball lets through at an offset's distance.
      const Vec3& n = pseudonormals_[id];
      const double h = n.dot(v);
      const double slack = 1e-12 * far + face_slab_[id - first_face_];
      const double across = std::max(0.0, std::abs(h) - slack);
      const double along = std::max(0.0, (v - h * n).norm() - b.radius - slack);
      if (across * across + along * along > reach * reach) continue;
    }
    take(id);
  }
  return best;
}

}  // namespace voronoi
