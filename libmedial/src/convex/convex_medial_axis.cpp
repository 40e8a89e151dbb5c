// The exact medial axis of a convex polytope (docs/convex-medial-axis.md): the polytope
// (convex/polytope.h) and its exact facet planes (convex/planes.h) lifted to a 4D dual hull.
// This is the only translation unit that includes CGAL's dD headers (~20 s of compile time).
#include "medial/convex_medial_axis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include <boost/iterator/transform_iterator.hpp>

#include <CGAL/Epeck_d.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Spatial_sort_traits_adapter_d.h>
#include <CGAL/Triangulation.h>
#include <CGAL/determinant.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include "convex/planes.h"
#include "convex/polytope.h"
#include "voronoi/detail/no_throw.h"
#include "voronoi/detail/union_find.h"

namespace medial {

namespace {

using convex::build_planes;
using convex::build_polytope;
using convex::FacetPlanes;
using convex::Hyperplane;
using convex::intersect4;
using convex::kNone;
using convex::passes_through;
using convex::Polytope;
using convex::Q;
using convex::scene_error;
using convex::Z;
using voronoi::Error;
using voronoi::Scene;
using voronoi::Status;
using voronoi::UnionFind;
using voronoi::Vec3;

// ---------------------------------------------------------------------------------------------
// The dual hull: CGAL's dD Triangulation of the dual points z_i = c_i / d_i (see below), whose
// infinite cells are the boundary simplices of their convex hull.
//
// Kernel choice. The points are quotients of integers, so Epick_d (exact only for double
// coordinates) cannot hold them; Epeck_d can (lazy exact rationals: interval filter, then
// mpq_class). Its exact fallback is slow here, because the hull is degenerate by nature (a
// polytope vertex of degree k puts k + 1 dual points on one facet) and near-degenerate for
// symmetric inputs, and every fallback is a 4 x 4 rational determinant with a gcd per operation.
// So the traits below keep Epeck_d for the few predicates the triangulation needs while its
// dimension grows (flat orientations, affine hulls, lexicographic order), and replace the one
// full-dimensional predicate, Orientation_d, by the sign of the 5 x 5 integer determinant
// det[c_i, d_i] (equal to the orientation of the z_i since every d_i > 0): an interval filter on
// rows scaled to [-1, 1], then fraction-free Gaussian elimination on mpz_class. Exact either way.

using K4 = CGAL::Epeck_d<CGAL::Dimension_tag<4>>;
using Interval = CGAL::Interval_nt<false>;

// Homogeneous rows w_i = (c_i, d_i) of the dual points, exact and as scaled intervals.
struct DualRows {
  std::vector<std::array<Z, 5>> exact;
  std::vector<std::array<Interval, 5>> approx;  // w_i * 2^-e_i, all entries in [-1, 1]
};

// A dual point: the lazy exact point (for Epeck_d's predicates) and its row id.
struct DualPoint {
  K4::Point_d p;
  std::uint32_t id = 0;
};

struct ToK4 {
  const K4::Point_d& operator()(const DualPoint& d) const { return d.p; }
};
template <typename It>
auto k4_iterator(It it) {
  return boost::make_transform_iterator(it, ToK4());
}

// Sign of det[w_0; ...; w_4] by fraction-free Gaussian elimination (Bareiss).
int exact_sign5(const DualRows& rows, const std::array<std::uint32_t, 5>& ids) {
  std::array<std::array<Z, 5>, 5> m;
  for (int i = 0; i < 5; ++i) m[i] = rows.exact[ids[i]];
  int sign = 1;
  Z prev = 1;
  for (int k = 0; k < 4; ++k) {
    int piv = k;
    while (piv < 5 && sgn(m[piv][k]) == 0) ++piv;
    if (piv == 5) return 0;
    if (piv != k) {
      std::swap(m[piv], m[k]);
      sign = -sign;
    }
    for (int i = k + 1; i < 5; ++i) {
      for (int j = k + 1; j < 5; ++j) {
        m[i][j] = m[i][j] * m[k][k] - m[i][k] * m[k][j];
        mpz_divexact(m[i][j].get_mpz_t(), m[i][j].get_mpz_t(), prev.get_mpz_t());
      }
    }
    prev = m[k][k];
  }
  return sign * sgn(m[4][4]);
}

struct DualTraits {
  using Dimension = CGAL::Dimension_tag<4>;
  using Point_d = DualPoint;
  using Flat_orientation_d = K4::Flat_orientation_d;

