// Hierarchical generalized winding numbers (Barill et al. 2018), with a certified inside test.
//
// Far field of a node. With q the query point, c the node's centre, y = c - q, rho = |y| and
// d = x - c for a point x of a face, the solid angle of the node's faces is
//   Omega = sum over faces of integral n . f(y + d) dA,   f(r) = r / |r|^3 = -grad(1 / |r|).
// Taylor-expanding f about y to second order (J = grad f, H = grad grad f at y):
//   Omega ~ N . f(y) + sum_ij J_ij M_ij + 1/2 sum_ijk H_ijk T_ijk
// with N = sum a n, M_ij = sum a n_i (g - c)_j (g the face centroid) and
// T_ijk = sum n_i integral d_j d_k dA = sum (a n)_i (1/12) (sum_v d_v d_v^T + s s^T)_jk
// (d_v the corners relative to c, s = sum_v d_v). Since
//   J_ij = delta_ij / rho^3 - 3 y_i y_j / rho^5,
//   H_ijk = -3 (delta_ij y_k + delta_ik y_j + delta_jk y_i) / rho^5 + 15 y_i y_j y_k / rho^7,
// the three terms are N.y / rho^3, tr M / rho^3 - 3 y^T M y / rho^5 and
// 1/2 (-3 (2u + v).y / rho^5 + 15 sum_i y_i y^T T_i y / rho^7), u_k = sum_i T_iik,
// v_i = sum_j T_ijj. This is Barill et al.'s expansion of orders 0, 1 and 2.
//
// Error bound. For |d| < rho, 1 / |y + d| = sum_l phi_l(d), phi_l(d) = |d|^l P_l(cos g) /
// rho^(l+1), each a homogeneous harmonic polynomial of degree l in d, so the degree-l Taylor
// term of f is -grad phi_(l+1). Sonine's function P_l^2 + (1 - x^2) P_l'^2 / (l (l + 1)) is at
// most 1 on [-1, 1] (its derivative is 2 x P_l'^2 / (l (l + 1))), hence
//   |grad phi_l(d)|^2 = |d|^(2l-2) (l^2 P_l^2 + (1 - x^2) P_l'^2) / rho^(2l+2)
//                    <= l (l + 1) |d|^(2l-2) / rho^(2l+2).
// Truncating f after degree k leaves sum_{l >= k+2} grad phi_l, so with |d| <= r (the node
// radius) and t = r / rho < 1 the node's error in Omega is at most
//   (A / rho^2) S(k + 2, t),
//   S(m, t) = sum_{l >= m} (l + 1/2) t^(l-1)
//           = (m t^(m-1) (1 - t) + t^m) / (1 - t)^2 + t^(m-1) / (2 (1 - t))
// (A the unsigned area of its faces, sqrt(l (l + 1)) < l + 1/2). Sharper: for l >= m,
// integral |d|^(l-1) dA <= r^(l-m) integral |d|^(m-1) dA <= r^(l-m) sum_faces a max_v |d_v|^(m-1)
// (|d|^(m-1) is convex, so its maximum on a face is at a corner), so A may be replaced by
// A' = sum_faces a (max_v |d_v| / r)^(m-1) <= A: 2.5 to 4 times smaller for nodes whose area is
// spread over their ball. Summed over the expanded nodes (divided by 4 pi) this bounds
// |value - w| in exact arithmetic.
#include "voronoi/winding_number.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "voronoi/geometry.h"

