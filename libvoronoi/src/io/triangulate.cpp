// Ear clipping of input polygons in the plane of their Newell normal, with a fan fallback.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "detail/io_mesh.h"

namespace voronoi::detail {
namespace {

struct P2 {
  double x, y;
};

double orient(const P2& a, const P2& b, const P2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// c lies in the bounding box of segment ab (used once c is known to be collinear with ab).
bool in_box(const P2& a, const P2& b, const P2& c) {
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
         c.y <= std::max(a.y, b.y);
}

// Closed segments ab and cd share a point.
bool segments_meet(const P2& a, const P2& b, const P2& c, const P2& d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b);
  const double d3 = orient(a, b, c), d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  return (d1 == 0 && in_box(c, d, a)) || (d2 == 0 && in_box(c, d, b)) ||
         (d3 == 0 && in_box(a, b, c)) || (d4 == 0 && in_box(a, b, d));
}

// A grid of about k square-ish cells over the box of the k points q, for bucketing. Every
// coordinate goes through the same monotone map, so a point inside the box of some points falls
// in the cell range of that box.
struct Grid {
  explicit Grid(const std::vector<P2>& q) {
    lo = hi = q[0];
    for (const P2& p : q) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
    g = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(q.size()))));
    w = (hi.x - lo.x) / static_cast<double>(g);
    h = (hi.y - lo.y) / static_cast<double>(g);
  }
  bool usable() const { return w > 0 && h > 0 && std::isfinite(w) && std::isfinite(h); }
  std::size_t cell(double v, double origin, double size) const {
    const double c = std::floor((v - origin) / size);
    return static_cast<std::size_t>(std::clamp(c, 0.0, static_cast<double>(g - 1)));
  }
  std::size_t cx(double x) const { return cell(x, lo.x, w); }
  std::size_t cy(double y) const { return cell(y, lo.y, h); }

  P2 lo, hi;
  std::size_t g = 1;
  double w = 0, h = 0;
};

// Edges i and j (edge i joins corners i and i + 1) share a corner.
bool adjacent(std::size_t i, std::size_t j, std::size_t k) {
  return i == j || (i + 1) % k == j || (j + 1) % k == i;
}

// Simple polygon: no zero-length edge, adjacent edges do not fold back onto each other, and
// non-adjacent edges do not meet. Edges are bucketed in a grid of about k cells over the
// polygon's box (each edge in every cell its box touches), and only edges sharing a cell are
// tested: near-linear for ordinary polygons, quadratic at worst.
bool is_simple(const std::vector<P2>& q) {
  const std::size_t k = q.size();
  for (std::size_t i = 0; i < k; ++i) {
    const P2& a = q[i];
    const P2& b = q[(i + 1) % k];
    const P2& c = q[(i + 2) % k];
    if (a.x == b.x && a.y == b.y) return false;
    // b's two edges overlap when a, b, c are collinear and c goes back towards a.
    if (orient(a, b, c) == 0 && (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y) < 0) {
      return false;
    }
  }
  auto edges_meet = [&](std::size_t i, std::size_t j) {
    return !adjacent(i, j, k) && segments_meet(q[i], q[(i + 1) % k], q[j], q[(j + 1) % k]);
  };
  const Grid grid(q);
  const std::size_t g = grid.g;
  if (k <= 32 || !grid.usable()) {
    for (std::size_t i = 0; i < k; ++i) {
      for (std::size_t j = i + 2; j < k; ++j) {
        if (edges_meet(i, j)) return false;
      }
    }
    return true;
  }
  struct Range {
    std::size_t x0, x1, y0, y1;
  };
  std::vector<Range> ranges(k);
  std::vector<std::uint32_t> start(g * g + 1, 0);
  for (std::size_t i = 0; i < k; ++i) {
    const P2& a = q[i];
    const P2& b = q[(i + 1) % k];
    Range& r = ranges[i];
    r = {grid.cx(std::min(a.x, b.x)), grid.cx(std::max(a.x, b.x)), grid.cy(std::min(a.y, b.y)),
         grid.cy(std::max(a.y, b.y))};
    for (std::size_t y = r.y0; y <= r.y1; ++y) {
      for (std::size_t x = r.x0; x <= r.x1; ++x) ++start[y * g + x + 1];
    }
  }
  for (std::size_t c = 0; c < g * g; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  std::vector<std::uint32_t> bucket(start.back());
  for (std::size_t i = 0; i < k; ++i) {
    const Range& r = ranges[i];
    for (std::size_t y = r.y0; y <= r.y1; ++y) {
      for (std::size_t x = r.x0; x <= r.x1; ++x) {
        bucket[fill[y * g + x]++] = static_cast<std::uint32_t>(i);
      }
    }
  }
  for (std::size_t c = 0; c < g * g; ++c) {
    for (std::uint32_t m = start[c]; m < start[c + 1]; ++m) {
      for (std::uint32_t n = m + 1; n < start[c + 1]; ++n) {
        if (edges_meet(bucket[m], bucket[n])) return false;
      }
    }
  }
  return true;
}

// p in the closed triangle abc (abc counter-clockwise).
bool in_triangle(const P2& a, const P2& b, const P2& c, const P2& p) {
  return orient(a, b, p) >= 0 && orient(b, c, p) >= 0 && orient(c, a, p) >= 0;
}

void fan(std::span<const std::uint32_t> corners, std::vector<Tri>& out) {
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
    out.push_back({corners[0], corners[i], corners[i + 1]});
  }
}

}  // namespace

