// What every leaf of an offset needs: the sites, the crease relation, the target distance and
// the side test. Internal to the offsets.
#pragma once

#include <cmath>
#include <span>

#include "offset/pieces.h"
#include "voronoi/defects.h"
#include "voronoi/polygonize.h"
#include "voronoi/winding_number.h"

namespace medial::detail {

/// What every leaf needs: the sites, the crease relation, the target and the side test.
class Context {
 public:
  Context(const SiteSet& sites, const voronoi::PairFilter& creases, double r, bool tube,
          voronoi::SignMethod method, const voronoi::WindingNumber* wn, bool wn_integer, double L)
      : sites(sites),
        creases(creases),
        r(r),
        R(std::abs(r)),
        tube(tube),
        method(method),
        wn(wn),
        wn_integer(wn_integer),
        tol(1e-11 * L),
        snap(1e-10 * L) {}

  const SiteSet& sites;
  const voronoi::PairFilter& creases;
  const double r, R;
  const bool tube;
  const voronoi::SignMethod method;
  const voronoi::WindingNumber* wn;
  /// The winding number is an integer off the surface (closed, consistently oriented input),
  /// so it is constant along any segment that misses the surface.
  const bool wn_integer;
  const double tol;   ///< residual of an accepted solve
  const double snap;  ///< a crease point this close to a root is that root

  /// Side of x (-1 inside the solid), given its nearest site.
  int side(const Vec3& x, SiteId site, const Vec3& closest, double sq) const {
    if (tube || sq == 0.0) return 1;
    if (method == voronoi::SignMethod::kPseudonormal) {
      return (x - closest).dot(sites.pseudonormal(site)) >= 0.0 ? 1 : -1;
    }
    return wn->inside(x) ? -1 : 1;
  }
  int side(const Corner& c) const { return side(c.position, c.site, c.closest, c.sq_distance); }
  /// The same, where points of known side may answer first: when the balls around x and a
  /// point v, radii their distances to the input, cover the segment (|x - v| < d(x) + d(v)),
  /// the segment misses the input, and the winding number of a closed, consistently oriented
  /// input (an integer off the surface) is constant along it, so the answer is the exact one.
  /// Other inputs' winding numbers may cross 1/2 off the surface: there the nearby corner's side
  /// could differ from x's and differ between the cells that share x, so x is always asked.
  /// Only with the winding number (a pseudonormal costs less than this test).
  int side(const Vec3& x, SiteId site, const Vec3& closest, double sq,
           std::span<const Vert> known) const {
    if (wn != nullptr && wn_integer && !tube && sq > 0.0) {
      const double d = std::sqrt(sq);
      for (const Vert& v : known) {
        if ((x - v.x).norm() + tol < d + v.side * (v.f + r)) return v.side;
      }
    }
    return side(x, site, closest, sq);
  }

  bool crease_pair(SiteId a, SiteId b) const {
    return a != b && a != voronoi::kNoSite && b != voronoi::kNoSite && creases.keep(a, b);
  }
};

}  // namespace medial::detail
