#include "common/convex_validators.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>

namespace vorotet_test {

using Eigen::Vector3d;

voronoi::Scene make_scene(const std::vector<Vector3d>& vertices,
                          const std::vector<voronoi::Tri>& triangles, const std::string& name) {
  voronoi::Scene s;
  s.files = {name};
  s.vertices = vertices;
  s.triangles = triangles;
  voronoi::Object o;
  o.name = name;
  o.file = 0;
  o.first_triangle = 0;
  o.triangle_count = static_cast<std::uint32_t>(triangles.size());
  s.objects = {o};
  s.triangle_object.assign(triangles.size(), 0);
  s.triangle_source.resize(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    s.triangle_source[t].file = 0;
    s.triangle_source[t].face = static_cast<std::int64_t>(t);
    s.triangle_source[t].line = 0;
  }
  return s;
}

static Plane plane_of(const voronoi::Scene& scene, std::uint32_t t) {
  const voronoi::Tri& tri = scene.triangles[t];
  const Vector3d& a = scene.vertices[tri[0]];
  const Vector3d& b = scene.vertices[tri[1]];
  const Vector3d& c = scene.vertices[tri[2]];
  Plane p;
  p.u = (b - a).cross(c - a).stableNormalized();
  p.b = p.u.dot((a + b + c) / 3.0);
  return p;
}

static double triangle_area(const voronoi::Scene& scene, std::uint32_t t) {
  const voronoi::Tri& tri = scene.triangles[t];
  const Vector3d& a = scene.vertices[tri[0]];
  return 0.5 * (scene.vertices[tri[1]] - a).cross(scene.vertices[tri[2]] - a).stableNorm();
}

std::vector<Plane> triangle_planes(const voronoi::Scene& scene) {
  std::vector<Plane> out;
  for (std::uint32_t t = 0; t < scene.triangles.size(); ++t) out.push_back(plane_of(scene, t));
  return out;
}

std::vector<Plane> facet_planes(const voronoi::Scene& scene,
                                const medial::ConvexMedialAxisResult& result) {
  const std::size_t nf = result.facet_normal.size();
  std::vector<double> best(nf, -1.0);
  std::vector<Plane> out(nf);
  for (std::uint32_t t = 0; t < scene.triangles.size(); ++t) {
    const std::uint32_t f = result.triangle_facet[t];
    const double area = triangle_area(scene, t);
    if (area > best[f]) {
      best[f] = area;
      out[f] = plane_of(scene, t);
    }
  }
  return out;
}

std::size_t count_distinct_planes(const voronoi::Scene& scene) {
  const double L = scene.diagonal();
  std::vector<Plane> distinct;
  for (const Plane& p : triangle_planes(scene)) {
    bool seen = false;
    for (const Plane& q : distinct) {
      if ((p.u - q.u).norm() < 1e-9 && std::abs(p.b - q.b) < 1e-9 * L) seen = true;
    }
    if (!seen) distinct.push_back(p);
  }
  return distinct.size();
}

double enclosed_volume(const voronoi::Scene& scene) {
  const Vector3d c = scene.bbox().center();
  double v = 0.0;
  for (const voronoi::Tri& t : scene.triangles) {
    v += (scene.vertices[t[0]] - c).dot((scene.vertices[t[1]] - c).cross(scene.vertices[t[2]] - c));
  }
  return v / 6.0;
}

namespace {

Vector3d newell(const medial::ConvexMedialAxisResult& r, const std::vector<std::uint32_t>& poly) {
  Vector3d n = Vector3d::Zero();
  for (std::size_t k = 0; k < poly.size(); ++k) {
    n += r.vertices[poly[k]].cross(r.vertices[poly[(k + 1) % poly.size()]]);
  }
  return n;
}

// Distance of p to the convex polygon's region (0 inside), with the polygon's unit normal.
double distance_outside_polygon(const medial::ConvexMedialAxisResult& r,
                                const std::vector<std::uint32_t>& poly, const Vector3d& p) {
  const Vector3d n = newell(r, poly).stableNormalized();
  double out = std::abs(n.dot(p - r.vertices[poly[0]]));
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vector3d& a = r.vertices[poly[k]];
    const Vector3d& b = r.vertices[poly[(k + 1) % poly.size()]];
    const Vector3d e = b - a;
    if (e.norm() == 0) continue;
    // Positive when p is on the outer side of edge a->b (the polygon is counter-clockwise
    // around n).
    const double side = e.cross(p - a).dot(n) / e.norm();
    out = std::max(out, -side);
  }
  return out;
}

}  // namespace