  const DualRows* rows = nullptr;

  struct Orientation_d {
    const DualRows* rows;
    template <typename It>
    CGAL::Orientation operator()(It first, It last) const {
      std::array<std::uint32_t, 5> ids;
      int n = 0;
      for (; first != last && n < 5; ++first) ids[n++] = first->id;
      if (n != 5 || first != last) {
        CGAL_error_msg("Orientation_d expects five points");
      }
      {
        CGAL::Protect_FPU_rounding<true> guard;
        const auto& a = rows->approx;
        const Interval det = CGAL::determinant(
            a[ids[0]][0], a[ids[0]][1], a[ids[0]][2], a[ids[0]][3], a[ids[0]][4],  //
            a[ids[1]][0], a[ids[1]][1], a[ids[1]][2], a[ids[1]][3], a[ids[1]][4],  //
            a[ids[2]][0], a[ids[2]][1], a[ids[2]][2], a[ids[2]][3], a[ids[2]][4],  //
            a[ids[3]][0], a[ids[3]][1], a[ids[3]][2], a[ids[3]][3], a[ids[3]][4],  //
            a[ids[4]][0], a[ids[4]][1], a[ids[4]][2], a[ids[4]][3], a[ids[4]][4]);
        const CGAL::Uncertain<CGAL::Sign> s = CGAL::sign(det);
        if (CGAL::is_certain(s)) return static_cast<CGAL::Orientation>(CGAL::get_certain(s));
      }
      return static_cast<CGAL::Orientation>(exact_sign5(*rows, ids));
    }
  };
  struct Construct_flat_orientation_d {
    template <typename It>
    Flat_orientation_d operator()(It first, It last) const {
      return K4().construct_flat_orientation_d_object()(k4_iterator(first), k4_iterator(last));
    }
  };
  struct In_flat_orientation_d {
    template <typename It>
    CGAL::Orientation operator()(const Flat_orientation_d& fo, It first, It last) const {
      return K4().in_flat_orientation_d_object()(fo, k4_iterator(first), k4_iterator(last));
    }
  };
  struct Contained_in_affine_hull_d {
    template <typename It>
    bool operator()(It first, It last, const Point_d& p) const {
      return K4().contained_in_affine_hull_d_object()(k4_iterator(first), k4_iterator(last), p.p);
    }
  };
  struct Compare_lexicographically_d {
    CGAL::Comparison_result operator()(const Point_d& a, const Point_d& b) const {
      return K4().compare_lexicographically_d_object()(a.p, b.p);
    }
  };

