#include "common/voronoi_validators.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <tuple>

#include "voronoi/defects.h"

namespace vorotet_test {

using voronoi::SiteId;
using voronoi::Vec3;
using voronoi::VoronoiSurface;

namespace {

constexpr std::size_t kMaxExamples = 6;

std::string fmt(const Vec3& p) {
  std::ostringstream o;
  o << std::setprecision(17) << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return o.str();
}

void note(std::vector<std::string>& examples, const std::string& what) {
  if (examples.size() < kMaxExamples) examples.push_back(what);
}

// One directed use of an undirected edge within a sheet.
struct EdgeUse {
  SiteId a, b;
  std::uint32_t u, v;    // u < v
  std::uint32_t tri;
  bool forward;          // traversed u -> v
  bool operator<(const EdgeUse& o) const {
    return std::tie(a, b, u, v, tri) < std::tie(o.a, o.b, o.u, o.v, o.tri);
  }
  bool same_edge(const EdgeUse& o) const { return a == o.a && b == o.b && u == o.u && v == o.v; }
};

bool degenerate_indices(const VoronoiSurface::Triangle& t) {
  return t.v[0] == t.v[1] || t.v[1] == t.v[2] || t.v[2] == t.v[0];
}

std::vector<EdgeUse> edge_uses(const VoronoiSurface& s, std::size_t* degenerate) {
  std::vector<EdgeUse> uses;
  uses.reserve(3 * s.triangles.size());
  for (std::uint32_t t = 0; t < s.triangles.size(); ++t) {
    const auto& tr = s.triangles[t];
    if (degenerate_indices(tr)) {
      if (degenerate) ++*degenerate;
      continue;
    }
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t p = tr.v[i], q = tr.v[(i + 1) % 3];
      uses.push_back({tr.a, tr.b, std::min(p, q), std::max(p, q), t, p < q});
    }
  }
  std::sort(uses.begin(), uses.end());
  return uses;
}

bool indices_ok(const VoronoiSurface& s, const VoronoiSurface::Triangle& t) {
  for (auto v : t.v) {
    if (v >= s.points.size()) return false;
  }
  return true;
}

}  // namespace

int site_vertex_count(const voronoi::SiteSet& sites, SiteId id) {
  const auto k = sites.kind(id);
  return k == voronoi::SiteKind::kVertex ? 1 : k == voronoi::SiteKind::kEdge ? 2 : 3;
}

bool closures_touch(const voronoi::SiteSet& sites, SiteId a, SiteId b) {
  const auto& sa = sites.site(a);
  const auto& sb = sites.site(b);
  const int na = site_vertex_count(sites, a), nb = site_vertex_count(sites, b);
  for (int i = 0; i < na; ++i) {
    for (int j = 0; j < nb; ++j) {
      if (sa.v[i] == sb.v[j]) return true;
    }
  }
  return false;
}

double affine_distance(const voronoi::SiteSet& sites, SiteId id, const Vec3& p) {
  const auto& s = sites.site(id);
  const Vec3& a = sites.point(s.v[0]);
  switch (site_vertex_count(sites, id)) {
    case 1:
      return (p - a).norm();
    case 2: {
      const Vec3 u = (sites.point(s.v[1]) - a).normalized();
      return ((p - a) - (p - a).dot(u) * u).norm();
    }
    default: {
      const Vec3 n = (sites.point(s.v[1]) - a).cross(sites.point(s.v[2]) - a).normalized();
      return std::abs((p - a).dot(n));
    }
  }
}

double foot_gap(const DiagramOracle& o, SiteId s, const Vec3& p) {
  // For a face: the plane of the facet's face nearest to p (a facet's faces are coplanar only
  // within the facet tolerance).
  return std::abs(o.distance(s, p) - affine_distance(o.sites(), o.nearest_part(s, p), p)) / o.L();
}

// ---------------------------------------------------------------------------------------------
// Oracle

double site_diagonal(const voronoi::SiteSet& sites) {
  Eigen::AlignedBox3d b;
  for (SiteId v = 0; v < sites.num_vertices(); ++v) b.extend(sites.point(v));
  return b.isEmpty() ? 0.0 : (b.max() - b.min()).norm();
}

Eigen::AlignedBox3d grid_domain(const voronoi::SiteSet& sites,
                                const voronoi::VoronoiOptions& options) {
  // The library's own layout: where the grid lies is an input of the checks, not a result.
  const voronoi::GridLayout g = voronoi::grid_layout(sites, voronoi::grid_options(options));
  const Vec3 cubes(g.cubes[0], g.cubes[1], g.cubes[2]);
  return Eigen::AlignedBox3d(g.origin, g.origin + g.h0 * cubes);
}