double shortest_seam(const medial::ConvexMedialAxisResult& r) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : r.seams) best = std::min(best, (r.vertices[s.v0] - r.vertices[s.v1]).norm());
  return best;
}

double smallest_sheet_area(const medial::ConvexMedialAxisResult& r) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : r.sheets) best = std::min(best, 0.5 * newell(r, s.corners).stableNorm());
  return best;
}

::testing::AssertionResult check_convex_medial_axis(const voronoi::Scene& scene,
                                                    const medial::ConvexMedialAxisResult& r,
                                                    std::uint64_t seed, double tol_rel, int samples,
                                                    int rays) {
  auto fail = [&](const std::string& what) {
    return ::testing::AssertionFailure() << "[seed " << seed << "] " << what;
  };
  if (!r.error.ok()) return fail("error: " + r.error.describe());
  const double L = scene.diagonal();
  const double tol = tol_rel * L;
  const std::size_t nf = r.facet_normal.size();
  const std::size_t nv = r.vertices.size();
  if (r.triangle_facet.size() != scene.triangles.size()) return fail("triangle_facet size");
  if (r.radius.size() != nv || r.vertex_facets.size() != nv) return fail("vertex array sizes");

  // Facets: every triangle lies in its facet's plane (facet planes from the scene, in double).
  const std::vector<Plane> fplane = facet_planes(scene, r);
  for (std::uint32_t t = 0; t < scene.triangles.size(); ++t) {
    const std::uint32_t f = r.triangle_facet[t];
    if (f >= nf) return fail("triangle_facet out of range");
    for (std::uint32_t v : scene.triangles[t]) {
      if (std::abs(fplane[f].depth(scene.vertices[v])) > tol) {
        std::ostringstream os;
        os << "triangle " << t << " is not in the plane of its facet " << f;
        return fail(os.str());
      }
    }
    if ((r.facet_normal[f] - fplane[f].u).norm() > 1e-10 ||
        std::abs(r.facet_offset[f] - fplane[f].b) > tol) {
      return fail("facet_normal/facet_offset differ from the facet's triangle plane");
    }
  }
  auto nearest = [&](const Vector3d& p) {
    double best = std::numeric_limits<double>::infinity();
    for (const Plane& pl : fplane) best = std::min(best, pl.depth(p));
    return best;
  };
  // All triangle planes too (independent of the merging).
  const std::vector<Plane> tplane = triangle_planes(scene);
  auto nearest_triangle_plane = [&](const Vector3d& p) {
    double best = std::numeric_limits<double>::infinity();
    for (const Plane& pl : tplane) best = std::min(best, pl.depth(p));
    return best;
  };

  // Vertices.
  std::set<std::uint32_t> junction_set(r.junctions.begin(), r.junctions.end());
  for (std::uint32_t v = 0; v < nv; ++v) {
    const Vector3d& p = r.vertices[v];
    const double rad = r.radius[v];
    const double dmin = nearest_triangle_plane(p);
    std::ostringstream where;
    where << "vertex " << v << " (" << p.transpose() << ", radius " << rad << ")";
    if (!(std::abs(rad - dmin) <= tol)) {
      return fail(where.str() + ": nearest facet at " + std::to_string(dmin));
    }
    if (!(rad >= -tol)) return fail(where.str() + ": negative radius");
    int at_distance = 0;
    for (const Plane& pl : fplane) {
      if (std::abs(pl.depth(p) - rad) <= tol) ++at_distance;
    }
    if (at_distance < 2) return fail(where.str() + ": fewer than two facets at its radius");
    const std::size_t need = rad > tol ? 4 : 3;
    if (r.vertex_facets[v].size() < need) return fail(where.str() + ": too few listed facets");
    for (std::uint32_t f : r.vertex_facets[v]) {
      if (f >= nf || std::abs(fplane[f].depth(p) - rad) > tol) {
        return fail(where.str() + ": listed facet " + std::to_string(f) + " not at its radius");
      }
    }
    const bool is_junction = r.radius[v] > 0;
    if (is_junction != (junction_set.count(v) == 1)) return fail(where.str() + ": junction flag");
  }

  // Seams.
  std::set<std::pair<std::uint32_t, std::uint32_t>> seam_set;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& s : r.seams) {
    if (s.v0 >= s.v1 || s.v1 >= nv) return fail("seam end points not ascending/in range");
    if (s.facets.size() < 3) return fail("seam with fewer than three facets");
    seam_set.insert({s.v0, s.v1});
    for (int k = 0; k <= samples; ++k) {
      const double w = static_cast<double>(k) / samples;
      const Vector3d p = (1 - w) * r.vertices[s.v0] + w * r.vertices[s.v1];
      const double d0 = fplane[s.facets[0]].depth(p);
      for (std::uint32_t f : s.facets) {
        if (std::abs(fplane[f].depth(p) - d0) > tol) return fail("seam point not equidistant");
      }
      if (nearest(p) < d0 - tol) return fail("seam point has a nearer facet");
    }
  }

  // Sheets.
  std::set<std::pair<std::uint32_t, std::uint32_t>> sheet_pairs;
  for (std::size_t si = 0; si < r.sheets.size(); ++si) {
    const auto& sh = r.sheets[si];
    std::ostringstream where;
    where << "sheet " << si << " (facets " << sh.facet_a << ", " << sh.facet_b << ")";
    if (sh.facet_a >= sh.facet_b || sh.facet_b >= nf) return fail(where.str() + ": facet ids");
    if (!sheet_pairs.insert({sh.facet_a, sh.facet_b}).second) {
      return fail(where.str() + ": duplicate");
    }
    if (sh.corners.size() < 3) return fail(where.str() + ": fewer than three corners");
    for (std::size_t k = 0; k < sh.corners.size(); ++k) {
      std::uint32_t a = sh.corners[k], b = sh.corners[(k + 1) % sh.corners.size()];
      if (a >= nv || b >= nv) return fail(where.str() + ": corner out of range");
      const auto& fa = r.vertex_facets[a];
      if (!std::binary_search(fa.begin(), fa.end(), sh.facet_a) ||
          !std::binary_search(fa.begin(), fa.end(), sh.facet_b)) {
        return fail(where.str() + ": corner not tight for both facets");
      }
      if (a > b) std::swap(a, b);
      const bool boundary = r.radius[a] == 0 && r.radius[b] == 0;
      if (!boundary && seam_set.count({a, b}) == 0) {
        return fail(where.str() + ": an edge is neither a seam nor a polytope edge");
      }
    }
    const Vector3d n = newell(r, sh.corners);
    if (n.stableNorm() > 1e-9 * L * L &&
        n.dot(r.facet_normal[sh.facet_b] - r.facet_normal[sh.facet_a]) <= 0) {
      return fail(where.str() + ": wrong orientation");
    }
    for (int k = 0; k < samples; ++k) {
      // A random convex combination of the corners.
      std::vector<double> w(sh.corners.size());
      double sum = 0;
      for (double& x : w) sum += (x = -std::log(1.0 - unit(rng)));
      Vector3d p = Vector3d::Zero();
      for (std::size_t c = 0; c < w.size(); ++c) p += (w[c] / sum) * r.vertices[sh.corners[c]];
      const double da = fplane[sh.facet_a].depth(p);
      const double db = fplane[sh.facet_b].depth(p);
      if (std::abs(da - db) > tol) {
        return fail(where.str() + ": sample not equidistant (" + std::to_string(da - db) + ")");
      }
      if (nearest_triangle_plane(p) < da - tol) return fail(where.str() + ": nearer facet");
    }
  }

  // Euler characteristic of the closed medial axis (it is contractible): with V_P corners and
  // E_P = V_P + F - 2 polytope edges, (V_P + J) - (seams + E_P) + sheets = 1.
  const long long euler = static_cast<long long>(r.junctions.size()) -
                          static_cast<long long>(r.seams.size()) +
                          static_cast<long long>(r.sheets.size());
  if (euler != static_cast<long long>(nf) - 1) {
    return fail("junctions - seams + sheets = " + std::to_string(euler) + ", expected " +
                std::to_string(nf - 1));
  }

  // Volume: the region of facet f is convex, bounded by f and its sheets; the cone from a point of
  // f over each sheet gives its volume.
  {
    std::vector<Vector3d> on_facet(nf);
    for (std::uint32_t t = 0; t < scene.triangles.size(); ++t) {
      on_facet[r.triangle_facet[t]] = scene.vertices[scene.triangles[t][0]];
    }
    double sum = 0.0;
    for (const auto& sh : r.sheets) {
      const Vector3d n = newell(r, sh.corners);
      const double area = 0.5 * n.stableNorm();
      if (area == 0) continue;
      const Vector3d u = n.stableNormalized();
      const Vector3d& c = r.vertices[sh.corners[0]];
      sum +=
          area *
          (std::abs(u.dot(on_facet[sh.facet_a] - c)) + std::abs(u.dot(on_facet[sh.facet_b] - c))) /
          3.0;
    }
    const double vol = enclosed_volume(scene);
    if (!(std::abs(sum - vol) <= 1e-9 * std::abs(vol))) {
      return fail("sheet cones hold volume " + std::to_string(sum) + ", polytope " +
                  std::to_string(vol));
    }
  }

  // Completeness along rays.
  {
    std::vector<std::uint32_t> used;
    for (const auto& t : scene.triangles) used.insert(used.end(), t.begin(), t.end());
    std::uniform_int_distribution<std::size_t> pick(0, used.size() - 1);
    const double ray_tol = 1e-9 * L;
    for (int k = 0; k < rays; ++k) {
      Vector3d x = Vector3d::Zero();
      double sum = 0;
      std::array<double, 4> w;
      for (double& wi : w) sum += (wi = -std::log(1.0 - unit(rng)));
      for (double wi : w) x += (wi / sum) * scene.vertices[used[pick(rng)]];
      std::uint32_t i = 0;
      for (std::uint32_t f = 1; f < nf; ++f) {
        if (fplane[f].depth(x) < fplane[i].depth(x)) i = f;
      }
      // Only points well inside, with a unique nearest facet: the ray is then well defined.
      bool unique = fplane[i].depth(x) > 1e-6 * L;
      for (std::uint32_t f = 0; f < nf; ++f) {
        if (f != i && fplane[f].depth(x) < fplane[i].depth(x) + 1e-6 * L) unique = false;
      }
      if (!unique) continue;
      std::vector<std::pair<double, std::uint32_t>> hits;
      for (std::uint32_t j = 0; j < nf; ++j) {
        if (j == i) continue;
        const double denom = 1.0 - fplane[j].u.dot(fplane[i].u);  // > 0 for distinct facets
        if (!(denom > 0)) continue;
        hits.push_back({(fplane[j].depth(x) - fplane[i].depth(x)) / denom, j});
      }
      std::sort(hits.begin(), hits.end());
      if (hits.empty()) continue;
      const double s = hits[0].first;
      const Vector3d y = x - s * fplane[i].u;
      // y is on the medial axis: its nearest facets are i and hits[0] (up to rounding).
      if (nearest(y) < fplane[i].depth(y) - ray_tol) {
        return fail("ray computation is inconsistent (test bug)");
      }
      bool found = false;
      std::string tried;
      for (const auto& [sj, j] : hits) {
        if (sj > s + ray_tol) break;
        const auto key = std::make_pair(std::min(i, j), std::max(i, j));
        tried += " (" + std::to_string(key.first) + "," + std::to_string(key.second) + ")";
        for (const auto& sh : r.sheets) {
          if (sh.facet_a == key.first && sh.facet_b == key.second) {
            const double off = distance_outside_polygon(r, sh.corners, y);
            tried += " at " + std::to_string(off / L) + " L";
            if (off <= ray_tol) found = true;
          }
        }
      }
      if (!found) {
        std::ostringstream os;
        os.precision(17);
        os << "ray from " << x.transpose() << " meets the medial axis at " << y.transpose()
           << " outside every sheet of" << tried;
        return fail(os.str());
      }
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace vorotet_test