  Orientation_d orientation_d_object() const { return Orientation_d{rows}; }
  Construct_flat_orientation_d construct_flat_orientation_d_object() const { return {}; }
  In_flat_orientation_d in_flat_orientation_d_object() const { return {}; }
  Contained_in_affine_hull_d contained_in_affine_hull_d_object() const { return {}; }
  Compare_lexicographically_d compare_lexicographically_d_object() const { return {}; }
};

using HullVertex = CGAL::Triangulation_vertex<DualTraits, std::uint32_t>;   // data: unused
using HullCell = CGAL::Triangulation_full_cell<DualTraits, std::uint32_t>;  // data: cell id
using HullTds = CGAL::Triangulation_data_structure<CGAL::Dimension_tag<4>, HullVertex, HullCell>;
using Hull = CGAL::Triangulation<DualTraits, HullTds>;

static_assert(std::is_same_v<CGAL::internal::Exact_field_selector<double>::Type, mpq_class>,
              "convex_medial_axis builds K4::FT from mpq_class: CGAL must be configured with "
              "CGAL_USE_GMPXX");

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<std::uint32_t> sorted_intersection(const std::vector<std::uint32_t>& a,
                                               const std::vector<std::uint32_t>& b) {
  std::vector<std::uint32_t> out;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

ConvexMedialAxisResult compute(const Scene& scene, const ConvexMedialAxisOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ConvexMedialAxisResult res;
  ConvexMedialAxisStats& st = res.stats;
  st.input_triangles = scene.triangles.size();
  auto fail = [&](Error e) {
    ConvexMedialAxisResult failed;
    failed.error = std::move(e);
    failed.stats = st;
    failed.stats.seconds_total = seconds_since(start);
    return failed;
  };
  auto report = [&](double fraction) {
    return !options.progress || options.progress(std::min(1.0, std::max(0.0, fraction)));
  };
  auto cancelled = [&] {
    return fail(scene_error(scene, Status::kCancelled, "cancelled by the progress callback"));
  };

  // 1. The polytope: checks, facets, planes.
  Polytope poly;
  if (Error e = build_polytope(scene, poly); !e.ok()) return fail(std::move(e));
  FacetPlanes fp;
  build_planes(scene, poly, fp);
  const std::uint32_t nf = static_cast<std::uint32_t>(poly.facet_triangle.size());
  const std::uint32_t t_plane = nf;  // id of the hyperplane t >= 0
  st.facets = nf;
  st.square_root_classes = fp.square_classes;
  st.seconds_check = seconds_since(start);
  if (!report(0.1)) return cancelled();

  // 2. The dual points. Translate an interior point (x0, t0) of Q to the origin; a halfspace
  //    c . y <= d with d > 0 then has the dual point c / d, and the facets of the hull of the
  //    dual points are the vertices of Q.
  const auto hull_start = std::chrono::steady_clock::now();
  // x0: the centroid of a tetrahedron inside the polytope, rounded to a dyadic grid with few
  // bits (small coordinates keep the exact fallbacks cheap) as long as it stays strictly inside.
  // t0: a power of two below half the smallest depth of x0. All exact.
  // Returns Q, not a gmpxx expression template (that would refer to dead temporaries).
  auto slack_at = [&](const Hyperplane& h, const std::array<Q, 3>& x) -> Q {
    return Q(h.b) - (Q(h.c[0]) * x[0] + Q(h.c[1]) * x[1] + Q(h.c[2]) * x[2]);
  };
  auto strictly_inside = [&](const std::array<Q, 3>& x) {
    for (std::uint32_t f = 0; f < nf; ++f) {
      if (sgn(slack_at(fp.planes[f], x)) <= 0) return false;
    }
    return true;
  };
  std::array<Q, 3> x0;
  {
    const voronoi::Tri& tri = scene.triangles[poly.facet_triangle[0]];
    for (int k = 0; k < 3; ++k) {
      x0[k] = (Q(scene.vertices[tri[0]][k]) + Q(scene.vertices[tri[1]][k]) +
               Q(scene.vertices[tri[2]][k]) + Q(scene.vertices[poly.inside_vertex][k])) /
              4;
    }
    const double diagonal = scene.diagonal();
    const int scale = std::isnormal(diagonal) ? std::ilogb(diagonal) : 0;
    for (int bits = 16; bits <= 48 && std::isnormal(diagonal); bits += 16) {
      std::array<Q, 3> rounded;
      bool finite = true;
      for (int k = 0; k < 3; ++k) {
        const double v =
            std::ldexp(std::nearbyint(std::ldexp(x0[k].get_d(), bits - scale)), scale - bits);
        finite = finite && std::isfinite(v);
        if (finite) rounded[k] = Q(v);
      }
      if (finite && strictly_inside(rounded)) {
        x0 = rounded;
        break;
      }
    }
  }
  std::vector<Q> slack(nf);
  Q min_depth;
  for (std::uint32_t f = 0; f < nf; ++f) {
    slack[f] = slack_at(fp.planes[f], x0);
    if (sgn(slack[f]) <= 0) {
      return fail(scene_error(scene, Status::kInternal, "interior point is not interior"));
    }
    const Q depth = slack[f] / Q(fp.planes[f].c[3]);
    if (f == 0 || depth < min_depth) min_depth = depth;
  }
  Q t0 = min_depth / 4;
  if (const double md = min_depth.get_d(); std::isnormal(md)) {
    const double power = std::ldexp(1.0, std::ilogb(md) - 2);  // <= md / 4 <= min_depth / 4
    if (power > 0) t0 = Q(power);
  }
  // Dual points c / d with d = b - c . (x0, t0) > 0 (the t >= 0 row has c = (0, 0, 0, -1),
  // b = 0, so d = t0).
  std::vector<K4::Point_d> dual(nf + 1);
  DualRows rows;
  rows.exact.resize(nf + 1);
  rows.approx.resize(nf + 1);
  for (std::uint32_t f = 0; f <= nf; ++f) {
    const Hyperplane& h = fp.planes[f];
    const Q d = f < nf ? slack[f] - Q(h.c[3]) * t0 : t0;
    std::array<K4::FT, 4> z;
    for (int k = 0; k < 4; ++k) z[k] = K4::FT(Q(Q(h.c[k]) / d));
    dual[f] = K4::Point_d(z.begin(), z.end());
    // w = (c, d) * den(d): an integer row (c is integer, d a dyadic rational).
    std::array<Z, 5>& w = rows.exact[f];
    for (int k = 0; k < 4; ++k) w[k] = h.c[k] * d.get_den();
    w[4] = d.get_num();
    long e = 0;
    for (const Z& x : w) {
      if (sgn(x) != 0) {
        long ex;
        mpz_get_d_2exp(&ex, x.get_mpz_t());
        e = std::max(e, ex);
      }
    }
    for (int k = 0; k < 5; ++k) {
      // The scaled entry w_k 2^-e lies between its truncated mantissa and the next double away
      // from zero (entries too small to scale exactly get a conservative tiny interval).
      long ex;
      const double mant = mpz_get_d_2exp(&ex, w[k].get_mpz_t());  // |mant| in [0.5, 1)
      Interval& out = rows.approx[f][k];
      if (mant == 0.0) {
        out = Interval(0.0);
      } else if (ex - e < -1000) {
        const double tiny = std::ldexp(1.0, -1000);
        out = mant > 0 ? Interval(0.0, tiny) : Interval(-tiny, 0.0);
      } else {
        const double lo = std::ldexp(mant, static_cast<int>(ex - e));
        const double hi = std::nextafter(lo, mant > 0 ? 2.0 : -2.0);
        out = mant > 0 ? Interval(lo, hi) : Interval(hi, lo);
      }
    }
  }

  std::vector<std::size_t> order(nf + 1);  // size_t: the key type of the point map
  std::iota(order.begin(), order.end(), std::size_t{0});
  {
    using PointMap = CGAL::Pointer_property_map<K4::Point_d>::type;
    CGAL::Spatial_sort_traits_adapter_d<K4, PointMap> sort_traits(CGAL::make_property_map(dual));
    CGAL::spatial_sort(order.begin(), order.end(), sort_traits);
  }
  DualTraits traits;
  traits.rows = &rows;
  Hull hull(4, traits);
  Hull::Full_cell_handle hint;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::uint32_t id = static_cast<std::uint32_t>(order[i]);
    const Hull::Vertex_handle v = hull.insert(DualPoint{dual[id], id}, hint);
    v->data() = id;
    hint = v->full_cell();
    if ((i & 63) == 63 && !report(0.1 + 0.7 * static_cast<double>(i) / order.size())) {
      return cancelled();
    }
  }
  if (hull.current_dimension() != 4 || hull.number_of_vertices() != nf + 1) {
    return fail(scene_error(scene, Status::kInternal,
                            "the dual hull has dimension " +
                                std::to_string(hull.current_dimension()) + " and " +
                                std::to_string(hull.number_of_vertices()) + " vertices for " +
                                std::to_string(nf + 1) + " points"));
  }
  st.seconds_hull = seconds_since(hull_start);
  if (!report(0.8)) return cancelled();

  // 3. Boundary simplices (the infinite cells) and their merging into true facets of the dual
  //    hull by exact coplanarity: one merged facet per vertex of Q.
  const auto faces_start = std::chrono::steady_clock::now();
  std::vector<Hull::Full_cell_handle> cells;
  std::vector<std::array<std::uint32_t, 4>> cell_ids;  // hyperplane ids of the finite vertices
  for (auto c = hull.full_cells_begin(); c != hull.full_cells_end(); ++c) {
    if (!hull.is_infinite(c)) continue;
    c->data() = static_cast<std::uint32_t>(cells.size());
    cells.push_back(c);
    std::array<std::uint32_t, 4> ids{};
    int k = 0;
    for (int i = 0; i <= 4; ++i) {
      if (!hull.is_infinite(c->vertex(i))) ids[k++] = c->vertex(i)->data();
    }
    cell_ids.push_back(ids);
  }
  const std::size_t nc = cells.size();
  st.hull_boundary_simplices = nc;
  // Merge the boundary simplices into true facets of the dual hull, one per vertex v of Q: from
  // a simplex, compute v exactly (its four hyperplanes), then walk across ridges to every
  // neighbour whose fourth hyperplane also passes through v (an exact integer test: exact
  // coplanarity of the dual points, without a 5 x 5 rational determinant).
  std::vector<std::uint32_t> cell_group(nc, kNone);
  std::vector<std::uint32_t> group_cell;  // first cell of each group
  std::vector<std::vector<std::uint32_t>> tight;
  std::vector<std::array<Z, 4>> group_X;  // vertex of Q = X / D
  std::vector<Z> group_D;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ridge_pairs;  // adjacent boundary cells
  for (std::uint32_t ci = 0; ci < nc; ++ci) {
    const Hull::Full_cell_handle c = cells[ci];
    for (int i = 0; i <= 4; ++i) {
      if (hull.is_infinite(c->vertex(i))) continue;
      const std::uint32_t ni = c->neighbor(i)->data();
      if (ni > ci) ridge_pairs.emplace_back(ci, ni);
    }
  }
  std::vector<std::uint32_t> stack;
  for (std::uint32_t seed = 0; seed < nc; ++seed) {
    if (cell_group[seed] != kNone) continue;
    const std::uint32_t g = static_cast<std::uint32_t>(group_cell.size());
    std::array<const Hyperplane*, 4> rows;
    for (int r = 0; r < 4; ++r) rows[r] = &fp.planes[cell_ids[seed][r]];
    std::array<Z, 4> X;
    Z D;
    if (!intersect4(rows, X, D)) {
      return fail(scene_error(scene, Status::kInternal,
                              "a boundary simplex of the dual hull is degenerate"));
    }
    group_cell.push_back(seed);
    tight.emplace_back();
    cell_group[seed] = g;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::uint32_t a = stack.back();
      stack.pop_back();
      tight[g].insert(tight[g].end(), cell_ids[a].begin(), cell_ids[a].end());
      const Hull::Full_cell_handle c = cells[a];
      for (int i = 0; i <= 4; ++i) {
        if (hull.is_infinite(c->vertex(i))) continue;
        const Hull::Full_cell_handle n = c->neighbor(i);
        const std::uint32_t ni = n->data();
        if (cell_group[ni] != kNone) continue;
        const std::uint32_t extra = n->vertex(c->mirror_index(i))->data();
        if (passes_through(fp.planes[extra], X, D)) {
          cell_group[ni] = g;
          stack.push_back(ni);
        }
      }
    }
    group_X.push_back(std::move(X));
    group_D.push_back(std::move(D));
  }
  for (auto& set : tight) {
    std::sort(set.begin(), set.end());
    set.erase(std::unique(set.begin(), set.end()), set.end());
  }
  // Canonical numbering: vertices sorted by tight set (independent of CGAL's cell order).
  const std::size_t ng = group_cell.size();
  std::vector<std::uint32_t> by_tight(ng);
  std::iota(by_tight.begin(), by_tight.end(), 0u);
  std::sort(by_tight.begin(), by_tight.end(),
            [&](std::uint32_t a, std::uint32_t b) { return tight[a] < tight[b]; });
  std::vector<std::uint32_t> vertex_of_group(ng);
  for (std::uint32_t i = 0; i < ng; ++i) vertex_of_group[by_tight[i]] = i;

