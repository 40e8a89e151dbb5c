// Patches: a leaf's sheets from the traces on its faces (diagram/leaf_patch.h).
#include "diagram/leaf_patch.h"

#include <algorithm>
#include <map>
#include <tuple>
#include <utility>

namespace voronoi::diagram {
namespace {

bool on_face(const PointKey& k, const std::array<CornerKey, 3>& face) {
  if (k.dim > 2) return false;
  for (int i = 0; i <= k.dim; ++i) {
    if (std::find(face.begin(), face.end(), k.k[i]) == face.end()) return false;
  }
  return true;
}

using Sites = std::vector<SiteId>;  // ascending, distinct

}  // namespace

void face_traces(std::span<const CellPoint> points, std::span<const LocalTriangle> triangles,
                 const std::array<CornerKey, 3>& face, std::vector<TraceEdge>& out) {
  // Per pair, the edges of its triangles with how many triangles have each.
  std::map<std::tuple<SiteId, SiteId, std::uint32_t, std::uint32_t>, int> edges;
  for (const LocalTriangle& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      std::uint32_t u = t.v[k], w = t.v[(k + 1) % 3];
      if (u > w) std::swap(u, w);
      ++edges[{t.a, t.b, u, w}];
    }
  }
  for (const auto& [e, n] : edges) {
    const auto& [a, b, u, w] = e;
    if (n != 1 || !on_face(points[u].key, face) || !on_face(points[w].key, face)) continue;
    out.push_back({points[u], points[w], std::min(a, b), std::max(a, b)});
  }
}

