// CAD-like parts generated in code (tests/shapes/shapes.h): an L-shaped bracket with cylindrical
// through-holes in both legs, and a flange (plate with a hub and a central bore) with a bolt
// circle, and the check that a part is a valid solid.
#include "shapes/shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "voronoi/defects.h"
#include "voronoi/sites.h"

namespace vorotet_shapes {

namespace {

/// Collects triangles over vertices welded by exact coordinates (every generator computes a
/// shared point with the same expression, so equal points are bitwise equal).
class MeshBuilder {
 public:
  std::uint32_t vertex(const Vec3& p) {
    const std::array<double, 3> key{p.x(), p.y(), p.z()};
    const auto [it, inserted] = index_.try_emplace(key, static_cast<std::uint32_t>(v_.size()));
    if (inserted) v_.push_back(p);
    return it->second;
  }
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) { t_.push_back({a, b, c}); }
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    triangle(vertex(a), vertex(b), vertex(c));
  }
  /// Quad a b c d (counter-clockwise seen from outside) as two triangles.
  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    triangle(a, b, c);
    triangle(a, c, d);
  }
  Scene scene(const std::string& name) const { return make_scene(v_, t_, name); }

 private:
  std::map<std::array<double, 3>, std::uint32_t> index_;
  std::vector<Vec3> v_;
  std::vector<Tri> t_;
};

/// A planar face given by its boundary loop (counter-clockwise seen from outside): fan from
/// the centroid of the loop (the loop must be star-shaped from it).
void fan(MeshBuilder& m, const std::vector<Vec3>& loop) {
  if (loop.size() == 4) {
    m.quad(loop[0], loop[1], loop[2], loop[3]);
    return;
  }
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : loop) c += p;
  c /= double(loop.size());
  for (std::size_t i = 0; i < loop.size(); ++i) m.triangle(c, loop[i], loop[(i + 1) % loop.size()]);
}

/// Point of the hole circle (centre `c`, radius `r`, in the plane of the face) on the ray from
/// c through the boundary point p. Depends only on p's coordinates, so both ends of a hole get
/// the same in-plane coordinates.
Vec3 on_circle(const Vec3& c, double r, const Vec3& p, int axis) {
  Vec3 d = p - c;
  d[axis] = 0.0;
  Vec3 q = c + (r / d.norm()) * d;
  q[axis] = p[axis];
  return q;
}

/// A planar face with a round hole: the ring between the boundary loop (counter-clockwise seen
/// from outside, star-shaped from the centre) and the hole circle, one quad per loop segment.
/// Because every circle point lies on the ray from the centre through its loop point, both
/// triangles of every quad are positively oriented. `axis` is the face normal's axis.
void ring(MeshBuilder& m, const std::vector<Vec3>& loop, const Vec3& centre, double r, int axis) {
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = loop[i];
    const Vec3& b = loop[(i + 1) % n];
    m.quad(a, b, on_circle(centre, r, b, axis), on_circle(centre, r, a, axis));
  }
}

/// The wall of a round through-hole between the faces at loop_top (outward normal +axis, loop
/// counter-clockwise seen from +axis) and the face at coordinate `bottom` along axis.
void hole_wall(MeshBuilder& m, const std::vector<Vec3>& loop_top, const Vec3& centre_top, double r,
               int axis, double bottom) {
  const std::size_t n = loop_top.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 a1 = on_circle(centre_top, r, loop_top[i], axis);
    const Vec3 b1 = on_circle(centre_top, r, loop_top[(i + 1) % n], axis);
    Vec3 a0 = a1, b0 = b1;
    a0[axis] = bottom;
    b0[axis] = bottom;
    // The top ring runs b1 -> a1 along the hole; the wall runs a1 -> b1 there and faces the axis.
    m.quad(a0, a1, b1, b0);
  }
}

