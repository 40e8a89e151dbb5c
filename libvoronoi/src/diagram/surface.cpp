// What callers read from a VoronoiSurface: PLY soups of its sheets and edges, and its Voronoi
// edges chained into polylines.
#include <map>
#include <unordered_map>

#include "voronoi/polygonize.h"

namespace voronoi {

PlySoup sheets_to_ply(const VoronoiSurface& s, const SiteSet& sites) {
  PlySoup soup;
  soup.vertices.reserve(s.points.size());
  std::vector<double> distance;
  std::vector<std::uint32_t> exact;
  for (const auto& p : s.points) {
    soup.vertices.push_back(p.position);
    distance.push_back(p.distance);
    exact.push_back(p.exact ? 1u : 0u);
  }
  soup.vertex_properties.push_back({"distance", std::move(distance)});
  soup.vertex_properties.push_back({"exact", std::move(exact)});
  std::vector<std::uint32_t> sa, sb, ka, kb, oa, ob, fb;
  for (const auto& t : s.triangles) {
    soup.add_face({t.v[0], t.v[1], t.v[2]});
    sa.push_back(t.a);
    sb.push_back(t.b);
    ka.push_back(static_cast<std::uint32_t>(sites.kind(t.a)));
    kb.push_back(static_cast<std::uint32_t>(sites.kind(t.b)));
    oa.push_back(sites.owner(t.a));
    ob.push_back(sites.owner(t.b));
    fb.push_back(t.fallback ? 1u : 0u);
  }
  soup.face_properties = {{"site_a", std::move(sa)},   {"site_b", std::move(sb)},
                          {"kind_a", std::move(ka)},   {"kind_b", std::move(kb)},
                          {"object_a", std::move(oa)}, {"object_b", std::move(ob)},
                          {"fallback", std::move(fb)}};
  soup.comments.push_back("vorotet Voronoi sheets: kind 0 vertex, 1 edge, 2 face");
  return soup;
}

PlySoup edges_to_ply(const VoronoiSurface& s, const SiteSet&) {
  // Only the points the segments and vertices use, in first-use order.
  PlySoup soup;
  std::vector<std::uint32_t> index(s.points.size(), 0xFFFFFFFFu);
  std::vector<double> distance;
  std::vector<std::uint32_t> generators;
  auto use = [&](std::uint32_t v) {
    if (index[v] == 0xFFFFFFFFu) {
      index[v] = static_cast<std::uint32_t>(soup.vertices.size());
      soup.vertices.push_back(s.points[v].position);
      distance.push_back(s.points[v].distance);
      generators.push_back(3);
    }
    return index[v];
  };
  std::vector<std::uint32_t> a, b, c, fb;
  for (const auto& seg : s.segments) {
    soup.edges.push_back({use(seg.v[0]), use(seg.v[1])});
    a.push_back(seg.sites[0]);
    b.push_back(seg.sites[1]);
    c.push_back(seg.sites[2]);
    fb.push_back(seg.fallback ? 1u : 0u);
  }
  for (const auto& v : s.vertices) generators[use(v.v)] = 4;
  soup.vertex_properties.push_back({"distance", std::move(distance)});
  soup.vertex_properties.push_back({"generators", std::move(generators)});
  soup.edge_properties = {{"site_a", std::move(a)},
                          {"site_b", std::move(b)},
                          {"site_c", std::move(c)},
                          {"fallback", std::move(fb)}};
  soup.comments.push_back("vorotet Voronoi edges (3 generators) and vertices (generators 4)");
  return soup;
}

std::vector<VoronoiPolyline> voronoi_polylines(const VoronoiSurface& s) {
  // Group segments by generator triple (in order of first appearance), then walk each group.
  std::vector<VoronoiPolyline> out;
  std::map<std::array<SiteId, 3>, std::vector<std::uint32_t>> groups;
  std::vector<std::array<SiteId, 3>> order;
  for (std::uint32_t i = 0; i < s.segments.size(); ++i) {
    auto [it, inserted] = groups.try_emplace(s.segments[i].sites);
    if (inserted) order.push_back(s.segments[i].sites);
    it->second.push_back(i);
  }
  for (const auto& triple : order) {
    const auto& segs = groups[triple];
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> at;  // point -> segments
    for (std::uint32_t k : segs) {
      at[s.segments[k].v[0]].push_back(k);
      at[s.segments[k].v[1]].push_back(k);
    }
    std::unordered_map<std::uint32_t, bool> used;
    auto walk = [&](std::uint32_t start_seg, std::uint32_t start_point) {
      VoronoiPolyline line;
      line.sites = triple;
      line.points.push_back(start_point);
      std::uint32_t seg = start_seg, p = start_point;
      while (true) {
        used[seg] = true;
        const auto& sv = s.segments[seg].v;
        p = sv[0] == p ? sv[1] : sv[0];
        line.points.push_back(p);
        std::uint32_t next = 0xFFFFFFFFu;
        const auto& cand = at[p];
        if (cand.size() == 2) {
          for (std::uint32_t k : cand) {
            if (!used[k]) next = k;
          }
        }
        if (next == 0xFFFFFFFFu) break;
        seg = next;
      }
      line.closed = line.points.size() > 2 && line.points.front() == line.points.back();
      if (line.closed) line.points.pop_back();
      out.push_back(std::move(line));
    };
    // Open chains first (from points used once or more than twice), then loops.
    for (std::uint32_t k : segs) {
      for (std::uint32_t end : s.segments[k].v) {
        if (!used[k] && at[end].size() != 2) walk(k, end);
      }
    }
    for (std::uint32_t k : segs) {
      if (!used[k]) walk(k, s.segments[k].v[0]);
    }
  }
  return out;
}

}  // namespace voronoi
