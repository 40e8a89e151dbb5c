// Exact facet planes of a convex polytope as integer hyperplanes of the medial space (x, t),
// and the exact integer tests the medial vertices need (internal to libmedial's convex/).
// docs/convex-medial-axis.md, "The square root".
#pragma once

#include <gmpxx.h>

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "convex/polytope.h"

namespace medial::convex {

using Q = mpq_class;
using Z = mpz_class;

// A hyperplane of Q as a primitive integer row: c . (x, t) <= b. Integer rows keep the exact
// tests cheap (no gcd in products); every input coordinate is a dyadic rational, so the rows of
// the facet planes are integer after scaling by a power of two.
struct Hyperplane {
  std::array<Z, 4> c;
  Z b;
};

struct FacetPlanes {
  std::vector<Hyperplane> planes;  // #F facet hyperplanes, then t >= 0 as -t <= 0
  std::vector<Eigen::Vector3d> unit_normal;
  std::vector<double> offset;
  std::size_t square_classes = 0;
};

/// Facet f: N . x + s t <= N . p with N the primitive integer normal (canonical for the facet's
/// direction, whichever triangle represents it), s ~ |N|; then t >= 0.
void build_planes(const voronoi::Scene& scene, const Polytope& poly, FacetPlanes& out);

/// The common point y = X / D (D > 0) of four hyperplanes c . y = b, by Cramer's rule in
/// integers; false when they are dependent.
bool intersect4(const std::array<const Hyperplane*, 4>& rows, std::array<Z, 4>& X, Z& D);

/// True when the point X / D lies on the hyperplane h.
bool passes_through(const Hyperplane& h, const std::array<Z, 4>& X, const Z& D);

}  // namespace medial::convex