namespace voronoi {

namespace {

constexpr double kInv4Pi = 1.0 / (4.0 * std::numbers::pi);
// Allowance for rounding in the certified decision: the sums involved are O(1) and hold at
// most a few thousand terms, each with a relative error of a few ulps.
constexpr double kRoundingSlack = 1e-12;
// Traversal stacks hold at most depth + 1 entries; median splits keep depth <= 33.
constexpr int kStackSize = 96;

// S(m, t) of the file comment, t in [0, 1).
double tail_sum(int m, double t) {
  double tm1 = 1.0;  // t^(m-1)
  for (int i = 1; i < m; ++i) tm1 *= t;
  const double u = 1.0 - t;
  return (m * tm1 * u + tm1 * t) / (u * u) + 0.5 * tm1 / u;
}

}  // namespace

struct WindingNumber::Frontier {
  double bound;  // error bound of the node's expansion (in w units)
  double value;  // its contribution to w
  std::uint32_t node;
  // Max-heap order: larger bound first; ties by node index, so refinement is deterministic.
  bool operator<(const Frontier& o) const {
    return bound != o.bound ? bound < o.bound : node > o.node;
  }
};

WindingNumber::WindingNumber(const SiteSet& sites, const WindingNumberOptions& options)
    : options_(options) {
  if (!(options_.beta > 1.0) || !std::isfinite(options_.beta) || options_.order < 0 ||
      options_.order > 2 || options_.leaf_size < 1) {
    error_ = make_error(Status::kInvalidArgument,
                        "winding number options out of range (need beta > 1, order 0..2, "
                        "leaf_size >= 1); using the defaults");
    options_ = WindingNumberOptions{};
  }
  const std::uint32_t nf = sites.num_faces();
  if (nf == 0) return;
  std::vector<std::array<Vec3, 3>> corners(nf);
  std::vector<Vec3> centroids(nf);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const auto& v = sites.site(sites.first_face() + f).v;
    corners[f] = {sites.point(v[0]), sites.point(v[1]), sites.point(v[2])};
    centroids[f] = (corners[f][0] + corners[f][1] + corners[f][2]) / 3.0;
  }
  std::vector<std::uint32_t> order(nf);
  for (std::uint32_t f = 0; f < nf; ++f) order[f] = f;
  nodes_.reserve(2 * (nf / options_.leaf_size + 1));
  build(order, 0, nf, centroids);

  corners_.resize(nf);
  for (std::uint32_t i = 0; i < nf; ++i) corners_[i] = corners[order[i]];

  // Coefficients bottom-up: in preorder every child has a larger index than its parent.
  // range[i] = faces [lo, hi) of node i in corners_ order.
  std::vector<std::array<std::uint32_t, 2>> range(nodes_.size());
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    const Node& n = nodes_[i];
    range[i] = n.count > 0 ? std::array<std::uint32_t, 2>{n.first, n.first + n.count}
                           : std::array<std::uint32_t, 2>{range[i + 1][0], range[n.first][1]};
  }
  expansions_.resize(nodes_.size());
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    Node& n = nodes_[i];
    Expansion& e = expansions_[i];
    if (n.count > 0) {
      double area = 0.0;
      Vec3 weighted = Vec3::Zero(), plain = Vec3::Zero();
      for (std::uint32_t f = n.first; f < n.first + n.count; ++f) {
        const auto& c = corners_[f];
        const double a = 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
        const Vec3 g = (c[0] + c[1] + c[2]) / 3.0;
        area += a;
        weighted += a * g;
        plain += g;
      }
      n.area = area;
      n.centre = area > 0.0 ? Vec3(weighted / area) : Vec3(plain / n.count);
      for (std::uint32_t f = n.first; f < n.first + n.count; ++f) {
        const auto& c = corners_[f];
        const Vec3 an = 0.5 * (c[1] - c[0]).cross(c[2] - c[0]);
        const Vec3 d0 = c[0] - n.centre, d1 = c[1] - n.centre, d2 = c[2] - n.centre;
        const Vec3 s = d0 + d1 + d2;
        e.normal += an;
        e.m += an * (s / 3.0).transpose();
        const Eigen::Matrix3d second =
            (d0 * d0.transpose() + d1 * d1.transpose() + d2 * d2.transpose() + s * s.transpose()) /
            12.0;
        for (int k = 0; k < 3; ++k) e.t[k] += an[k] * second;
      }
    } else {
      const std::uint32_t l = static_cast<std::uint32_t>(i + 1), r = n.first;
      const Node &nl = nodes_[l], &nr = nodes_[r];
      n.area = nl.area + nr.area;
      n.centre = n.area > 0.0 ? Vec3((nl.area * nl.centre + nr.area * nr.centre) / n.area)
                              : Vec3(0.5 * (nl.centre + nr.centre));
      // Shift each child's coefficients from its centre to ours: d = d_child + delta.
      for (std::uint32_t ch : {l, r}) {
        const Expansion& ce = expansions_[ch];
        const Vec3 delta = nodes_[ch].centre - n.centre;
        e.normal += ce.normal;
        e.m += ce.m + ce.normal * delta.transpose();
        for (int k = 0; k < 3; ++k) {
          const Eigen::RowVector3d mk = ce.m.row(k);
          e.t[k] += ce.t[k] + mk.transpose() * delta.transpose() + delta * mk +
                    ce.normal[k] * (delta * delta.transpose());
        }
      }
    }
    // Exact radius: the farthest face corner (a ball around the centre that holds the faces),
    // and the area weighted by each face's own reach, for a tighter error bound.
    double r2 = 0.0;
    for (std::uint32_t f = range[i][0]; f < range[i][1]; ++f) {
      for (const Vec3& c : corners_[f]) r2 = std::max(r2, (c - n.centre).squaredNorm());
    }
    n.radius = std::sqrt(r2);
    n.bound_area = 0.0;
    for (std::uint32_t f = range[i][0]; f < range[i][1]; ++f) {
      const auto& c = corners_[f];
      const double a = 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
      double reach2 = 0.0;
      for (const Vec3& v : c) reach2 = std::max(reach2, (v - n.centre).squaredNorm());
      const double s = n.radius > 0.0 ? std::sqrt(reach2) / n.radius : 0.0;
      double sk = 1.0;
      for (int k = 0; k <= options_.order; ++k) sk *= s;
      n.bound_area += a * sk;
    }
    n.bound_area = std::min(n.bound_area, n.area);
    e.trace_m = e.m.trace();
    Vec3 u = Vec3::Zero(), v = Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      u += e.t[k].row(k).transpose();
      v[k] = e.t[k].trace();
    }
    e.tw = 2.0 * u + v;
  }
}

