// Exact facet planes and the integer tests of the medial vertices.
#include "convex/planes.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace medial::convex {

using voronoi::Scene;

namespace {

// The same halfspace as c . y <= b with primitive integer coefficients.
Hyperplane integer_row(const std::array<Q, 4>& c, const Q& b) {
  Z l = b.get_den();
  for (const Q& q : c) mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), q.get_den_mpz_t());
  Hyperplane h;
  for (int k = 0; k < 4; ++k) h.c[k] = c[k].get_num() * (l / c[k].get_den());
  h.b = b.get_num() * (l / b.get_den());
  Z g = abs(h.b);
  for (const Z& x : h.c) mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), x.get_mpz_t());
  if (g > 1) {
    for (Z& x : h.c) mpz_divexact(x.get_mpz_t(), x.get_mpz_t(), g.get_mpz_t());
    mpz_divexact(h.b.get_mpz_t(), h.b.get_mpz_t(), g.get_mpz_t());
  }
  return h;
}

// Square-class fingerprint of a positive integer m: for each of the first odd primes p, the
// parity of v_p(m) and the Legendre symbol of m / p^v_p(m) modulo p, plus the parity of v_2(m).
// Two integers whose product is a perfect square have equal fingerprints.
std::pair<std::uint64_t, unsigned> square_class_fingerprint(const Z& m) {
  static constexpr unsigned kPrimes[] = {3,  5,  7,   11,  13,  17,  19,  23,  29,  31, 37,
                                         41, 43, 47,  53,  59,  61,  67,  71,  73,  79, 83,
                                         89, 97, 101, 103, 107, 109, 113, 127, 131, 137};
  std::uint64_t key = 0;
  Z unit;
  for (unsigned p : kPrimes) {
    unsigned bits = 0;
    if (mpz_fdiv_ui(m.get_mpz_t(), p) != 0) {
      bits = mpz_kronecker_ui(m.get_mpz_t(), p) == 1 ? 1u : 0u;
    } else {
      Z prime(p);
      const mp_bitcnt_t v = mpz_remove(unit.get_mpz_t(), m.get_mpz_t(), prime.get_mpz_t());
      bits = ((v & 1u) << 1) | (mpz_kronecker_ui(unit.get_mpz_t(), p) == 1 ? 1u : 0u);
    }
    key = (key << 2) | bits;
  }
  const unsigned v2 = static_cast<unsigned>(mpz_scan1(m.get_mpz_t(), 0) & 1u);
  return {key, v2};
}

// sqrt(r) rounded to a double (relative error below 2^-52), as a rational; no overflow for
// integers beyond the double range.
Q rounded_sqrt(const Z& r) {
  long e;
  double m = mpz_get_d_2exp(&e, r.get_mpz_t());  // r ~ m 2^e, m in [0.5, 1)
  if (e % 2 != 0) {
    m *= 2.0;
    e -= 1;
  }
  Q out(std::sqrt(m));
  if (e >= 0) {
    mpq_mul_2exp(out.get_mpq_t(), out.get_mpq_t(), static_cast<mp_bitcnt_t>(e / 2));
  } else {
    mpq_div_2exp(out.get_mpq_t(), out.get_mpq_t(), static_cast<mp_bitcnt_t>(-e / 2));
  }
  return out;
}

// x / y for integers of any size, as a double.
double ratio(const Z& x, const Q& y) {
  const Q q = Q(x) / y;
  return q.get_d();
}

Z det3(const std::array<std::array<const Z*, 4>, 4>& m, int r0, int r1, int r2, int c0, int c1,
       int c2) {
  return *m[r0][c0] * (*m[r1][c1] * *m[r2][c2] - *m[r1][c2] * *m[r2][c1]) -
         *m[r0][c1] * (*m[r1][c0] * *m[r2][c2] - *m[r1][c2] * *m[r2][c0]) +
         *m[r0][c2] * (*m[r1][c0] * *m[r2][c1] - *m[r1][c1] * *m[r2][c0]);
}

Z det4(const std::array<std::array<const Z*, 4>, 4>& m) {
  return *m[0][0] * det3(m, 1, 2, 3, 1, 2, 3) - *m[0][1] * det3(m, 1, 2, 3, 0, 2, 3) +
         *m[0][2] * det3(m, 1, 2, 3, 0, 1, 3) - *m[0][3] * det3(m, 1, 2, 3, 0, 1, 2);
}

}  // namespace

