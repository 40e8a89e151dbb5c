#include "voronoi/labeler.h"

#include <algorithm>
#include <cmath>

namespace voronoi {

Labeler::Labeler(const SiteSet& sites) : sites_(&sites) {
  double max_abs = 0.0;
  Eigen::AlignedBox3d box;
  for (SiteId v = 0; v < sites.num_vertices(); ++v) {
    max_abs = std::max(max_abs, sites.point(v).cwiseAbs().maxCoeff());
    box.extend(sites.point(v));
  }
  const double L = sites.num_vertices() ? (box.max() - box.min()).norm() : 0.0;
  eps_ = 1e-12 * (max_abs + L);

  const std::size_t n = sites.size();
  dir_offset_.assign(n + 1, 0);
  edge_length_.assign(sites.num_edges(), 0.0);
  for (SiteId id = 0; id < n; ++id) {
    const Site& s = sites.site(id);
    switch (s.kind) {
      case SiteKind::kVertex:
        for (SiteId e : sites.vertex_edges(id)) {
          const auto& ev = sites.site(e).v;
          const std::uint32_t w = ev[0] == id ? ev[1] : ev[0];
          dirs_.push_back((sites.point(w) - sites.point(id)).normalized());
        }
        break;
      case SiteKind::kEdge: {
        const Vec3 a = sites.point(s.v[0]), b = sites.point(s.v[1]);
        const Vec3 d = b - a;
        edge_length_[id - sites.first_edge()] = d.norm();
        const Vec3 u = d.normalized();
        dirs_.push_back(u);
        for (SiteId f : sites.edge_faces(id)) {
          // The face's third corner, projected off the edge line: the inner perpendicular.
          const auto& fv = sites.site(f).v;
          std::uint32_t c = fv[0];
          for (std::uint32_t w : fv) {
            if (w != s.v[0] && w != s.v[1]) c = w;
          }
          const Vec3 ac = sites.point(c) - a;
          dirs_.push_back((ac - ac.dot(u) * u).normalized());
        }
        break;
      }
      case SiteKind::kFace: {
        const Vec3 p[3] = {sites.point(s.v[0]), sites.point(s.v[1]), sites.point(s.v[2])};
        const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
        for (int k = 0; k < 3; ++k) {
          // Inward in-plane normal of edge (p_k, p_k+1): n x (p_k+1 - p_k) points inside.
          dirs_.push_back(n.cross(p[(k + 1) % 3] - p[k]).normalized());
        }
        break;
      }
    }
    dir_offset_[id + 1] = static_cast<std::uint32_t>(dirs_.size());
  }
}

std::vector<SiteId> Labeler::all_sites() const {
  std::vector<SiteId> all(sites_->size());
  for (SiteId i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

namespace {

// Closest point of the closure of a site to p.
Vec3 closure_point(const SiteSet& sites, SiteId id, const Vec3& p) {
  const Site& s = sites.site(id);
  switch (s.kind) {
    case SiteKind::kVertex: return sites.point(s.v[0]);
    case SiteKind::kEdge: {
      const Vec3 a = sites.point(s.v[0]), b = sites.point(s.v[1]);
      double t;
      squared_distance_segment(p, a, b, &t);
      return t == 0.0 ? a : (t == 1.0 ? b : Vec3(a + t * (b - a)));
    }
    case SiteKind::kFace:
      return closest_on_triangle(p, sites.point(s.v[0]), sites.point(s.v[1]), sites.point(s.v[2]))
          .point;
  }
  return p;
}

// True when every corner x has (x - origin) . u > threshold.
bool all_above(std::span<const Vec3> corners, const Vec3& origin, const Vec3& u, double threshold) {
  for (const Vec3& x : corners) {
    if (!((x - origin).dot(u) > threshold)) return false;
  }
  return true;
}
bool all_below(std::span<const Vec3> corners, const Vec3& origin, const Vec3& u, double threshold) {
  for (const Vec3& x : corners) {
    if (!((x - origin).dot(u) < threshold)) return false;
  }
  return true;
}

}  // namespace

void Labeler::filter(std::span<const Vec3> corners, std::span<const SiteId> parent,
                     std::vector<SiteId>& out, LabelerCounters* counters,
                     double* min_distance) const {
  out.clear();
  double least = std::numeric_limits<double>::infinity();
  if (parent.empty()) return;
  const SiteSet& S = *sites_;
  const std::size_t nc = corners.size();
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : corners) c += x;
  c /= static_cast<double>(nc);
  LabelerCounters local;

  // Region filters first: they need no distances. Survivors get their closest point to the
  // centre, which gives both the dominating site S* (nearest at the centre) and each site's
  // affine lower bound l_T(x) = d_T(c) + g_T . (x - c).
  thread_local std::vector<SiteId> pass;
  thread_local std::vector<Vec3> closest;
  thread_local std::vector<double> dcentre;
  pass.clear();
  closest.clear();
  dcentre.clear();
  for (SiteId id : parent) {
    ++local.tested;
    const Site& s = S.site(id);
    const Vec3* d = dirs_.data() + dir_offset_[id];
    const std::uint32_t nd = dir_offset_[id + 1] - dir_offset_[id];
    bool drop = false;
    switch (s.kind) {
      case SiteKind::kVertex: {
        // Vertex cone: moving from v along an incident edge gets closer.
        const Vec3& v = S.point(s.v[0]);
        for (std::uint32_t k = 0; k < nd && !drop; ++k) drop = all_above(corners, v, d[k], eps_);
        break;
      }
      case SiteKind::kEdge: {
        // Open slab, then edge cone per adjacent face.
        const Vec3& a = S.point(s.v[0]);
        const double len = edge_length_[id - S.first_edge()];
        drop = all_below(corners, a, d[0], -eps_) || all_above(corners, a, d[0], len + eps_);
        for (std::uint32_t k = 1; k < nd && !drop; ++k) drop = all_above(corners, a, d[k], eps_);
        break;
      }
      case SiteKind::kFace: {
        // Open prism: outside the plane through an edge, perpendicular to the face.
        for (int k = 0; k < 3 && !drop; ++k) {
          drop = all_below(corners, S.point(s.v[k]), d[k], -eps_);
        }
        break;
      }
    }
    if (drop) {
      ++local.dropped_region;
      continue;
    }
    pass.push_back(id);
    const Vec3 q = closure_point(S, id, c);
    closest.push_back(q);
    dcentre.push_back((c - q).norm());
  }

  if (!pass.empty()) {
    // S*: the site nearest to the centre (ties: lowest id, pass is in parent order).
    std::size_t star = 0;
    for (std::size_t i = 1; i < pass.size(); ++i) {
      if (dcentre[i] < dcentre[star]) star = i;
    }
    double dstar[8];
    double U = 0.0;
    const SiteId sid = pass[star];
    for (std::size_t i = 0; i < nc && i < 8; ++i) {
      dstar[i] = std::sqrt(S.squared_distance(sid, corners[i]));
      U = std::max(U, dstar[i]);
    }
    for (std::size_t i = 0; i < pass.size(); ++i) {
      const double dc = dcentre[i];
      if (!(dc > 0.0)) {
        out.push_back(pass[i]);
        least = 0.0;
        continue;
      }
      const Vec3 g = (c - closest[i]) / dc;
      double lb = std::numeric_limits<double>::infinity();
      bool dominated = nc <= 8;
      for (std::size_t k = 0; k < nc; ++k) {
        const double l = dc + g.dot(corners[k] - c);
        lb = std::min(lb, l);
        if (k < 8 && !(dstar[k] < l - eps_)) dominated = false;
      }
      if (i == star) {
        out.push_back(pass[i]);  // nearest at the centre: never dropped
        least = std::min(least, lb);
      } else if (lb > U + eps_) {
        ++local.dropped_bound;
      } else if (dominated) {
        ++local.dropped_dominated;
      } else {
        out.push_back(pass[i]);
        least = std::min(least, lb);
      }
    }
  }
  if (counters) counters->add(local);
  if (min_distance) *min_distance = std::max(0.0, least - eps_);
}

}  // namespace voronoi
