// The piecewise-linear model of one leaf's Voronoi diagram: pieces of T cut by domain planes,
// lower envelopes of affine carrier distances in each.
#include "diagram/cell_model.h"

#include <algorithm>
#include <cmath>

namespace voronoi::diagram {

namespace {

// Pieces per leaf before the model gives up (the cell then counts as not canonical).
constexpr int kMaxPieces = 96;

}  // namespace

CellModel::CellModel(const PairFilter& filter, const std::array<Vec3, 4>& corners,
                     std::span<const SiteId> labels)
    : filter_(filter), origin_(corners[0]) {
  double h = 0.0;
  for (int i = 0; i < 4; ++i) p_[i] = corners[i] - origin_;
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) h = std::max(h, (p_[i] - p_[j]).norm());
  }
  eps_ = 1e-10 * h;
  delta_ = 1e-7 * h;
  Eigen::Matrix3d E;
  for (int k = 0; k < 3; ++k) E.col(k) = p_[k + 1];
  gradient_of_ = E.inverse().transpose();
  const Carriers& carriers = filter.carriers();
  sites_.reserve(labels.size() + 4);
  for (SiteId s : labels) {
    if (carriers.flat(s)) continue;  // no volume
    add_site(s);
  }
  std::vector<int> all(sites_.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  split(ConvexPolytope::tetrahedron(p_[0], p_[1], p_[2], p_[3]), std::move(all));
  if (!complete_) {
    winners_.clear();
    sheets_.clear();
    return;
  }
  std::sort(winners_.begin(), winners_.end());
  winners_.erase(std::unique(winners_.begin(), winners_.end()), winners_.end());
  std::sort(sheets_.begin(), sheets_.end());
  sheets_.erase(std::unique(sheets_.begin(), sheets_.end()), sheets_.end());
}

void CellModel::add_site(SiteId s) {
  const SiteSet& sites = filter_.sites();
  const Site& site = sites.site(s);
  const Vec3 a = sites.point(site.v[0]) - origin_;
  ModelSite m;
  m.site = s;
  const Vec3 centre = 0.25 * (p_[0] + p_[1] + p_[2] + p_[3]);
  auto interpolate = [&](auto&& distance) {
    const double f0 = distance(p_[0]);
    const Vec3 df(distance(p_[1]) - f0, distance(p_[2]) - f0, distance(p_[3]) - f0);
    m.value = {gradient_of_ * df, f0};
  };
  // Tangent plane at the centre of the distance to the point `foot` of the carrier nearest the
  // centre (g . (x - foot), g the unit direction from it): below the convex carrier distance.
  auto tangent = [&](const Vec3& foot) {
    const Vec3 r = centre - foot;
    const double n = r.norm();
    const Vec3 g = n > 0.0 ? Vec3(r / n) : Vec3::Zero();
    m.lower = {g, -g.dot(foot)};
  };
  switch (site.kind) {
    case SiteKind::kVertex:
      interpolate([&](const Vec3& x) { return (x - a).norm(); });
      tangent(a);
      sites_.push_back(m);
      return;
    case SiteKind::kEdge: {
      const Vec3 b = sites.point(site.v[1]) - origin_;
      const Vec3 u = (b - a).normalized();
      interpolate([&](const Vec3& x) {
        const Vec3 w = x - a;
        return (w - w.dot(u) * u).norm();
      });
      tangent(a + (centre - a).dot(u) * u);
      m.domain[0] = {u, -u.dot(a)};
      m.domain[1] = {-u, u.dot(b)};
      m.domain_size = 2;
      sites_.push_back(m);
      return;
    }
    case SiteKind::kFace: {
      const Vec3 b = sites.point(site.v[1]) - origin_;
      const Vec3 c = sites.point(site.v[2]) - origin_;
      const Vec3 n = (b - a).cross(c - a).normalized();
      const std::array<Vec3, 3> v{a, b, c};
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = v[k];
        const Vec3& q = v[(k + 1) % 3];
        const Vec3& r = v[(k + 2) % 3];
        Vec3 side = n.cross(q - p).normalized();
        if (side.dot(r - p) < 0.0) side = -side;
        m.domain[k] = {side, -side.dot(p)};
      }
      m.domain_size = 3;
      const Halfspace plane{n, -n.dot(a)};
      bool above = false, below = false;
      for (const Vec3& x : p_) {
        const double s = plane.at(x);
        above = above || s > eps_;
        below = below || s < -eps_;
      }
      const Halfspace flipped{-plane.n, -plane.c};
      if (!below) {
        m.value = m.lower = plane;
        sites_.push_back(m);
      } else if (!above) {
        m.value = m.lower = flipped;
        sites_.push_back(m);
      } else {  // the plane crosses T: one model per side, each its side's halfspace
        m.domain_size = 4;
        m.value = m.lower = m.domain[3] = plane;
        sites_.push_back(m);
        m.value = m.lower = m.domain[3] = flipped;
        sites_.push_back(m);
      }
      return;
    }
  }
}