void build_planes(const Scene& scene, const Polytope& poly, FacetPlanes& out) {
  const std::size_t nf = poly.facet_triangle.size();
  out.planes.resize(nf + 1);
  out.unit_normal.resize(nf);
  out.offset.resize(nf);

  struct SquareClass {
    Z r;      // |N|^2 of the representative
    Q sigma;  // sqrt(r) rounded to a double, as a rational
  };
  std::vector<SquareClass> classes;
  std::map<std::pair<std::uint64_t, unsigned>, std::vector<std::size_t>> by_fingerprint;

  for (std::size_t f = 0; f < nf; ++f) {
    const voronoi::Tri& tri = scene.triangles[poly.facet_triangle[f]];
    std::array<Q, 3> a, ab, ac;
    for (int k = 0; k < 3; ++k) {
      a[k] = scene.vertices[tri[0]][k];
      ab[k] = Q(scene.vertices[tri[1]][k]) - a[k];
      ac[k] = Q(scene.vertices[tri[2]][k]) - a[k];
    }
    const std::array<Q, 4> n = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2],
                                ab[0] * ac[1] - ab[1] * ac[0], Q(0)};
    const Hyperplane prim = integer_row(n, Q(0));  // primitive integer normal (b = 0)
    const std::array<Z, 3> N = {prim.c[0], prim.c[1], prim.c[2]};
    const Z r = N[0] * N[0] + N[1] * N[1] + N[2] * N[2];

    // s ~ sqrt(r), with exact ratios inside a square class.
    std::vector<std::size_t>& candidates = by_fingerprint[square_class_fingerprint(r)];
    Q s;
    bool found = false;
    for (std::size_t ci : candidates) {
      const SquareClass& sc = classes[ci];
      if (sc.r == r) {
        s = sc.sigma;
        found = true;
        break;
      }
      const Z prod = r * sc.r;
      if (mpz_perfect_square_p(prod.get_mpz_t())) {
        Z root;
        mpz_sqrt(root.get_mpz_t(), prod.get_mpz_t());
        s = sc.sigma * Q(root, sc.r);  // sqrt(r / r_rep) = sqrt(r r_rep) / r_rep
        found = true;
        break;
      }
    }
    if (!found) {
      SquareClass sc;
      sc.r = r;
      sc.sigma = rounded_sqrt(r);
      s = sc.sigma;
      candidates.push_back(classes.size());
      classes.push_back(std::move(sc));
    }
    const Q b = Q(N[0]) * a[0] + Q(N[1]) * a[1] + Q(N[2]) * a[2];
    out.planes[f] = integer_row({Q(N[0]), Q(N[1]), Q(N[2]), s}, b);
    const Q len = rounded_sqrt(r);
    out.unit_normal[f] = Eigen::Vector3d(ratio(N[0], len), ratio(N[1], len), ratio(N[2], len));
    out.offset[f] = Q(b / len).get_d();
  }
  out.planes[nf].c = {Z(0), Z(0), Z(0), Z(-1)};
  out.planes[nf].b = Z(0);
  out.square_classes = classes.size();
}

bool intersect4(const std::array<const Hyperplane*, 4>& rows, std::array<Z, 4>& X, Z& D) {
  std::array<std::array<const Z*, 4>, 4> m;
  for (int r = 0; r < 4; ++r) {
    for (int k = 0; k < 4; ++k) m[r][k] = &rows[r]->c[k];
  }
  D = det4(m);
  if (sgn(D) == 0) return false;
  for (int k = 0; k < 4; ++k) {
    auto mk = m;
    for (int r = 0; r < 4; ++r) mk[r][k] = &rows[r]->b;
    X[k] = det4(mk);
  }
  if (sgn(D) < 0) {
    D = -D;
    for (Z& x : X) x = -x;
  }
  return true;
}

// True when the point X / D lies on the hyperplane h.
bool passes_through(const Hyperplane& h, const std::array<Z, 4>& X, const Z& D) {
  Z acc = h.c[0] * X[0];
  for (int k = 1; k < 4; ++k) acc += h.c[k] * X[k];
  return acc == h.b * D;
}

}  // namespace medial::convex