  // Vertex positions: the exact X / D, rounded.
  res.vertices.resize(ng);
  res.radius.resize(ng);
  res.vertex_facets.resize(ng);
  for (std::uint32_t g = 0; g < ng; ++g) {
    std::array<Q, 4> y;
    for (int k = 0; k < 4; ++k) {
      y[k] = Q(group_X[g][k], group_D[g]);
      y[k].canonicalize();
    }
    const std::uint32_t v = vertex_of_group[g];
    res.vertices[v] = Eigen::Vector3d(y[0].get_d(), y[1].get_d(), y[2].get_d());
    res.radius[v] = y[3].get_d();
    for (std::uint32_t h : tight[g]) {
      if (h != t_plane) res.vertex_facets[v].push_back(h);
    }
    if (std::binary_search(tight[g].begin(), tight[g].end(), t_plane)) {
      if (sgn(y[3]) != 0) {
        return fail(scene_error(scene, Status::kInternal, "a vertex on t = 0 has t != 0"));
      }
      ++st.polytope_vertices;
    } else {
      res.junctions.push_back(v);
      if (tight[g].size() > 4) ++st.degenerate_junctions;
    }
  }
  std::sort(res.junctions.begin(), res.junctions.end());
  st.junctions = res.junctions.size();
  if (!report(0.9)) return cancelled();