std::uint32_t WindingNumber::build(std::vector<std::uint32_t>& order, std::uint32_t lo,
                                   std::uint32_t hi, const std::vector<Vec3>& centroids) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  const auto leaf_size = static_cast<std::uint32_t>(options_.leaf_size);
  if (hi - lo <= leaf_size) {
    nodes_[index].first = lo;
    nodes_[index].count = hi - lo;
    return index;
  }
  Eigen::AlignedBox3d cbox;
  for (std::uint32_t i = lo; i < hi; ++i) cbox.extend(centroids[order[i]]);
  int axis;
  (cbox.max() - cbox.min()).maxCoeff(&axis);
  const std::uint32_t mid = lo + (hi - lo) / 2;
  std::nth_element(order.begin() + lo, order.begin() + mid, order.begin() + hi,
                   [&](std::uint32_t a, std::uint32_t b) {
                     const double ca = centroids[a][axis], cb = centroids[b][axis];
                     return ca != cb ? ca < cb : a < b;
                   });
  build(order, lo, mid, centroids);
  const std::uint32_t right = build(order, mid, hi, centroids);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

// Solid angle of node `node` at q by its expansion; y = centre - q, rho2 = |y|^2 > 0.
double WindingNumber::expand(std::uint32_t node, const Vec3& y, double rho2) const {
  const Expansion& e = expansions_[node];
  const double inv2 = 1.0 / rho2;
  const double inv3 = inv2 / std::sqrt(rho2);
  double omega = e.normal.dot(y) * inv3;
  if (options_.order >= 1) {
    const double inv5 = inv3 * inv2;
    omega += e.trace_m * inv3 - 3.0 * y.dot(e.m * y) * inv5;
    if (options_.order >= 2) {
      const double cubic =
          y[0] * y.dot(e.t[0] * y) + y[1] * y.dot(e.t[1] * y) + y[2] * y.dot(e.t[2] * y);
      omega += 0.5 * (-3.0 * e.tw.dot(y) * inv5 + 15.0 * cubic * inv5 * inv2);
    }
  }
  return omega;
}

double WindingNumber::exact_leaf(const Node& node, const Vec3& p) const {
  double omega = 0.0;
  for (std::uint32_t f = node.first; f < node.first + node.count; ++f) {
    const auto& c = corners_[f];
    omega += solid_angle(p, c[0], c[1], c[2]);
  }
  return omega;
}

