// Fast generalized winding numbers of a triangle soup (Barill, Dickson, Schmidt, Levin, Jacobson,
// "Fast winding numbers for soups and clouds", SIGGRAPH 2018).
//
// The winding number of p is w(p) = (1 / 4 pi) * sum over faces of the signed solid angle the
// face subtends at p: 1 inside a closed outward-oriented surface, 0 outside, fractional near
// holes and smooth across them, so inside/outside stays sane on open or defective meshes
// (a teapot without its lid, a scan with holes, two interpenetrating solids).
//
// A bounding volume hierarchy over the faces stores, per node, the Taylor coefficients of the
// far field of its faces about its area-weighted centroid c (Barill's order 0: the dipole, the
// area-weighted normal sum; order 1: a 3x3 matrix; order 2: a 3x3x3 tensor) and the radius r of
// the ball around c that holds every corner of its faces. A node farther than beta * r from p is
// evaluated by its expansion, a near leaf face by face with the exact solid angle
// (voronoi::solid_angle); nearer inner nodes are opened.
//
// Accuracy (derivation at the top of src/query/winding_number.cpp). The expansion of order k of a node
// with total (unsigned) face area A, radius r and centre at distance rho > r from p errs by at most
//   A / (4 pi rho^2) * sum_{l >= k + 2} sqrt(l (l + 1)) (r / rho)^(l - 1)
// (the Taylor series of 1 / |x| is a sum of zonal harmonics, bounded with Sonine's inequality
// for Legendre polynomials; the code uses a slightly sharper area term). estimate() returns the
// sum of these bounds over the nodes it expanded: a rigorous bound of |value - w(p)| in exact
// arithmetic. It is pessimistic: with the defaults (order 2, beta 2) the measured error
// |value - w| on the test meshes (CGAL fandisk, elephant, bunny00; boxes, spheres) averages
// 4e-4 to 1.4e-3 and peaks at 7e-3 (at points 1e-4 L off the surface), while the bound reaches
// 0.3 to 0.7 near the surface; beta 4 makes the error about 40 times smaller and the query
// about 4 times slower. Each order's error falls like (r / rho)^(order + 3) far away (tested).
// inside() therefore certifies its answer: when |value - 1/2| does not exceed the bound it
// refines the expanded nodes with the largest bounds until the decision is proven or every face
// is summed exactly, so inside() equals (w(p) >= 1/2) computed exactly, except where
// |w(p) - 1/2| is at the level of rounding (below 1e-12).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "voronoi/scene.h"
#include "voronoi/sites.h"
#include "voronoi/status.h"

namespace voronoi {

struct WindingNumberOptions {
  /// Far-field criterion: a node of radius r is expanded when its centre is farther than
  /// beta * r from the query point. Must be > 1. Larger is slower and more accurate: the error
  /// of order k falls like beta^-(k + 1).
  double beta = 2.0;
  /// Taylor order of the far-field expansion: 0 (dipole only), 1 or 2 (Barill et al.'s choice).
  int order = 2;
  /// Most faces per leaf of the hierarchy (>= 1).
  int leaf_size = 8;
};

/// An approximate winding number with a rigorous bound of its error (see the file comment).
struct WindingNumberEstimate {
  double value = 0.0;        ///< approximate w(p)
  double error_bound = 0.0;  ///< |value - w(p)| <= error_bound (exact arithmetic; plus rounding)
};

/// Generalized winding number of the face sites of a SiteSet, evaluated hierarchically.
/// Immutable after construction, so every query is thread-safe, and each answer depends only on
/// the sites, the options and the query point (never on the thread count or query order).
/// The SiteSet (and the scene it refers to) need not outlive it: faces are copied.
class WindingNumber {
 public:
  /// An empty set of faces (w = 0 everywhere).
  WindingNumber() = default;
  /// Builds the hierarchy over the faces [sites.first_face(), sites.size()): O(n log n) time
  /// (0.1 s for 75k faces), about 200 bytes per face with the default leaf size. Invalid options
  /// (beta <= 1 or not finite, order outside 0..2, leaf_size < 1) are replaced by the defaults and
  /// reported by error() as kInvalidArgument.
  explicit WindingNumber(const SiteSet& sites, const WindingNumberOptions& options = {});

  /// Approximate winding number of p: the hierarchical sum with the configured beta and order.
  /// Precondition: finite p (NaN or Inf give NaN). Cost: O(log n) per point away from the
  /// surface, more near it; 2 to 5 us per point on meshes of 5k to 75k faces.
  double operator()(const Vec3& p) const;

  /// The same value, with a rigorous bound of its error.
  WindingNumberEstimate estimate(const Vec3& p) const;

  /// True when w(p) >= 1/2, certified against the error bound (see the file comment): agrees
  /// with winding_number_brute_force(sites, p) >= 0.5 except where |w(p) - 1/2| is at rounding
  /// level. Usually as cheap as operator(); points near the w = 1/2 level set (near holes)
  /// cost more.
  bool inside(const Vec3& p) const;

  /// operator() for many points, in parallel (TBB); out[i] answers points[i]. Identical to the
  /// serial answers for any thread count.
  std::vector<double> evaluate(std::span<const Vec3> points) const;

  /// kOk, or kInvalidArgument when the options were replaced by defaults.
  const Error& error() const { return error_; }
  const WindingNumberOptions& options() const { return options_; }
  std::size_t num_faces() const { return corners_.size(); }
  std::size_t num_nodes() const { return nodes_.size(); }

 private:
  struct Node {
    Vec3 centre = Vec3::Zero();  // area-weighted centroid of the node's faces
    double radius = 0.0;         // every face corner lies within this distance of the centre
    double area = 0.0;           // sum of the faces' (unsigned) areas
    double bound_area = 0.0;     // sum of a (max corner |d| / radius)^(order + 1) <= area
    std::uint32_t first = 0;     // leaf: first face (in corners_ order); inner: right child index
    std::uint32_t count = 0;     // leaf: number of faces; inner: 0 (left child = this index + 1)
  };
  // Far-field coefficients of a node, all about its centre c, with d = x - c and n the unit
  // normal: normal = sum a n (area-weighted normal sum); m(i, j) = sum a n_i mean(d_j);
  // t[i](j, k) = sum n_i integral(d_j d_k); tw = 2 u + v with u_k = sum_i t[i](i, k),
  // v_i = trace t[i].
  struct Expansion {
    Vec3 normal = Vec3::Zero();
    double trace_m = 0.0;
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    Vec3 tw = Vec3::Zero();
    std::array<Eigen::Matrix3d, 3> t{Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero(),
                                     Eigen::Matrix3d::Zero()};
  };
  struct Frontier;

  std::uint32_t build(std::vector<std::uint32_t>& order, std::uint32_t lo, std::uint32_t hi,
                      const std::vector<Vec3>& centroids);
  double expand(std::uint32_t node, const Vec3& y, double rho2) const;
  double exact_leaf(const Node& node, const Vec3& p) const;
  double node_bound(std::uint32_t node, double rho2) const;
  template <bool kBound>
  double traverse(const Vec3& p, double* bound) const;
  bool refine_inside(const Vec3& p) const;

  WindingNumberOptions options_;
  Error error_;
  std::vector<Node> nodes_;
  std::vector<Expansion> expansions_;
  std::vector<std::array<Vec3, 3>> corners_;  // face corners, in leaf order
};

}  // namespace voronoi