Halfspace CellModel::difference(int r, int m, double shift) const {
  // l_r - l_m - shift >= 0: where r is farther than m by at least `shift`.
  return {sites_[r].value.n - sites_[m].value.n, sites_[r].value.c - sites_[m].value.c - shift};
}

Halfspace CellModel::reach(int r, int m, double shift) const {
  return {sites_[r].value.n - sites_[m].lower.n, sites_[r].value.c - sites_[m].lower.c - shift};
}

void CellModel::split(const ConvexPolytope& piece, std::vector<int> candidates) {
  if (!complete_ || piece.empty()) return;
  // Each candidate's domain against the piece: wholly inside, wholly outside, or cut.
  std::vector<int> active;
  std::vector<std::pair<int, int>> cut;  // (candidate, its first domain plane that crosses)
  for (int m : candidates) {
    const ModelSite& s = sites_[m];
    bool outside = false;
    int straddles = -1;
    for (int k = 0; k < s.domain_size && !outside; ++k) {
      double lo, hi;
      piece.range(s.domain[k], lo, hi);
      if (hi <= eps_) outside = true;
      if (lo < -eps_ && straddles < 0) straddles = k;
    }
    if (outside) continue;
    if (straddles < 0) {
      active.push_back(m);
    } else {
      cut.emplace_back(m, straddles);
    }
  }
  // A candidate whose lower bound is above some wholly active site's upper bound everywhere
  // in the piece (or ties it, with a lower index) owns nothing of it.
  auto dominated = [&](int m) {
    for (int r : active) {
      if (r == m) continue;
      double lo, hi;
      piece.range(reach(r, m, 0.0), lo, hi);  // upper_r - lower_m
      if (hi < -delta_ || (hi <= eps_ && r < m)) return true;
    }
    return false;
  };
  std::vector<int> live_active;
  std::vector<std::pair<int, int>> live_cut;
  for (int m : active) {
    if (!dominated(m)) live_active.push_back(m);
  }
  for (const auto& mk : cut) {
    if (!dominated(mk.first)) live_cut.push_back(mk);
  }
  if (live_cut.empty()) {
    leaf(piece, live_active);
    return;
  }
  if (++pieces_ > kMaxPieces) {
    complete_ = false;
    return;
  }
  // Split by the first cut site's first domain plane that crosses the piece.
  const auto [cut_site, cut_plane] = live_cut.front();
  const Halfspace& h = sites_[cut_site].domain[cut_plane];
  std::vector<int> inner(live_active);
  for (const auto& mk : live_cut) inner.push_back(mk.first);
  std::vector<int> outer;
  for (int m : inner) {
    if (m != cut_site) outer.push_back(m);
  }
  ConvexPolytope in = piece, out = piece;
  in.clip(h, eps_);
  out.clip({-h.n, -h.c}, eps_);
  split(in, std::move(inner));
  split(out, std::move(outer));
}

void CellModel::leaf(const ConvexPolytope& piece, const std::vector<int>& active) {
  // Every site here is active on the whole piece: it may own the part where its lower bound is
  // below every other's upper bound.
  std::vector<int> won;
  for (int m : active) {
    ConvexPolytope region = piece;
    for (int r : active) {
      if (r != m) region.clip(reach(r, m, delta_), eps_);
      if (region.empty()) break;
    }
    if (!region.empty()) {
      won.push_back(m);
      winners_.push_back(sites_[m].site);
    }
  }
  for (std::size_t x = 0; x < won.size(); ++x) {
    for (std::size_t y = x + 1; y < won.size(); ++y) {
      const int a = won[x], b = won[y];
      const SiteId sa = sites_[a].site, sb = sites_[b].site;
      if (sa == sb || !filter_.keep(sa, sb)) continue;
      Polygon3 face = piece.section(difference(a, b, 0.0), eps_);
      for (int r : active) {
        if (face.empty()) break;
        if (r != a && r != b) face = clip_polygon(face, difference(r, a, delta_), eps_);
      }
      if (!face.empty()) sheets_.emplace_back(std::min(sa, sb), std::max(sa, sb));
    }
  }
}

}  // namespace voronoi::diagram
