// Polyhedral domains of sites.
#include "diagram/site_domains.h"

namespace voronoi::diagram {

namespace {

// (x - p).dir >= 0 as a halfspace.
Halfspace facing(const Vec3& dir, const Vec3& p) { return {dir, -dir.dot(p)}; }

}  // namespace

int site_domain(const SiteSet& sites, SiteId site, std::array<Halfspace, kMaxDomainPlanes>& out) {
  const Site& s = sites.site(site);
  int n = 0;
  switch (s.kind) {
    case SiteKind::kVertex: {
      const Vec3& w = sites.point(s.v[0]);
      for (SiteId e : sites.vertex_edges(site)) {
        if (n == kMaxDomainPlanes) break;
        const Site& es = sites.site(e);
        const Vec3 t = sites.point(es.v[0] == s.v[0] ? es.v[1] : es.v[0]) - w;
        if (t.norm() > 0) out[n++] = facing(-t.normalized(), w);
      }
      return n;
    }
    case SiteKind::kEdge: {
      const Vec3& p = sites.point(s.v[0]);
      const Vec3& q = sites.point(s.v[1]);
      const Vec3 u = (q - p).normalized();
      out[n++] = facing(u, p);
      out[n++] = facing(-u, q);
      for (SiteId f : sites.edge_faces(site)) {
        if (n == kMaxDomainPlanes) break;
        const Site& t = sites.site(f);
        std::uint32_t third = t.v[0];
        for (auto v : t.v) {
          if (v != s.v[0] && v != s.v[1]) third = v;
        }
        Vec3 m = sites.point(third) - p;
        m -= m.dot(u) * u;
        if (m.norm() > 0) out[n++] = facing(-m.normalized(), p);
      }
      return n;
    }
    case SiteKind::kFace: {
      for (int k = 0; k < 3; ++k) {
        const Vec3& a = sites.point(s.v[k]);
        const Vec3& b = sites.point(s.v[(k + 1) % 3]);
        const Vec3& c = sites.point(s.v[(k + 2) % 3]);
        const Vec3 u = (b - a).normalized();
        Vec3 m = c - a;
        m -= m.dot(u) * u;
        if (m.norm() > 0) out[n++] = facing(m.normalized(), a);
      }
      return n;
    }
  }
  return 0;
}

}  // namespace voronoi::diagram