  // Edges of Q: pairs of merged facets of the dual hull that share a boundary triangle.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> qedges;
  for (const auto& [a, b] : ridge_pairs) {
    std::uint32_t ga = vertex_of_group[cell_group[a]], gb = vertex_of_group[cell_group[b]];
    if (ga == gb) continue;
    if (ga > gb) std::swap(ga, gb);
    qedges.emplace_back(ga, gb);
  }
  std::sort(qedges.begin(), qedges.end());
  qedges.erase(std::unique(qedges.begin(), qedges.end()), qedges.end());
  std::vector<std::vector<std::uint32_t>> tight_v(ng);  // tight sets by vertex number
  for (std::uint32_t g = 0; g < ng; ++g) tight_v[vertex_of_group[g]] = tight[g];
  for (const auto& [a, b] : qedges) {
    std::vector<std::uint32_t> common = sorted_intersection(tight_v[a], tight_v[b]);
    if (std::binary_search(common.begin(), common.end(), t_plane)) {
      ++st.polytope_edges;
      continue;
    }
    ConvexMedialSeam seam;
    seam.v0 = a;
    seam.v1 = b;
    seam.facets = std::move(common);
    res.seams.push_back(std::move(seam));
  }
  st.seams = res.seams.size();

  // 2-faces of Q off t = 0: pairs {i, j} of facets that form an edge of the dual hull. Every
  // true edge is an edge of some boundary simplex; it is a true edge iff the tight sets of the
  // vertices of Q on both hyperplanes have exactly {i, j} in common.
  std::vector<std::array<std::uint32_t, 3>> pair_vertex;  // (i, j, vertex of Q)
  for (std::uint32_t ci = 0; ci < nc; ++ci) {
    const auto& ids = cell_ids[ci];
    const std::uint32_t v = vertex_of_group[cell_group[ci]];
    for (int p = 0; p < 4; ++p) {
      for (int q = p + 1; q < 4; ++q) {
        std::uint32_t i = ids[p], j = ids[q];
        if (i == t_plane || j == t_plane) continue;
        if (i > j) std::swap(i, j);
        pair_vertex.push_back({i, j, v});
      }
    }
  }
  std::sort(pair_vertex.begin(), pair_vertex.end());
  pair_vertex.erase(std::unique(pair_vertex.begin(), pair_vertex.end()), pair_vertex.end());
  auto is_qedge = [&](std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);
    return std::binary_search(qedges.begin(), qedges.end(), std::make_pair(a, b));
  };
  for (std::size_t lo = 0; lo < pair_vertex.size();) {
    std::size_t hi = lo;
    while (hi < pair_vertex.size() && pair_vertex[hi][0] == pair_vertex[lo][0] &&
           pair_vertex[hi][1] == pair_vertex[lo][1]) {
      ++hi;
    }
    const std::uint32_t fa = pair_vertex[lo][0], fb = pair_vertex[lo][1];
    std::vector<std::uint32_t> common = tight_v[pair_vertex[lo][2]];
    for (std::size_t k = lo + 1; k < hi && common.size() > 2; ++k) {
      common = sorted_intersection(common, tight_v[pair_vertex[k][2]]);
    }
    if (common.size() == 2) {
      std::vector<std::uint32_t> verts;
      for (std::size_t k = lo; k < hi; ++k) verts.push_back(pair_vertex[k][2]);
      // Cyclic order: consecutive corners are joined by an edge of Q.
      const std::size_t nvp = verts.size();
      bool ok = nvp >= 3;
      std::vector<std::uint32_t> cycle;
      if (ok) {
        std::vector<char> used(nvp, 0);
        std::size_t cur = 0;  // verts is sorted: starts at the smallest index
        cycle.push_back(verts[0]);
        used[0] = 1;
        std::size_t prev = kNone;
        while (ok && cycle.size() < nvp) {
          std::size_t next = kNone;
          for (std::size_t k = 0; k < nvp; ++k) {
            if (!used[k] && k != prev && is_qedge(verts[cur], verts[k])) {
              next = k;
              break;
            }
          }
          if (next == kNone) {
            ok = false;
            break;
          }
          used[next] = 1;
          cycle.push_back(verts[next]);
          prev = cur;
          cur = next;
        }
        ok = ok && is_qedge(cycle.back(), cycle.front());
      }
      if (!ok) {
        return fail(scene_error(scene, Status::kInternal,
                                "the 2-face of Q between facets " + std::to_string(fa) + " and " +
                                    std::to_string(fb) + " is not a cycle"));
      }
      // Orientation: normal along u_b - u_a (Newell's normal of the rounded corners).
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < nvp; ++k) {
        const Eigen::Vector3d& p = res.vertices[cycle[k]];
        const Eigen::Vector3d& q = res.vertices[cycle[(k + 1) % nvp]];
        normal += p.cross(q);
      }
      if (normal.dot(fp.unit_normal[fb] - fp.unit_normal[fa]) < 0) {
        std::reverse(cycle.begin() + 1, cycle.end());
      }
      ConvexMedialSheet sheet;
      sheet.facet_a = fa;
      sheet.facet_b = fb;
      sheet.corners = std::move(cycle);
      res.sheets.push_back(std::move(sheet));
    }
    lo = hi;
  }
  st.sheets = res.sheets.size();

  res.triangle_facet = std::move(poly.triangle_facet);
  res.facet_normal = std::move(fp.unit_normal);
  res.facet_offset = std::move(fp.offset);
  st.seconds_faces = seconds_since(faces_start);
  st.seconds_total = seconds_since(start);
  report(1.0);
  return res;
}

}  // namespace

