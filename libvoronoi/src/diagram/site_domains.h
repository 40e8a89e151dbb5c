// Polyhedral domains of sites (internal to libvoronoi's diagram/; DESIGN.md "Polygonization",
// the in-cell complex: "keep each site's domain exact"). A point x is in the region of a site
// only if no point of the site's closed star is nearer than the site's own closest point, which
// cuts space by planes through the site:
//  - a vertex w: (x - w).t <= 0 for the direction t of every edge leaving w (moving along the
//    edge would get nearer): its normal cone;
//  - an edge from p to q: its slab, 0 <= (x - p).u <= |q - p|, and (x - p).m_F <= 0 for every
//    face F on it, m_F the direction in F's plane from the edge into F;
//  - a face: its prism (the inward normals of its edges in its plane).
// These are the open site's own domain (a face of a facet: its face's prism, not the facet's).
#pragma once

#include <array>

#include "diagram/convex_polytope.h"
#include "voronoi/sites.h"

namespace voronoi::diagram {

inline constexpr int kMaxDomainPlanes = 16;

/// The halfspaces (unit normals, n.x + c >= 0) whose intersection holds the region of `site`,
/// written to `out`; returns how many. A vertex with more than kMaxDomainPlanes edges keeps the
/// first ones (a superset is still sound).
int site_domain(const SiteSet& sites, SiteId site, std::array<Halfspace, kMaxDomainPlanes>& out);

}  // namespace voronoi::diagram
