// Flat facets and carriers (DESIGN.md, "Flat facets"), and the pair filters built on them.
#include <algorithm>
#include <cmath>

#include "voronoi/polygonize.h"
#include "voronoi/detail/union_find.h"
#include "voronoi/winding_number.h"

namespace voronoi {

std::string_view to_string(VoronoiFilter f) {
  switch (f) {
    case VoronoiFilter::kAll: return "all";
    case VoronoiFilter::kFaces: return "faces";
    case VoronoiFilter::kNonIncident: return "non-incident";
    case VoronoiFilter::kMedial: return "medial";
    case VoronoiFilter::kObjects: return "objects";
  }
  return "?";
}

std::optional<VoronoiFilter> parse_voronoi_filter(std::string_view name) {
  for (VoronoiFilter f : {VoronoiFilter::kAll, VoronoiFilter::kFaces, VoronoiFilter::kNonIncident,
                          VoronoiFilter::kMedial, VoronoiFilter::kObjects}) {
    if (to_string(f) == name) return f;
  }
  return std::nullopt;
}

namespace {

Vec3 face_normal(const SiteSet& sites, SiteId f) {
  const Site& s = sites.site(f);
  const Vec3& a = sites.point(s.v[0]);
  return (sites.point(s.v[1]) - a).cross(sites.point(s.v[2]) - a).normalized();
}

// Position of vertex `v` in face f's vertex order, or -1.
int corner_of(const Site& f, std::uint32_t v) {
  for (int i = 0; i < 3; ++i) {
    if (f.v[i] == v) return i;
  }
  return -1;
}

}  // namespace

Carriers::Carriers(const SiteSet& sites, double angle_tolerance) : sites_(&sites) {
  const std::uint32_t nf = sites.num_faces();
  const SiteId f0 = sites.first_face();
  UnionFind facets_of(nf);
  std::vector<Vec3> normal(nf);
  for (std::uint32_t i = 0; i < nf; ++i) normal[i] = face_normal(sites, f0 + i);

  // Join faces across manifold edges when coplanar and consistently oriented.
  for (SiteId e = sites.first_edge(); e < sites.first_face(); ++e) {
    const auto faces = sites.edge_faces(e);
    if (faces.size() != 2) continue;
    const Site& es = sites.site(e);
    const Site& fa = sites.site(faces[0]);
    const Site& fb = sites.site(faces[1]);
    // Consistent orientation: the edge runs in opposite directions in the two faces.
    const int a0 = corner_of(fa, es.v[0]), a1 = corner_of(fa, es.v[1]);
    const int b0 = corner_of(fb, es.v[0]), b1 = corner_of(fb, es.v[1]);
    if (a0 < 0 || a1 < 0 || b0 < 0 || b1 < 0) continue;
    const bool forward_a = (a0 + 1) % 3 == a1;
    const bool forward_b = (b0 + 1) % 3 == b1;
    if (forward_a == forward_b) continue;
    const Vec3& na = normal[faces[0] - f0];
    const Vec3& nb = normal[faces[1] - f0];
    if (!(na.dot(nb) > 0.0) || na.cross(nb).norm() > angle_tolerance) continue;
    const double len = (sites.point(es.v[1]) - sites.point(es.v[0])).norm();
    const std::uint32_t far_a = fa.v[3 - a0 - a1], far_b = fb.v[3 - b0 - b1];
    const Vec3& p = sites.point(es.v[0]);
    if (std::abs(nb.dot(sites.point(far_a) - p)) > angle_tolerance * len) continue;
    if (std::abs(na.dot(sites.point(far_b) - p)) > angle_tolerance * len) continue;
    facets_of.unite(faces[0] - f0, faces[1] - f0);
  }
  // Facet ids in order of their lowest face.
  face_facet_.assign(nf, 0);
  std::vector<std::uint32_t> id_of_root(nf, 0xFFFFFFFFu);
  std::uint32_t facets = 0;
  for (std::uint32_t i = 0; i < nf; ++i) {
    const std::uint32_t r = facets_of.find(i);
    if (id_of_root[r] == 0xFFFFFFFFu) id_of_root[r] = facets++;
    face_facet_[i] = id_of_root[r];
  }
  facet_first_.assign(facets + 1, 0);
  for (std::uint32_t i = 0; i < nf; ++i) ++facet_first_[face_facet_[i] + 1];
  for (std::uint32_t k = 0; k < facets; ++k) facet_first_[k + 1] += facet_first_[k];
  facet_faces_.resize(nf);
  std::vector<std::uint32_t> fill(facet_first_.begin(), facet_first_.end() - 1);
  for (std::uint32_t i = 0; i < nf; ++i) facet_faces_[fill[face_facet_[i]]++] = f0 + i;

  // Carriers: faces -> their facet; an edge between two faces of one facet -> that facet; a
  // vertex all of whose edges are inside one facet -> that facet; everything else -> itself.
  carrier_.resize(sites.size());
  for (SiteId id = 0; id < sites.size(); ++id) carrier_[id] = id;
  for (std::uint32_t i = 0; i < nf; ++i) carrier_[f0 + i] = face_facet_[i] | kFacetBit;
  for (SiteId e = sites.first_edge(); e < sites.first_face(); ++e) {
    const auto faces = sites.edge_faces(e);
    if (faces.size() == 2 && face_facet_[faces[0] - f0] == face_facet_[faces[1] - f0]) {
      carrier_[e] = face_facet_[faces[0] - f0] | kFacetBit;
    }
  }
  for (SiteId v = 0; v < sites.num_vertices(); ++v) {
    const auto edges = sites.vertex_edges(v);
    if (edges.empty()) continue;
    const std::uint32_t c = carrier_[edges[0]];
    if (!(c & kFacetBit)) continue;
    bool all = true;
    for (SiteId e : edges) all = all && carrier_[e] == c;
    if (all) carrier_[v] = c;
  }
  build_chains(angle_tolerance);
}

void Carriers::build_chains(double angle_tolerance) {
  const SiteSet& sites = *sites_;
  if (sites.size() >= kChainBit) return;  // site ids would collide with chain codes
  const SiteId e0 = sites.first_edge();
  const std::uint32_t ne = sites.num_edges();
  auto direction = [&](SiteId e, SiteId from) {
    const Site& s = sites.site(e);
    const std::uint32_t to = s.v[0] == from ? s.v[1] : s.v[0];
    return Vec3((sites.point(to) - sites.point(from)).normalized());
  };
  // A chain's inner vertex: off every facet interior, exactly two edges off facet interiors,
  // opposite within the angle tolerance. Every face at it then lies in a facet (a face has two
  // edges at the vertex, and no face holds both chain edges), so its region is the wedge of the
  // crease's normal cone in the plane through it across the chain: no volume.
  UnionFind chains_of(ne);
  std::vector<char> inner(sites.num_vertices(), 0);
  for (SiteId v = 0; v < sites.num_vertices(); ++v) {
    if (carrier_[v] != v) continue;
    SiteId pair[2];
    int n = 0;
    for (SiteId e : sites.vertex_edges(v)) {
      if (in_facet(e)) continue;
      if (n == 2) {
        n = 3;
        break;
      }
      pair[n++] = e;
    }
    if (n != 2) continue;
    const Vec3 a = direction(pair[0], v), b = direction(pair[1], v);
    if (!(a.dot(b) < 0.0) || a.cross(b).norm() > angle_tolerance) continue;
    inner[v] = 1;
    chains_of.unite(pair[0] - e0, pair[1] - e0);
  }
  // Chains in order of their lowest edge; edges in order along the chain from one end.
  std::vector<std::uint32_t> id_of_root(ne, 0xFFFFFFFFu), size(ne, 0);
  for (std::uint32_t i = 0; i < ne; ++i) ++size[chains_of.find(i)];
  std::uint32_t chains = 0;
  for (std::uint32_t i = 0; i < ne; ++i) {
    const std::uint32_t r = chains_of.find(i);
    if (size[r] < 2 || id_of_root[r] != 0xFFFFFFFFu) continue;
    id_of_root[r] = chains++;
    chain_rep_.push_back(e0 + i);
    // Walk to one end through inner vertices, then collect the edges from there. (Directions
    // are opposite at every inner vertex, so a walk cannot come back; the guard is for input
    // that bends by the tolerance millions of times.)
    auto other_edge = [&](SiteId at, SiteId e) {
      for (SiteId f : sites.vertex_edges(at)) {
        if (f != e && !in_facet(f)) return f;
      }
      return kNoSite;
    };
    auto far_end = [&](SiteId e, SiteId at) {
      const Site& s = sites.site(e);
      return s.v[0] == at ? s.v[1] : s.v[0];
    };
    SiteId e = e0 + i, from = sites.site(e).v[0];
    for (std::uint32_t guard = 0; inner[from] && guard < ne; ++guard) {
      e = other_edge(from, e);
      from = far_end(e, from);
    }
    // `e` is an end edge, `from` its outer vertex.
    for (std::uint32_t guard = 0; guard < ne; ++guard) {
      chain_edges_.push_back(e);
      carrier_[e] = (chains - 1) | kChainBit;
      const SiteId to = far_end(e, from);
      if (!inner[to]) break;
      carrier_[to] = (chains - 1) | kChainBit;
      e = other_edge(to, e);
      from = to;
    }
    chain_first_.push_back(static_cast<std::uint32_t>(chain_edges_.size()));
  }
}

bool Carriers::flat(SiteId id) const {
  switch (sites_->kind(id)) {
    case SiteKind::kFace:
      return false;
    case SiteKind::kEdge:
      return in_facet(id);
    case SiteKind::kVertex:
      return in_facet(id) || in_chain(id);
  }
  return false;
}

std::uint32_t Carriers::facet_of_face(SiteId face) const {
  return face_facet_[face - sites_->first_face()];
}

bool Carriers::site_in_facet_closure(SiteId site, std::uint32_t facet) const {
  switch (sites_->kind(site)) {
    case SiteKind::kFace: return facet_of_face(site) == facet;
    case SiteKind::kEdge:
      for (SiteId f : sites_->edge_faces(site)) {
        if (facet_of_face(f) == facet) return true;
      }
      return false;
    case SiteKind::kVertex:
      for (SiteId f : sites_->vertex_faces(site)) {
        if (facet_of_face(f) == facet) return true;
      }
      return false;
  }
  return false;
}

namespace {
// The face sites whose closure holds `id` (ascending): itself, its faces, or its vertex's faces.
std::span<const SiteId> closure_faces(const SiteSet& sites, const SiteId& id) {
  switch (sites.kind(id)) {
    case SiteKind::kFace: return {&id, 1};
    case SiteKind::kEdge: return sites.edge_faces(id);
    case SiteKind::kVertex: return sites.vertex_faces(id);
  }
  return {};
}
}  // namespace

bool Carriers::incident(SiteId a, SiteId b) const {
  if (carrier_[a] == carrier_[b]) return true;
  // A chain is incident to what one of its edges is incident to (its closure is theirs).
  if (in_chain(b) && !in_chain(a)) std::swap(a, b);
  if (in_chain(a)) {
    for (SiteId e : chain_edges(carrier_[a] & ~kKindBits)) {
      if (in_chain(b)) {
        for (SiteId f : chain_edges(carrier_[b] & ~kKindBits)) {
          if (incident_unchained(e, f)) return true;
        }
      } else if (incident_unchained(e, b)) {
        return true;
      }
    }
    return false;
  }
  return incident_unchained(a, b);
}

bool Carriers::incident_unchained(SiteId a, SiteId b) const {
  const std::uint32_t ca = carrier_[a], cb = carrier_[b];
  if (ca == cb) return true;
  // Two sites in the closure of one triangle: either one bounds the other, or their regions
  // never share a sheet of positive area (docs/polygonize.md, "Pairs of one triangle").
  {
    const auto fa = closure_faces(*sites_, a);
    const auto fb = closure_faces(*sites_, b);
    auto i = fa.begin(), j = fb.begin();
    while (i != fa.end() && j != fb.end()) {
      if (*i == *j) return true;
      if (*i < *j) {
        ++i;
      } else {
        ++j;
      }
    }
  }
  const bool fa = in_facet(a), fb = in_facet(b);
  if (fa && fb) return false;  // two different facets: neither closure holds the other (2D)
  if (fa) return site_in_facet_closure(b, ca & ~kKindBits);
  if (fb) return site_in_facet_closure(a, cb & ~kKindBits);
  // Two plain sites (edges and vertices off every facet interior): one bounds the other.
  const Site& sa = sites_->site(a);
  const Site& sb = sites_->site(b);
  if (sa.kind == SiteKind::kVertex && sb.kind == SiteKind::kEdge) {
    return sb.v[0] == a || sb.v[1] == a;
  }
  if (sb.kind == SiteKind::kVertex && sa.kind == SiteKind::kEdge) {
    return sa.v[0] == b || sa.v[1] == b;
  }
  return false;
}

PairFilter::PairFilter(const SiteSet& sites, VoronoiFilter filter, const WindingNumber* inside,
                       double facet_angle_tolerance)
    : sites_(&sites), kind_(filter), inside_(inside), carriers_(sites, facet_angle_tolerance) {}

bool PairFilter::keep(SiteId a, SiteId b) const {
  if (a == b) return false;
  switch (kind_) {
    case VoronoiFilter::kAll: return true;
    case VoronoiFilter::kFaces:
      return sites_->kind(a) == SiteKind::kFace && sites_->kind(b) == SiteKind::kFace;
    case VoronoiFilter::kNonIncident:
    case VoronoiFilter::kMedial:
      return !flat(a) && !flat(b) && !carriers_.incident(a, b);
    case VoronoiFilter::kObjects: return sites_->owner(a) != sites_->owner(b);
  }
  return false;
}

bool PairFilter::keeps_any(std::span<const SiteId> labels) const {
  const std::size_t n = labels.size();
  if (n < 2) return false;
  switch (kind_) {
    case VoronoiFilter::kAll: return true;
    case VoronoiFilter::kFaces: {
      int faces = 0;
      for (SiteId s : labels) faces += sites_->kind(s) == SiteKind::kFace;
      return faces >= 2;
    }
    case VoronoiFilter::kObjects:
      for (SiteId s : labels) {
        if (sites_->owner(s) != sites_->owner(labels[0])) return true;
      }
      return false;
    case VoronoiFilter::kNonIncident:
    case VoronoiFilter::kMedial:
      for (std::size_t i = 0; i < n; ++i) {
        if (flat(labels[i])) continue;
        for (std::size_t j = i + 1; j < n; ++j) {
          if (!flat(labels[j]) && !carriers_.incident(labels[i], labels[j])) return true;
        }
      }
      return false;
  }
  return false;
}

bool PairFilter::cell_may_hold(const CellView& cell) const {
  if (kind_ != VoronoiFilter::kMedial || inside_ == nullptr) return true;
  // A corner farther from the scene than the cell's diameter sees the whole cell inside its
  // empty ball: the cell is on that corner's side of the surface.
  double diameter = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      diameter = std::max(diameter, (cell.corners[i]->position - cell.corners[j]->position).norm());
    }
  }
  for (int i = 0; i < 4; ++i) {
    if (std::sqrt(cell.corners[i]->sq_distance) > 1.000001 * diameter) {
      return inside_->inside(cell.corners[i]->position);
    }
  }
  return true;
}

bool PairFilter::inside(const Vec3& p) const {
  if (kind_ != VoronoiFilter::kMedial || inside_ == nullptr) return true;
  return inside_->inside(p);
}

}  // namespace voronoi
