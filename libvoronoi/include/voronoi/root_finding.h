// Bracketed root finding shared by the polygonizers (Voronoi sheets, offsets).
#pragma once

#include <cmath>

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

}  // namespace voronoi