DiagramOracle::DiagramOracle(const voronoi::SiteSet& sites, const Eigen::AlignedBox3d& domain,
                             double tol, bool use_bvh)
    : sites_(&sites), domain_(domain), L_(site_diagonal(sites)), tol_(tol) {
  if (!(L_ > 0)) L_ = 1.0;
  carriers_ = std::make_unique<voronoi::Carriers>(sites);
  if (use_bvh) {
    bvh_ = std::make_unique<voronoi::NearestQuery>(sites, voronoi::SignMethod::kPseudonormal);
  }
}

DiagramOracle::~DiagramOracle() = default;

SiteId DiagramOracle::nearest_part(SiteId id, const Vec3& p) const {
  SiteId best = id;
  double sq = std::numeric_limits<double>::infinity();
  for (SiteId f : carriers_->parts(id)) {
    const double d = sites_->squared_distance(f, p);
    if (d < sq) sq = d, best = f;
  }
  return best;
}

SiteId DiagramOracle::representative(SiteId id) const { return carriers_->representative(id); }

double DiagramOracle::distance(SiteId id, const Vec3& p) const {
  return std::sqrt(sites_->squared_distance(nearest_part(id, p), p));
}

double DiagramOracle::nearest_distance(const Vec3& p, double upper) const {
  if (!bvh_) return voronoi::nearest_brute_force(*sites_, p).distance;
  double best = upper;
  for (SiteId id : bvh_->sites_near(Eigen::AlignedBox3d(p, p), upper)) {
    best = std::min(best, distance(id, p));
  }
  return best;
}

std::vector<SiteId> DiagramOracle::sites_within(const Vec3& p, double r) const {
  std::vector<SiteId> out;
  if (bvh_) {
    for (SiteId id : bvh_->sites_near(Eigen::AlignedBox3d(p, p), r)) {
      if (distance(id, p) <= r) out.push_back(id);
    }
    std::sort(out.begin(), out.end());
  } else {
    for (SiteId id = 0; id < sites_->size(); ++id) {
      if (distance(id, p) <= r) out.push_back(id);
    }
  }
  return out;
}

int DiagramOracle::domain_faces(const Vec3& p) const {
  const double t = 1e-12 * L_;
  int mask = 0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(p[k] - domain_.min()[k]) <= t) mask |= 1 << (2 * k);
    if (std::abs(p[k] - domain_.max()[k]) <= t) mask |= 1 << (2 * k + 1);
  }
  return mask;
}

// ---------------------------------------------------------------------------------------------
// 1. Bisectors