/// A solid made of boxes of a tensor-product lattice (coordinates per axis, each interval cut
/// into a number of segments so neighbouring faces share their boundary points), with round
/// through-holes along a lattice axis through single cells. Its boundary is the set of cell faces
/// between an occupied and an empty cell.
struct LatticeSolid {
  std::array<std::vector<double>, 3> coord;  ///< lattice coordinates per axis, increasing
  std::array<std::vector<int>, 3> segments;  ///< segments per interval (>= 1; >= 2 for holes)
  std::vector<std::array<int, 3>> cells;     ///< occupied cells (i, j, k)
  struct Hole {
    std::array<int, 3> cell;
    int axis;
    double radius;  ///< < half the cell's smaller side across the axis
  };
  std::vector<Hole> holes;

  bool occupied(int i, int j, int k) const {
    for (const auto& c : cells) {
      if (c[0] == i && c[1] == j && c[2] == k) return true;
    }
    return false;
  }
  double at(int axis, int interval, int j) const {
    const int n = segments[axis][interval];
    const double a = coord[axis][interval], b = coord[axis][interval + 1];
    if (j <= 0) return a;
    if (j >= n) return b;
    return a + (b - a) * double(j) / double(n);
  }
  const Hole* hole(const std::array<int, 3>& cell, int axis) const {
    for (const Hole& h : holes) {
      if (h.cell == cell && h.axis == axis) return &h;
    }
    return nullptr;
  }

  Scene build(const std::string& name) const {
    MeshBuilder m;
    for (const auto& cell : cells) {
      for (int a = 0; a < 3; ++a) {
        for (int side = 0; side < 2; ++side) {
          std::array<int, 3> nb = cell;
          nb[a] += side ? 1 : -1;
          if (occupied(nb[0], nb[1], nb[2])) continue;
          // Local frame (u, v) with u x v = outward normal.
          int u = (a + 1) % 3, v = (a + 2) % 3;
          if (!side) std::swap(u, v);
          const double w = coord[a][cell[a] + side];
          std::vector<Vec3> loop;
          auto push = [&](int ju, int jv) {
            Vec3 p;
            p[a] = w;
            p[u] = at(u, cell[u], ju);
            p[v] = at(v, cell[v], jv);
            loop.push_back(p);
          };
          const int mu = segments[u][cell[u]], mv = segments[v][cell[v]];
          for (int j = 0; j < mu; ++j) push(j, 0);
          for (int j = 0; j < mv; ++j) push(mu, j);
          for (int j = mu; j > 0; --j) push(j, mv);
          for (int j = mv; j > 0; --j) push(0, j);
          Vec3 centre;
          for (int d = 0; d < 3; ++d) {
            centre[d] = 0.5 * (coord[d][cell[d]] + coord[d][cell[d] + 1]);
          }
          centre[a] = w;
          if (const Hole* h = hole(cell, a)) {
            ring(m, loop, centre, h->radius, a);
            if (side) hole_wall(m, loop, centre, h->radius, a, coord[a][cell[a]]);
          } else {
            fan(m, loop);
          }
        }
      }
    }
    return m.scene(name);
  }
};

}  // namespace

Scene bracket(int segments_per_quarter) {
  LatticeSolid s;
  const int q = segments_per_quarter;
  s.coord = {std::vector<double>{0, 6, 26, 46, 66}, std::vector<double>{0, 20, 40},
             std::vector<double>{0, 6, 26, 46}};
  s.segments = {std::vector<int>{1, q, q, q}, std::vector<int>{q, q}, std::vector<int>{1, q, q}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 2; ++j) s.cells.push_back({i, j, 0});
  }
  for (int k = 1; k < 3; ++k) {
    for (int j = 0; j < 2; ++j) s.cells.push_back({0, j, k});
  }
  for (int j = 0; j < 2; ++j) {
    s.holes.push_back({{2, j, 0}, 2, 5.0});
    s.holes.push_back({{3, j, 0}, 2, 5.0});
    s.holes.push_back({{0, j, 2}, 0, 5.0});
  }
  return s.build("bracket");
}