bool triangulate_polygon(std::span<const Vec3> points, std::span<const std::uint32_t> corners,
                         std::vector<Tri>& out) {
  const std::size_t k = corners.size();
  if (k < 3) return false;
  if (k == 3) {
    out.push_back({corners[0], corners[1], corners[2]});
    return true;
  }
  if (k > kMaxEarClippingCorners) {
    fan(corners, out);
    return false;
  }
  // Newell normal, relative to the first corner to limit cancellation.
  const Vec3 o = points[corners[0]];
  Vec3 n = Vec3::Zero();
  for (std::size_t i = 0; i < k; ++i) {
    const Vec3 a = points[corners[i]] - o;
    const Vec3 b = points[corners[(i + 1) % k]] - o;
    n.x() += (a.y() - b.y()) * (a.z() + b.z());
    n.y() += (a.z() - b.z()) * (a.x() + b.x());
    n.z() += (a.x() - b.x()) * (a.y() + b.y());
  }
  const double len = n.norm();
  if (!(len > 0) || !std::isfinite(len)) {
    fan(corners, out);
    return false;
  }
  n /= len;
  // Right-handed basis (u, v, n): the polygon is counter-clockwise in (u, v).
  const Vec3 axis = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = axis.cross(n).normalized();
  const Vec3 v = n.cross(u);
  std::vector<P2> q(k);
  for (std::size_t i = 0; i < k; ++i) {
    const Vec3 d = points[corners[i]] - o;
    q[i] = {d.dot(u), d.dot(v)};
  }
  // Fast path, O(k): a polygon that turns strictly left at every corner and winds once is convex
  // and simple, and ear clipping below would give exactly the fan from corner 0.
  {
    bool left = true;
    double turning = 0;
    for (std::size_t i = 0; i < k && left; ++i) {
      const P2& a = q[(i + k - 1) % k];
      const P2& b = q[i];
      const P2& c = q[(i + 1) % k];
      const double o = orient(a, b, c);
      left = o > 0;
      turning += std::atan2(o, (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y));
    }
    if (left && std::abs(turning - 2 * std::numbers::pi) < 1e-6) {
      fan(corners, out);
      return true;
    }
  }
  if (!is_simple(q)) {
    fan(corners, out);
    return false;
  }

  // Ear clipping over a circular doubly linked list. The search for an ear starts at corner 1
  // and stays on the next corner after each cut, so a convex polygon gives the fan from 0.
  std::vector<std::uint32_t> prev(k), next(k);
  for (std::size_t i = 0; i < k; ++i) {
    prev[i] = static_cast<std::uint32_t>((i + k - 1) % k);
    next[i] = static_cast<std::uint32_t>((i + 1) % k);
  }
  std::vector<char> reflex(k), removed(k, 0);
  auto convex = [&](std::uint32_t i) { return orient(q[prev[i]], q[i], q[next[i]]) > 0; };
  for (std::uint32_t i = 0; i < k; ++i) reflex[i] = !convex(i);
  // Only reflex corners can lie inside an ear; bucket them by grid cell (CSR). Corners that
  // stop being reflex, or are cut, stay in their bucket and are skipped.
  const Grid grid(q);
  const bool bucketed = grid.usable();
  const std::size_t g = bucketed ? grid.g : 1;
  std::vector<std::uint32_t> start(g * g + 1, 0), bucket;
  auto cell_of = [&](std::uint32_t i) {
    return bucketed ? grid.cy(q[i].y) * g + grid.cx(q[i].x) : 0;
  };
  for (std::uint32_t i = 0; i < k; ++i) {
    if (reflex[i]) ++start[cell_of(i) + 1];
  }
  for (std::size_t c = 0; c < g * g; ++c) start[c + 1] += start[c];
  bucket.resize(start.back());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t i = 0; i < k; ++i) {
      if (reflex[i]) bucket[fill[cell_of(i)]++] = i;
    }
  }
  const std::size_t first = out.size();
  // Work budget (point-in-triangle tests): ear clipping is cubic at worst; beyond this, fan.
  const std::uint64_t budget = 64ull * k * k + 4096;
  std::uint64_t work = 0;
  std::size_t remaining = k;
  std::uint32_t cur = 1;
  std::size_t misses = 0;  // consecutive corners that were not ears
  while (remaining > 3) {
    bool ear = !reflex[cur];
    if (ear) {
      const std::uint32_t a = prev[cur], c = next[cur];
      const P2 &pa = q[a], &pb = q[cur], &pc = q[c];
      std::size_t x0 = 0, x1 = 0, y0 = 0, y1 = 0;
      if (bucketed) {
        x0 = grid.cx(std::min({pa.x, pb.x, pc.x}));
        x1 = grid.cx(std::max({pa.x, pb.x, pc.x}));
        y0 = grid.cy(std::min({pa.y, pb.y, pc.y}));
        y1 = grid.cy(std::max({pa.y, pb.y, pc.y}));
      }
      for (std::size_t y = y0; ear && y <= y1; ++y) {
        for (std::size_t x = x0; ear && x <= x1; ++x) {
          const std::size_t cell = y * g + x;
          ++work;
          for (std::uint32_t m = start[cell]; m < start[cell + 1]; ++m) {
            const std::uint32_t r = bucket[m];
            ++work;
            if (removed[r] || !reflex[r] || r == a || r == cur || r == c) continue;
            if (in_triangle(pa, pb, pc, q[r])) {
              ear = false;
              break;
            }
          }
        }
      }
    }
    if (ear) {
      const std::uint32_t a = prev[cur], c = next[cur];
      out.push_back({corners[a], corners[cur], corners[c]});
      removed[cur] = 1;
      next[a] = c;
      prev[c] = a;
      --remaining;
      // Cutting an ear can only make its neighbours convex.
      if (reflex[a] && convex(a)) reflex[a] = 0;
      if (reflex[c] && convex(c)) reflex[c] = 0;
      cur = c;
      misses = 0;
    } else {
      cur = next[cur];
      if (++misses > remaining || work > budget) {
        out.resize(first);
        fan(corners, out);
        return false;
      }
    }
  }
  out.push_back({corners[prev[cur]], corners[cur], corners[next[cur]]});
  return true;
}

}  // namespace voronoi::detail
