// Root finding shared by the polygonizers (Voronoi sheets, offsets): a bracketing solver on a
// segment and a damped Newton on an element (edge, face or cell) of a tetrahedron.
// Internal (voronoi/detail/): shared by libvoronoi and libmedial, not part of the API.
#pragma once

#include <cmath>

#include <Eigen/Dense>

namespace voronoi {

/// Root of f on [0, 1] by Illinois regula falsi (bracketing, superlinear), given f(0) = f0 < 0
/// and f(1) = f1 > 0. Returns the first iterate with |f| <= ftol, or when the bracket is below
/// 4e-16; its midpoint after 200 steps.
template <class F>
double illinois(F&& f, double f0, double f1, double ftol) {
  double t0 = 0.0, t1 = 1.0;
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    double t = (t0 * f1 - t1 * f0) / (f1 - f0);
    if (!(t > t0 && t < t1)) t = 0.5 * (t0 + t1);
    const double ft = f(t);
    if (std::abs(ft) <= ftol || t1 - t0 <= 4e-16) return t;
    if (ft < 0.0) {
      t0 = t;
      f0 = ft;
      if (side == -1) f1 *= 0.5;
      side = -1;
    } else {
      t1 = t;
      f1 = ft;
      if (side == 1) f0 *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (t0 + t1);
}

/// Limits of damped_newton.
struct NewtonLimits {
  int iterations = 16;  ///< Newton steps at most
  int halvings = 8;     ///< backtracking halvings of a step at most
  double target = 0.0;  ///< stop once the residual is at most this
  /// From this step on, stop when a step gains less than a factor 4 (a solve that still creeps
  /// is at a singular or missing solution); < 0: never.
  int stall_after = -1;
};

/// Damped Newton with backtracking for F(u) = 0, u in R^K the coordinates of x = o + E u in an
/// element of a tetrahedron (barycentric-like: a step that leaves u >= -1, sum u <= 2 stops the
/// solve, whose solution, if any, is not this element's). `eval(u, F, J)` fills F (and the
/// Jacobian when J is not null) and returns max |F_k|. Updates u in place; returns the last
/// residual (the caller accepts it against its own tolerance).
template <int K, class Eval>
double damped_newton(Eval&& eval, Eigen::Matrix<double, K, 1>& u, const NewtonLimits& limits) {
  using VecK = Eigen::Matrix<double, K, 1>;
  using MatK = Eigen::Matrix<double, K, K>;
  VecK F;
  MatK J;
  double r = eval(u, F, &J);
  for (int it = 0; it < limits.iterations && r > limits.target; ++it) {
    Eigen::FullPivLU<MatK> lu(J);
    if (!lu.isInvertible()) break;
    const VecK step = lu.solve(-F);
    if (!step.allFinite()) break;
    double lambda = 1.0;
    bool moved = false;
    for (int k = 0; k < limits.halvings; ++k, lambda *= 0.5) {
      const VecK un = u + lambda * step;
      VecK Fn;
      if (eval(un, Fn, static_cast<MatK*>(nullptr)) < r) {
        u = un;
        moved = true;
        break;
      }
    }
    if (!moved) break;
    if (u.minCoeff() < -1.0 || u.sum() > 2.0) break;  // far outside the element
    const double previous = r;
    r = eval(u, F, &J);
    if (limits.stall_after >= 0 && it >= limits.stall_after && r > 0.25 * previous) break;
  }
  return r;
}

}  // namespace voronoi