Scene flange(int bolts, int segments) {
  MeshBuilder m;
  const double r_bore = 10, r_hub = 20, r_bolt_circle = 35, r_out = 50, r_hole = 5;
  const double z_plate = 8, z_hub = 23;
  const int n = bolts * segments;  // angular samples around
  auto polar = [&](double rho, int g, double z) {
    const double th = 2.0 * std::numbers::pi * double(g % n) / double(n);
    return Vec3(rho * std::cos(th), rho * std::sin(th), z);
  };
  auto radial = [&](int i) {  // i-th of `segments` radial steps from the hub to the rim
    if (i <= 0) return r_hub;
    if (i >= segments) return r_out;
    return r_hub + (r_out - r_hub) * double(i) / double(segments);
  };
  for (int g = 0; g < n; ++g) {
    // Bottom annulus bore..hub (normal -z), hub top annulus (normal +z).
    m.quad(polar(r_bore, g, 0), polar(r_bore, g + 1, 0), polar(r_hub, g + 1, 0),
           polar(r_hub, g, 0));
    m.quad(polar(r_bore, g, z_hub), polar(r_hub, g, z_hub), polar(r_hub, g + 1, z_hub),
           polar(r_bore, g + 1, z_hub));
    // Rim, hub wall (outward), bore (facing the axis).
    m.quad(polar(r_out, g, 0), polar(r_out, g + 1, 0), polar(r_out, g + 1, z_plate),
           polar(r_out, g, z_plate));
    m.quad(polar(r_hub, g, z_plate), polar(r_hub, g + 1, z_plate), polar(r_hub, g + 1, z_hub),
           polar(r_hub, g, z_hub));
    m.quad(polar(r_bore, g, 0), polar(r_bore, g, z_hub), polar(r_bore, g + 1, z_hub),
           polar(r_bore, g + 1, 0));
  }
  // One annular sector per bolt between hub and rim, on the top and bottom of the plate.
  for (int b = 0; b < bolts; ++b) {
    const int g0 = b * segments, g1 = g0 + segments;
    for (int top = 0; top < 2; ++top) {
      const double z = top ? z_plate : 0.0;
      std::vector<Vec3> loop;  // counter-clockwise seen from +z
      for (int i = 0; i < segments; ++i) loop.push_back(polar(radial(i), g0, z));
      for (int g = g0; g < g1; ++g) loop.push_back(polar(r_out, g, z));
      for (int i = segments; i > 0; --i) loop.push_back(polar(radial(i), g1, z));
      for (int g = g1; g > g0; --g) loop.push_back(polar(r_hub, g, z));
      const double th = 2.0 * std::numbers::pi * (double(b) + 0.5) / double(bolts);
      const Vec3 centre(r_bolt_circle * std::cos(th), r_bolt_circle * std::sin(th), z);
      if (!top) std::reverse(loop.begin(), loop.end());  // counter-clockwise seen from -z
      ring(m, loop, centre, r_hole, 2);
      if (top) hole_wall(m, loop, centre, r_hole, 2, 0.0);
    }
  }
  return m.scene("flange");
}

std::string check_solid(const Scene& scene) {
  const voronoi::SiteSet sites(scene);
  const voronoi::DefectReport r = voronoi::analyze_defects(scene, sites);
  std::string bad;
  auto add = [&](const std::string& s) { bad += (bad.empty() ? "" : ", ") + s; };
  if (!r.scene.closed()) add(std::to_string(r.scene.boundary_edges) + " boundary edges");
  if (!r.scene.manifold()) add("not manifold");
  if (!r.scene.consistently_oriented()) {
    add(std::to_string(r.scene.inconsistent_edges) + " inconsistent edges");
  }
  if (r.scene.components != 1) add(std::to_string(r.scene.components) + " components");
  if (r.degenerate_faces || r.duplicate_faces) add("degenerate or duplicate faces");
  if (r.self_intersecting_pairs) {
    add(std::to_string(r.self_intersecting_pairs) + " self-intersecting pairs");
  }
  double volume6 = 0.0;
  for (const auto& t : scene.triangles) {
    volume6 += scene.vertices[t[0]].dot(scene.vertices[t[1]].cross(scene.vertices[t[2]]));
  }
  if (!(volume6 > 0.0)) add("not outward oriented (volume " + std::to_string(volume6 / 6) + ")");
  return bad;
}

}  // namespace vorotet_shapes