BisectorReport check_bisectors(const DiagramOracle& o, const VoronoiSurface& s) {
  BisectorReport r;
  const double L = o.L();
  const std::size_t n = o.sites().size();
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& tr = s.triangles[t];
    if (tr.fallback) {
      ++r.fallback_triangles;
      continue;
    }
    ++r.triangles;
    if (!(tr.a < tr.b) || tr.b >= n || !indices_ok(s, tr)) {
      ++r.bad_pairs;
      ++r.violations;
      note(r.examples, "triangle " + std::to_string(t) + ": bad pair (" + std::to_string(tr.a) +
                           ", " + std::to_string(tr.b) + ") or corner index");
      continue;
    }
    for (auto vi : tr.v) {
      const auto& P = s.points[vi];
      ++r.points;
      const double inc = std::max(foot_gap(o, tr.a, P.position), foot_gap(o, tr.b, P.position));
      r.max_foot = std::max(r.max_foot, inc);
      r.foot_violations += inc > o.tol();
      if (!P.exact) ++r.inexact_points;
      const double da = o.distance(tr.a, P.position), db = o.distance(tr.b, P.position);
      const double m = std::min(da, db);
      const double d = o.nearest_distance(P.position, m);
      const double gap = std::abs(da - db) / L;
      const double nearer = std::max(0.0, m - d) / L;
      const double field = std::abs(P.distance - da) / L;
      r.max_gap = std::max(r.max_gap, gap);
      r.max_nearer = std::max(r.max_nearer, nearer);
      r.max_distance_field = std::max(r.max_distance_field, field);
      if (gap > o.tol() || nearer > o.tol() || field > o.tol() || inc > o.tol()) {
        ++r.violations;
        std::ostringstream msg;
        msg << "triangle " << t << " pair (" << tr.a << ", " << tr.b << ") point " << vi << " "
            << fmt(P.position) << " origin " << int(P.origin) << " exact " << P.exact
            << ": d_a " << da << " d_b " << db << " nearest " << d << " field " << P.distance
            << " (gap/L " << gap << ", nearer/L " << nearer << ", foot/L " << inc
            << ")";
        note(r.examples, msg.str());
      }
    }
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// 2. Voronoi edges and vertices

namespace {
template <std::size_t K>
void check_junction_point(const DiagramOracle& o, const std::array<SiteId, K>& sites,
                          const VoronoiSurface::Point& P, std::uint32_t index, double& max_gap,
                          JunctionReport& r, const char* what) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0, foot = 0.0;
  for (SiteId id : sites) {
    foot = std::max(foot, foot_gap(o, id, P.position));
    const double d = o.distance(id, P.position);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const double d = o.nearest_distance(P.position, lo);
  const double gap = (hi - lo) / o.L();
  const double nearer = std::max(0.0, lo - d) / o.L();
  max_gap = std::max(max_gap, gap);
  r.max_nearer = std::max(r.max_nearer, nearer);
  r.max_foot = std::max(r.max_foot, foot);
  if (gap > o.tol() || nearer > o.tol() || foot > o.tol()) {
    ++r.violations;
    std::ostringstream msg;
    msg << what << " point " << index << " " << fmt(P.position) << " sites";
    for (SiteId id : sites) msg << " " << id << ":" << o.distance(id, P.position);
    msg << " nearest " << d << " (gap/L " << gap << ", nearer/L " << nearer << ", foot/L " << foot
        << ")";
    note(r.examples, msg.str());
  }
}

template <std::size_t K>
bool ascending(const std::array<SiteId, K>& s, std::size_t n) {
  for (std::size_t i = 0; i < K; ++i) {
    if (s[i] >= n || (i > 0 && !(s[i - 1] < s[i]))) return false;
  }
  return true;
}
}  // namespace

JunctionReport check_junctions(const DiagramOracle& o, const VoronoiSurface& s) {
  JunctionReport r;
  const std::size_t n = o.sites().size();
  for (const auto& seg : s.segments) {
    if (seg.fallback) {
      ++r.fallback_segments;
      continue;
    }
    ++r.segments;
    if (!ascending(seg.sites, n) || seg.v[0] >= s.points.size() || seg.v[1] >= s.points.size()) {
      ++r.bad_sites;
      ++r.violations;
      note(r.examples, "segment with bad sites or indices");
      continue;
    }
    for (auto vi : seg.v) check_junction_point(o, seg.sites, s.points[vi], vi, r.max_segment_gap, r, "segment");
  }
  for (const auto& vx : s.vertices) {
    if (vx.fallback) {
      ++r.fallback_vertices;
      continue;
    }
    ++r.vertices;
    if (!ascending(vx.sites, n) || vx.v >= s.points.size()) {
      ++r.bad_sites;
      ++r.violations;
      note(r.examples, "vertex with bad sites or index");
      continue;
    }
    check_junction_point(o, vx.sites, s.points[vx.v], vx.v, r.max_vertex_gap, r, "vertex");
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// 3. Watertightness

WatertightReport check_watertight(const DiagramOracle& o, const VoronoiSurface& s,
                                  bool check_fallback) {
  WatertightReport r;
  r.triangles = s.triangles.size();
  for (const auto& t : s.triangles) {
    if (!indices_ok(s, t)) {
      ++r.violations;
      note(r.examples, "triangle with a corner index out of range");
      return r;
    }
  }
  const std::vector<EdgeUse> uses = edge_uses(s, &r.degenerate_triangles);
  {
    std::vector<std::array<std::uint32_t, 5>> keys;
    for (const auto& t : s.triangles) {
      std::array<std::uint32_t, 3> v = t.v;
      std::sort(v.begin(), v.end());
      keys.push_back({t.a, t.b, v[0], v[1], v[2]});
    }
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 1; i < keys.size(); ++i) r.duplicate_triangles += keys[i] == keys[i - 1];
  }
  const double tol = o.abs_tol();
  // Third sites c != a, b with |d_c - d_a| <= tol at p (d_a: the sheet's first generator).
  auto third_sites = [&](SiteId a, SiteId b, const Vec3& p) {
    const double da = o.distance(a, p);
    std::vector<SiteId> out;
    for (SiteId c : o.sites_within(p, da + tol)) {
      // The other faces, diagonals and fan centres of a generator's facet are that generator.
      const SiteId rc = o.representative(c);
      if (rc == o.representative(a) || rc == o.representative(b)) continue;
      if (std::abs(o.distance(c, p) - da) <= tol) out.push_back(c);
    }
    return out;
  };
  SiteId last_a = voronoi::kNoSite, last_b = voronoi::kNoSite;
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].same_edge(uses[i])) ++j;
    const EdgeUse& e = uses[i];
    if (e.a != last_a || e.b != last_b) {
      ++r.sheets;
      last_a = e.a;
      last_b = e.b;
    }
    ++r.edges;
    const std::size_t count = j - i;
    if (count > 2) {
      ++r.nonmanifold_edges;
      note(r.examples, "pair (" + std::to_string(e.a) + ", " + std::to_string(e.b) + ") edge " +
                           std::to_string(e.u) + "-" + std::to_string(e.v) + " used " +
                           std::to_string(count) + " times");
    }
    if (count == 1) {
      ++r.boundary_edges;
      const auto& P = s.points[e.u];
      const auto& Q = s.points[e.v];
      const bool fallback = s.triangles[e.tri].fallback || !P.exact || !Q.exact;
      if (fallback && !check_fallback) {
        ++r.unchecked_boundary_edges;
      } else {
        const auto cp = third_sites(e.a, e.b, P.position);
        const auto cq = third_sites(e.a, e.b, Q.position);
        std::vector<SiteId> common;
        std::set_intersection(cp.begin(), cp.end(), cq.begin(), cq.end(),
                              std::back_inserter(common));
        if (!common.empty()) {
          ++r.on_voronoi_edge;
        } else if (o.domain_faces(P.position) & o.domain_faces(Q.position)) {
          ++r.on_domain;
        } else if (o.nearest_distance(P.position, o.distance(e.a, P.position)) <= tol &&
                   o.nearest_distance(Q.position, o.distance(e.a, Q.position)) <= tol) {
          ++r.on_surface;
        } else {
          ++r.violations;
          std::ostringstream msg;
          msg << "pair (" << e.a << ", " << e.b << ") boundary edge " << e.u << " "
              << fmt(P.position) << " - " << e.v << " " << fmt(Q.position)
              << " (triangle " << e.tri << "): third sites at ends " << cp.size() << "/"
              << cq.size() << " none common, not on domain or surface; d_a "
              << o.distance(e.a, P.position) << ", " << o.distance(e.a, Q.position);
          note(r.examples, msg.str());
        }
      }
    }
    i = j;
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// 4. Orientation

OrientationReport check_orientation(const DiagramOracle& o, const VoronoiSurface& s,
                                    bool include_fallback) {
  OrientationReport r;
  r.include_fallback = include_fallback;
  for (const auto& t : s.triangles) {
    if (!indices_ok(s, t)) return r;
  }
  const std::vector<EdgeUse> uses = edge_uses(s, nullptr);
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].same_edge(uses[i])) ++j;
    if (j - i == 2) {
      const bool fb = s.triangles[uses[i].tri].fallback || s.triangles[uses[i + 1].tri].fallback;
      if ((include_fallback || !fb) && uses[i].forward == uses[i + 1].forward) {
        ++r.inconsistent_edges;
        if (r.inconsistent_edges <= 3) note(r.examples, "pair (" + std::to_string(uses[i].a) + ", " + std::to_string(uses[i].b) +
                             ") edge " + std::to_string(uses[i].u) + "-" +
                             std::to_string(uses[i].v) + " traversed the same way by triangles " +
                             std::to_string(uses[i].tri) + " and " +
                             std::to_string(uses[i + 1].tri));
      }
    }
    i = j;
  }
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& tr = s.triangles[t];
    if (tr.fallback && !include_fallback) continue;
    const Vec3& p0 = s.points[tr.v[0]].position;
    const Vec3& p1 = s.points[tr.v[1]].position;
    const Vec3& p2 = s.points[tr.v[2]].position;
    const Vec3 n = (p1 - p0).cross(p2 - p0);
    const double longest =
        std::max({(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()});
    if (degenerate_indices(tr) || !(n.norm() > 1e-12 * longest * longest) || !(longest > 0)) {
      ++r.degenerate;
      continue;
    }
    ++r.triangles;
    const Vec3 c = (p0 + p1 + p2) / 3.0;
    const Vec3 step = 1e-3 * longest * n.normalized();
    auto f = [&](const Vec3& x) { return o.distance(tr.a, x) - o.distance(tr.b, x); };
    const double plus = f(c + step), minus = f(c - step);
    if (!(plus > minus)) {
      ++r.wrong_normals;
      r.wrong_normals_incident += closures_touch(o.sites(), tr.a, tr.b);
      std::ostringstream msg;
      msg << "triangle " << t << " pair (" << tr.a << ", " << tr.b << ") centroid " << fmt(c)
          << ": d_a - d_b is " << plus << " along +n, " << minus << " along -n";
      note(r.examples, msg.str());
    }
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// 5. Determinism

DeterminismReport check_determinism(const voronoi::SiteSet& sites,
                                    voronoi::VoronoiOptions options) {
  DeterminismReport r;
  std::string sheets[2], edges[2];
  bool ok = true;
  for (int k = 0; k < 2; ++k) {
    options.polygonize.threads = k + 1;
    const VoronoiSurface s = voronoi::voronoi_diagram(sites, options).surface;
    ok = ok && voronoi::encode_ply(voronoi::sheets_to_ply(s, sites), sheets[k]).ok();
    ok = ok && voronoi::encode_ply(voronoi::edges_to_ply(s, sites), edges[k]).ok();
  }
  r.encode_ok = ok;
  r.sheets_equal = sheets[0] == sheets[1];
  r.edges_equal = edges[0] == edges[1];
  r.sheet_bytes_1 = sheets[0].size();
  r.sheet_bytes_2 = sheets[1].size();
  r.edge_bytes_1 = edges[0].size();
  r.edge_bytes_2 = edges[1].size();
  const auto mm = std::mismatch(sheets[0].begin(),
                                sheets[0].begin() + std::min(sheets[0].size(), sheets[1].size()),
                                sheets[1].begin());
  r.first_difference = static_cast<std::size_t>(mm.first - sheets[0].begin());
  return r;
}

// ---------------------------------------------------------------------------------------------

DiagramReport check_diagram(const DiagramOracle& o, const VoronoiSurface& s) {
  DiagramReport r;
  r.bisectors = check_bisectors(o, s);
  r.junctions = check_junctions(o, s);
  r.watertight = check_watertight(o, s);
  r.orientation = check_orientation(o, s);
  return r;
}

std::string summary(const DiagramReport& r) {
  std::ostringstream o;
  o << "bisectors: " << r.bisectors.triangles << " tris (" << r.bisectors.fallback_triangles
    << " fallback), gap/L " << r.bisectors.max_gap << ", nearer/L " << r.bisectors.max_nearer
    << ", field/L " << r.bisectors.max_distance_field << ", inexact " << r.bisectors.inexact_points
    << ", foot/L " << r.bisectors.max_foot << " (" << r.bisectors.foot_violations
    << " pts), violations " << r.bisectors.violations << "; junctions: " << r.junctions.segments
    << " segs, " << r.junctions.vertices << " verts, gaps/L " << r.junctions.max_segment_gap
    << "/" << r.junctions.max_vertex_gap << ", nearer/L " << r.junctions.max_nearer << ", foot/L " << r.junctions.max_foot
    << ", violations " << r.junctions.violations << "; watertight: " << r.watertight.sheets
    << " sheets, " << r.watertight.boundary_edges << " boundary edges (voronoi "
    << r.watertight.on_voronoi_edge << ", domain " << r.watertight.on_domain << ", surface "
    << r.watertight.on_surface << ", unchecked " << r.watertight.unchecked_boundary_edges
    << "), violations " << r.watertight.violations << ", non-manifold "
    << r.watertight.nonmanifold_edges << ", duplicates " << r.watertight.duplicate_triangles
    << ", degenerate " << r.watertight.degenerate_triangles
    << "; orientation: " << r.orientation.triangles << " tris, inconsistent edges "
    << r.orientation.inconsistent_edges << ", wrong normals " << r.orientation.wrong_normals
    << " (touching pairs " << r.orientation.wrong_normals_incident << ")"
    << ", degenerate " << r.orientation.degenerate;
  auto add = [&](const char* what, const std::vector<std::string>& ex) {
    for (const auto& e : ex) o << "\n  " << what << ": " << e;
  };
  add("bisector", r.bisectors.examples);
  add("junction", r.junctions.examples);
  add("watertight", r.watertight.examples);
  add("orientation", r.orientation.examples);
  return o.str();
}

double triangle_area(const VoronoiSurface& s, const VoronoiSurface::Triangle& t) {
  const Vec3& p0 = s.points[t.v[0]].position;
  const Vec3& p1 = s.points[t.v[1]].position;
  const Vec3& p2 = s.points[t.v[2]].position;
  return 0.5 * (p1 - p0).cross(p2 - p0).norm();
}

}  // namespace vorotet_test