bool build_patch(const Solver& solver, const PairFilter& filter,
                 const std::array<const Corner*, 4>& corners, const std::array<SiteId, 4>& labels,
                 std::span<const TraceEdge> traces, LeafPatch& out) {
  out = LeafPatch{};
  std::array<CornerKey, 4> keys;
  for (int i = 0; i < 4; ++i) keys[i] = corners[i]->key;
  std::array<CornerKey, 4> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  Vec3 centre_of_t = Vec3::Zero();
  for (const Corner* c : corners) centre_of_t += 0.25 * c->position;
  PointIndex index;
  auto add = [&](const CellPoint& p) { return add_by_key(out.points, index, p); };
  // The patch's own points (estimates inside T, named by T and a serial number) and the sites
  // they stand between.
  std::map<std::uint32_t, Sites> own_sites;
  auto own = [&](const Vec3& x, Sites sites) {
    CellPoint p;
    p.key.dim = 3;
    p.key.k = sorted;
    p.key.g[0] = kNoSite - 1 - static_cast<SiteId>(own_sites.size());
    p.position = x;
    p.distance = solver.dist(sites.front(), x);
    p.origin = PointOrigin::kCell;
    p.exact = p.valid = false;
    p.present = true;
    const auto i = static_cast<std::uint32_t>(out.points.size());
    out.points.push_back(p);
    own_sites.emplace(i, std::move(sites));
    return i;
  };
  // The generators a point stands between: a patch point's, else those its key names (its own,
  // else its element's corner labels).
  auto generators = [&](std::uint32_t u) {
    if (const auto it = own_sites.find(u); it != own_sites.end()) return it->second;
    const PointKey& k = out.points[u].key;
    Sites s;
    if (k.g[0] != kNoSite) {
      for (SiteId g : k.g) {
        if (g != kNoSite) s.push_back(g);
      }
    } else {
      for (int i = 0; i <= k.dim; ++i) {
        const auto at = std::find(keys.begin(), keys.end(), k.k[i]);
        if (at != keys.end()) s.push_back(labels[at - keys.begin()]);
      }
    }
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
    return s;
  };
  using Pair = std::pair<SiteId, SiteId>;
  using Adjacency = std::map<std::uint32_t, std::vector<std::uint32_t>>;
  // Each pair's trace graph (an edge lying on a tet edge comes from two faces: once).
  std::map<Pair, std::vector<std::pair<std::uint32_t, std::uint32_t>>> edges;
  for (const TraceEdge& e : traces) {
    std::uint32_t u = add(e.p), w = add(e.q);
    if (u == w) continue;
    if (u > w) std::swap(u, w);
    edges[{e.a, e.b}].emplace_back(u, w);
  }
  std::map<Pair, Adjacency> graph;
  for (auto& [pair, es] : edges) {
    std::sort(es.begin(), es.end());
    es.erase(std::unique(es.begin(), es.end()), es.end());
    Adjacency& adj = graph[pair];
    for (const auto& [u, w] : es) {
      adj[u].push_back(w);
      adj[w].push_back(u);
    }
  }
  // Ends on a tet edge that are not on a Voronoi edge (two generators): the two faces there came
  // from leaves that put the sheets' points on that edge apart (around the edge, leaves on one
  // side use their complexes, on the other their corner labels; the switch is at patches). Two
  // of one pair are joined; else they all meet at one point on the edge, where the Voronoi edge
  // between their sites leaves it.
  std::map<std::pair<CornerKey, CornerKey>, std::vector<std::pair<Pair, std::uint32_t>>> loose;
  for (const auto& [pair, adj] : graph) {
    for (const auto& [u, n] : adj) {
      const PointKey& k = out.points[u].key;
      if (n.size() != 1 || k.dim != 1 || generators(u).size() != 2) continue;
      loose[{std::min(k.k[0], k.k[1]), std::max(k.k[0], k.k[1])}].emplace_back(pair, u);
    }
  }
  for (const auto& [e, us] : loose) {
    if (us.size() < 2) continue;
    if (us.size() == 2 && us[0].first == us[1].first) {
      Adjacency& adj = graph[us[0].first];
      adj[us[0].second].push_back(us[1].second);
      adj[us[1].second].push_back(us[0].second);
      continue;
    }
    Vec3 x = Vec3::Zero();
    Sites sites;
    for (const auto& [pair, u] : us) {
      x += out.points[u].position;
      sites.push_back(pair.first);
      sites.push_back(pair.second);
    }
    std::sort(sites.begin(), sites.end());
    sites.erase(std::unique(sites.begin(), sites.end()), sites.end());
    const std::uint32_t m = own(x / static_cast<double>(us.size()), sites);
    for (const auto& [pair, u] : us) {
      Adjacency& adj = graph[pair];
      adj[u].push_back(m);
      adj[m].push_back(u);
    }
  }
  // The ends: points of degree one in their pair's traces. Two ends of one triple are the two
  // ends of its Voronoi edge; the others meet at one Voronoi vertex.
  std::map<std::uint32_t, Sites> ends;
  for (const auto& [pair, adj] : graph) {
    for (const auto& [u, n] : adj) {
      if (n.size() > 2) return false;  // the pair's traces branch
      if (n.size() == 1) ends.emplace(u, generators(u));
    }
  }
  std::map<Sites, std::vector<std::uint32_t>> by_triple;
  for (const auto& [e, s] : ends) by_triple[s].push_back(e);
  std::map<std::uint32_t, std::uint32_t> partner;  // an end and the other end of its edge
  std::vector<std::uint32_t> hub;                  // ends that meet at the Voronoi vertex
  for (const auto& [s, es] : by_triple) {
    if (s.size() == 3 && es.size() == 2) {
      partner[es[0]] = es[1];
      partner[es[1]] = es[0];
      out.segments.push_back({es[0], es[1], {s[0], s[1], s[2]}});
    } else {
      hub.insert(hub.end(), es.begin(), es.end());
    }
  }
  if (hub.size() == 1) return false;
  std::uint32_t vertex = 0;
  if (!hub.empty()) {
    Vec3 x = Vec3::Zero();
    Sites all;
    for (std::uint32_t e : hub) {
      x += out.points[e].position;
      all.insert(all.end(), ends[e].begin(), ends[e].end());
    }
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    vertex = own(x / static_cast<double>(hub.size()), all);
    for (std::uint32_t e : hub) {
      const Sites& s = ends[e];
      if (s.size() == 3) out.segments.push_back({e, vertex, {s[0], s[1], s[2]}});
    }
    bool kept = false;
    for (std::size_t i = 0; i < all.size() && all.size() == 4; ++i) {
      for (std::size_t j = i + 1; j < 4; ++j) kept = kept || filter.keep(all[i], all[j]);
    }
    if (kept) out.vertices.push_back({vertex, {all[0], all[1], all[2], all[3]}});
  }
  std::erase_if(out.segments, [&](const LeafPatch::Segment& s) {
    return !filter.keep(s.sites[0], s.sites[1]) && !filter.keep(s.sites[0], s.sites[2]) &&
           !filter.keep(s.sites[1], s.sites[2]);
  });
  // Each pair's boundary: its traces, closed at each end along its Voronoi edge (to the other
  // end, which must be the pair's too) or to the vertex; every point then on two edges. Each
  // loop is fanned from its centroid, oriented from site a to site b.
  for (auto& [pair, adj] : graph) {
    std::vector<std::uint32_t> pair_ends;
    for (const auto& [u, n] : adj) {
      if (n.size() == 1) pair_ends.push_back(u);
    }
    for (std::uint32_t u : pair_ends) {
      if (const auto p = partner.find(u); p != partner.end()) {
        const auto w = adj.find(p->second);
        if (w == adj.end() || w->second.size() > 2) return false;
        if (u < p->second) {
          adj[u].push_back(p->second);
          adj[p->second].push_back(u);
        }
      } else {
        adj[u].push_back(vertex);
        adj[vertex].push_back(u);
      }
    }
    std::map<std::uint32_t, bool> used;
    for (const auto& [start, n0] : adj) {
      if (used[start]) continue;
      std::vector<std::uint32_t> loop{start};
      used[start] = true;
      for (std::uint32_t cur = start;;) {
        const auto& n = adj[cur];
        if (n.size() != 2) return false;
        const std::uint32_t next = used[n[0]] ? n[1] : n[0];
        if (used[next]) break;
        used[next] = true;
        loop.push_back(next);
        cur = next;
      }
      if (loop.size() == 2) {
        // A trace edge closed by the Voronoi edge between its own ends: the sheet bulges into
        // T between them, to a point halfway to T's centre.
        const Vec3 mid = 0.5 * (out.points[loop[0]].position + out.points[loop[1]].position);
        loop.push_back(own(0.5 * (mid + centre_of_t), {pair.first, pair.second}));
      }
      const auto [a, b] = pair;
      Vec3 centre = Vec3::Zero();
      for (std::uint32_t w : loop) centre += out.points[w].position;
      centre /= static_cast<double>(loop.size());
      Vec3 area = Vec3::Zero();
      for (std::size_t k = 0; k < loop.size(); ++k) {
        area += (out.points[loop[k]].position - centre)
                    .cross(out.points[loop[(k + 1) % loop.size()]].position - centre);
      }
      Vec3 ga, gb;
      solver.phi(a, centre, &ga);
      solver.phi(b, centre, &gb);
      if (area.dot(ga - gb) < 0.0) std::reverse(loop.begin(), loop.end());
      if (loop.size() == 3) {
        out.triangles.push_back({{loop[0], loop[1], loop[2]}, a, b});
        continue;
      }
      const std::uint32_t m = own(centre, {a, b});
      for (std::size_t k = 0; k < loop.size(); ++k) {
        out.triangles.push_back({{m, loop[k], loop[(k + 1) % loop.size()]}, a, b});
      }
    }
  }
  return true;
}

}  // namespace voronoi::diagram
