// The paper's inputs (tests/shapes/shapes.h; docs/voronoi.md, "Paper reproduction").
#include "shapes/shapes.h"

#include <cmath>
#include <numbers>
#include <utility>

namespace vorotet_shapes {

Scene cone_triangles() {
  std::vector<Vec3> V = {{0.0, 0.0, 1.0}};
  std::vector<Tri> T;
  const double heights[3][2] = {{-0.10, 0.15}, {0.05, -0.20}, {0.20, 0.00}};
  for (int i = 0; i < 3; ++i) {
    const double phi = 2 * std::numbers::pi * i / 3 + 0.1;
    const double a0 = phi - 0.8, a1 = phi + 0.8;  // 1.6 rad wide, 2.09 rad apart: gaps
    V.push_back({std::cos(a0), std::sin(a0), heights[i][0]});
    V.push_back({std::cos(a1), std::sin(a1), heights[i][1]});
    const auto b = static_cast<std::uint32_t>(V.size() - 2);
    T.push_back({0, b, b + 1});
  }
  return make_scene(std::move(V), std::move(T), "cone");
}

Scene cocircular_triangles() {
  std::vector<Vec3> V;
  std::vector<Tri> T;
  for (int i = 0; i < 4; ++i) {
    const double a = std::numbers::pi * i / 2;
    const Vec3 r(std::cos(a), std::sin(a), 0.0), t(-std::sin(a), std::cos(a), 0.0);
    const auto b = static_cast<std::uint32_t>(V.size());
    V.push_back(r);                                    // on the unit circle
    V.push_back(2.0 * r + 0.3 * t + Vec3(0, 0, 0.4));  // pointing outwards, tilted
    V.push_back(2.0 * r - 0.3 * t - Vec3(0, 0, 0.3));
    T.push_back({b, b + 1, b + 2});
  }
  return make_scene(std::move(V), std::move(T), "cocircular");
}

Scene cone3() {
  const double deg = std::numbers::pi / 180.0;
  std::vector<Vec3> V;
  std::vector<Tri> T;
  for (int k = 0; k < 3; ++k) {
    const double c = 120.0 * k * deg;
    const Vec3 top(0.1 * std::cos(c), 0.1 * std::sin(c), 0.9);
    const Vec3 a(std::cos(c - 50 * deg), std::sin(c - 50 * deg), 0.0);
    const Vec3 b(std::cos(c + 50 * deg), std::sin(c + 50 * deg), 0.0);
    const auto v0 = static_cast<std::uint32_t>(V.size());
    V.insert(V.end(), {a, b, top});
    T.push_back({v0, v0 + 1, v0 + 2});
  }
  return make_scene(std::move(V), std::move(T), "cone3");
}

Scene torus2032() {
  return torus("torus2032", 1.0, 0.35, 127, 8, Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY());
}

Scene linked_tori() {
  return combine(
      {torus("torus_a", 1.0, 0.3, 32, 12, Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()),
       torus("torus_b", 1.0, 0.3, 32, 12, Vec3(1.0, 0.0, 0.0), Vec3::UnitX(), Vec3::UnitZ())});
}

}  // namespace vorotet_shapes
