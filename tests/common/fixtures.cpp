#include "common/fixtures.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "shapes/shapes.h"

namespace vorotet_test {

using voronoi::Tri;

std::vector<std::string> demo_meshes(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const auto& n : names) {
    const std::string path = std::string(VOROTET_DATA) + "/cgal/" + n + ".off";
    if (std::filesystem::exists(path)) out.push_back(path);
  }
  return out;
}

std::uint64_t seed_for(const std::string& test_name, std::uint64_t fallback) {
  std::uint64_t seed = fallback;
  if (const char* s = std::getenv("VOROTET_SEED")) seed = std::strtoull(s, nullptr, 10);
  std::cout << "[seed] " << test_name << " VOROTET_SEED=" << seed << std::endl;
  return seed;
}

std::vector<Vec3> random_points(const Scene& s, std::size_t n, double margin,
                                std::mt19937_64& rng) {
  const auto b = s.bbox();
  const double pad = margin * s.diagonal();
  const Vec3 lo = b.min() - Vec3::Constant(pad), hi = b.max() + Vec3::Constant(pad);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> pts(n);
  for (auto& p : pts) {
    for (int k = 0; k < 3; ++k) p[k] = lo[k] + (hi[k] - lo[k]) * u(rng);
  }
  return pts;
}

std::vector<std::pair<std::string, Scene>> property_shapes() {
  std::vector<std::pair<std::string, Scene>> out;
  // Thin slivers: long needle triangles nearly collinear.
  out.push_back(
      {"slivers",
       vorotet_shapes::make_scene(
           {{0, 0, 0}, {10, 0, 0}, {5, 1e-6, 0}, {5, -1e-6, 1e-7}, {0, 0, 1}, {10, 0.001, 1}},
           {{0, 1, 2}, {1, 0, 3}, {4, 5, 2}})});
  // Coplanar and touching triangles (a flat split square plus one touching at a vertex).
  out.push_back({"coplanar", vorotet_shapes::make_scene(
                                 {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 2, 0}, {2, 1, 0}},
                                 {{0, 1, 2}, {0, 2, 3}, {2, 5, 4}})});
  // Nearly flat fan around a centre vertex.
  {
    std::vector<Vec3> V{{0, 0, 0}};
    std::vector<Tri> T;
    for (int i = 0; i < 12; ++i) {
      const double a = 2 * M_PI * i / 12;
      V.push_back({std::cos(a), std::sin(a), 1e-4 * (i % 2)});
    }
    for (std::uint32_t i = 0; i < 12; ++i) T.push_back({0, 1 + i, 1 + (i + 1) % 12});
    out.push_back({"flat-fan", vorotet_shapes::make_scene(V, T)});
  }
  out.push_back({"open-grid", vorotet_shapes::open_grid(4, 1.0)});
  out.push_back({"interpenetrating",
                 vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(2, 2, 2)),
                                          vorotet_shapes::uv_sphere(Vec3(2, 2, 2), 1.0, 6, 10)})});
  out.push_back(
      {"large-coordinates", vorotet_shapes::uv_sphere(Vec3(1e7, -3e7, 2e7), 0.05, 6, 10)});
  out.push_back({"box", vorotet_shapes::subdivided_box(Vec3(0, 0, 0), Vec3(1, 2, 3), 2)});
  return out;
}

}  // namespace vorotet_test