ConvexMedialAxisResult convex_medial_axis(const Scene& scene,
                                          const ConvexMedialAxisOptions& options) {
  ConvexMedialAxisResult r =
      voronoi::no_throw<ConvexMedialAxisResult>([&] { return compute(scene, options); });
  if (r.error.status == Status::kInternal && r.error.file.empty()) {
    r.error.file = convex::scene_files(scene);
  }
  return r;
}

namespace {

// A PLY soup of the medial vertices, each with its radius and junction flag (1 at a junction).
voronoi::PlySoup medial_vertices(const ConvexMedialAxisResult& result, const char* what,
                                 const char* legend) {
  voronoi::PlySoup soup;
  soup.comments.push_back(std::string("vorotet convex-medial: medial ") + what +
                          " of a convex polytope");
  soup.comments.push_back(legend);
  soup.vertices = result.vertices;
  std::vector<std::int32_t> junction(result.vertices.size(), 0);
  for (std::uint32_t j : result.junctions) junction[j] = 1;
  soup.vertex_properties.push_back({"radius", result.radius});
  soup.vertex_properties.push_back({"junction", std::move(junction)});
  return soup;
}

}  // namespace

voronoi::PlySoup sheets_to_ply(const ConvexMedialAxisResult& result) {
  voronoi::PlySoup soup = medial_vertices(
      result, "sheets", "radius = distance to the nearest facet; facet_a/facet_b = the facets");
  std::vector<std::uint32_t> fa, fb, id;
  soup.face_offsets.push_back(0);
  for (std::size_t s = 0; s < result.sheets.size(); ++s) {
    soup.add_face(result.sheets[s].corners);
    fa.push_back(result.sheets[s].facet_a);
    fb.push_back(result.sheets[s].facet_b);
    id.push_back(static_cast<std::uint32_t>(s));
  }
  soup.face_properties.push_back({"facet_a", std::move(fa)});
  soup.face_properties.push_back({"facet_b", std::move(fb)});
  soup.face_properties.push_back({"sheet", std::move(id)});
  return soup;
}