// Bound of the error (in solid-angle units) of expanding `node` at distance sqrt(rho2).
double WindingNumber::node_bound(std::uint32_t node, double rho2) const {
  const Node& n = nodes_[node];
  const double t = n.radius / std::sqrt(rho2);
  return n.bound_area / rho2 * tail_sum(options_.order + 2, t);
}

template <bool kBound>
double WindingNumber::traverse(const Vec3& p, double* bound) const {
  if (nodes_.empty()) {
    if (kBound) *bound = 0.0;
    return 0.0;
  }
  const double beta2 = options_.beta * options_.beta;
  double omega = 0.0, err = 0.0;
  std::uint32_t stack[kStackSize];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t index = stack[--top];
    const Node& n = nodes_[index];
    const Vec3 y = n.centre - p;
    const double rho2 = y.squaredNorm();
    if (rho2 > beta2 * n.radius * n.radius) {
      omega += expand(index, y, rho2);
      if (kBound) err += node_bound(index, rho2);
    } else if (n.count > 0) {
      omega += exact_leaf(n, p);
    } else {
      stack[top++] = n.first;    // right
      stack[top++] = index + 1;  // left, visited first
    }
  }
  if (kBound) *bound = err * kInv4Pi;
  return omega * kInv4Pi;
}

double WindingNumber::operator()(const Vec3& p) const { return traverse<false>(p, nullptr); }

WindingNumberEstimate WindingNumber::estimate(const Vec3& p) const {
  WindingNumberEstimate e;
  e.value = traverse<true>(p, &e.error_bound);
  return e;
}

bool WindingNumber::inside(const Vec3& p) const {
  double bound = 0.0;
  const double w = traverse<true>(p, &bound);
  if (std::abs(w - 0.5) > bound + kRoundingSlack) return w >= 0.5;
  return refine_inside(p);
}

// The uncertain case: keep the expanded nodes in a max-heap by error bound and replace the
// worst one by its children (or its exact sum, for a leaf) until |w - 1/2| exceeds the bound.
bool WindingNumber::refine_inside(const Vec3& p) const {
  const double beta2 = options_.beta * options_.beta;
  std::vector<Frontier> heap;
  double w = 0.0, bound = 0.0;
  std::vector<std::uint32_t> stack;
  // Adds the subtree of `root` (or its children when `children_only`) to the frontier.
  auto visit = [&](std::uint32_t root, bool children_only) {
    stack.clear();
    const Node& r = nodes_[root];
    if (!children_only) {
      stack.push_back(root);
    } else if (r.count > 0) {
      w += exact_leaf(r, p) * kInv4Pi;
      return;
    } else {
      stack.push_back(r.first);
      stack.push_back(root + 1);
    }
    while (!stack.empty()) {
      const std::uint32_t index = stack.back();
      stack.pop_back();
      const Node& n = nodes_[index];
      const Vec3 y = n.centre - p;
      const double rho2 = y.squaredNorm();
      if (rho2 > beta2 * n.radius * n.radius) {
        const Frontier f{node_bound(index, rho2) * kInv4Pi, expand(index, y, rho2) * kInv4Pi,
                         index};
        w += f.value;
        bound += f.bound;
        heap.push_back(f);
        std::push_heap(heap.begin(), heap.end());
      } else if (n.count > 0) {
        w += exact_leaf(n, p) * kInv4Pi;
      } else {
        stack.push_back(n.first);
        stack.push_back(index + 1);
      }
    }
  };
  visit(0, false);
  while (!heap.empty() && std::abs(w - 0.5) <= bound + kRoundingSlack) {
    std::pop_heap(heap.begin(), heap.end());
    const Frontier f = heap.back();
    heap.pop_back();
    w -= f.value;
    bound -= f.bound;
    visit(f.node, true);
  }
  return w >= 0.5;
}

std::vector<double> WindingNumber::evaluate(std::span<const Vec3> points) const {
  std::vector<double> out(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        out[i] = (*this)(points[i]);
                      }
                    });
  return out;
}

}  // namespace voronoi