voronoi::PlySoup seams_to_ply(const ConvexMedialAxisResult& result) {
  voronoi::PlySoup soup = medial_vertices(
      result, "seams", "facet_0..2 = the three lowest of the facet_count equidistant facets");
  std::vector<std::uint32_t> id, count, f0, f1, f2;
  for (std::size_t s = 0; s < result.seams.size(); ++s) {
    const ConvexMedialSeam& seam = result.seams[s];
    soup.edges.push_back({seam.v0, seam.v1});
    id.push_back(static_cast<std::uint32_t>(s));
    count.push_back(static_cast<std::uint32_t>(seam.facets.size()));
    f0.push_back(seam.facets.size() > 0 ? seam.facets[0] : kNone);
    f1.push_back(seam.facets.size() > 1 ? seam.facets[1] : kNone);
    f2.push_back(seam.facets.size() > 2 ? seam.facets[2] : kNone);
  }
  soup.edge_properties.push_back({"seam", std::move(id)});
  soup.edge_properties.push_back({"facet_count", std::move(count)});
  soup.edge_properties.push_back({"facet_0", std::move(f0)});
  soup.edge_properties.push_back({"facet_1", std::move(f1)});
  soup.edge_properties.push_back({"facet_2", std::move(f2)});
  return soup;
}

}  // namespace medial
