#include "common/fixtures.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <numbers>

namespace vorotet_test {

Scene make_scene(std::vector<Vec3> vertices, std::vector<Tri> triangles, const std::string& name) {
  Scene s;
  s.files = {name + ".generated"};
  s.vertices = std::move(vertices);
  s.triangles = std::move(triangles);
  s.objects = {{name, 0, 0, static_cast<std::uint32_t>(s.triangles.size())}};
  s.triangle_object.assign(s.triangles.size(), 0);
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    s.triangle_source.push_back({0, static_cast<std::int64_t>(t), 0});
  }
  return s;
}

Scene combine(const std::vector<Scene>& parts) {
  Scene out;
  for (const Scene& p : parts) {
    const auto voff = static_cast<std::uint32_t>(out.vertices.size());
    const auto toff = static_cast<std::uint32_t>(out.triangles.size());
    const auto ooff = static_cast<std::uint32_t>(out.objects.size());
    const auto foff = static_cast<std::uint32_t>(out.files.size());
    out.files.insert(out.files.end(), p.files.begin(), p.files.end());
    out.vertices.insert(out.vertices.end(), p.vertices.begin(), p.vertices.end());
    for (Tri t : p.triangles) out.triangles.push_back({t[0] + voff, t[1] + voff, t[2] + voff});
    for (auto o : p.triangle_object) out.triangle_object.push_back(o + ooff);
    for (auto src : p.triangle_source) {
      src.file += foff;
      out.triangle_source.push_back(src);
    }
    for (auto o : p.objects) {
      o.first_triangle += toff;
      o.file += foff;
      out.objects.push_back(o);
    }
  }
  return out;
}

Scene box(const Vec3& lo, const Vec3& hi) { return subdivided_box(lo, hi, 1); }

Scene subdivided_box(const Vec3& lo, const Vec3& hi, int n) {
  std::vector<Vec3> V;
  std::vector<Tri> T;
  // Each face: fixed axis k at side lo/hi; (u, v) axes chosen so that u x v points outward.
  auto index = [&](const Vec3& p) -> std::uint32_t {
    for (std::uint32_t i = 0; i < V.size(); ++i) {
      if (V[i] == p) return i;
    }
    V.push_back(p);
    return static_cast<std::uint32_t>(V.size() - 1);
  };
  for (int k = 0; k < 3; ++k) {
    for (int side = 0; side < 2; ++side) {
      int u = (k + 1) % 3, v = (k + 2) % 3;
      if (side == 0) std::swap(u, v);  // outward normal -e_k
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          auto P = [&](int a, int b) {
            Vec3 p;
            p[k] = side ? hi[k] : lo[k];
            p[u] = lo[u] + (hi[u] - lo[u]) * a / n;
            p[v] = lo[v] + (hi[v] - lo[v]) * b / n;
            return index(p);
          };
          const auto a = P(i, j), b = P(i + 1, j), c = P(i + 1, j + 1), d = P(i, j + 1);
          T.push_back({a, b, c});
          T.push_back({a, c, d});
        }
      }
    }
  }
  return make_scene(std::move(V), std::move(T), "box");
}

Scene tetrahedron() {
  std::vector<Vec3> V = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  std::vector<Tri> T = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return make_scene(std::move(V), std::move(T), "tetrahedron");
}

Scene uv_sphere(const Vec3& c, double r, int stacks, int slices) {
  std::vector<Vec3> V;
  std::vector<Tri> T;
  V.push_back(c + Vec3(0, 0, r));
  for (int i = 1; i < stacks; ++i) {
    const double th = std::numbers::pi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double ph = 2 * std::numbers::pi * j / slices;
      V.push_back(c + r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                               std::cos(th)));
    }
  }
  V.push_back(c + Vec3(0, 0, -r));
  const auto south = static_cast<std::uint32_t>(V.size() - 1);
  auto ring = [&](int i, int j) { return static_cast<std::uint32_t>(1 + (i - 1) * slices + (j % slices)); };
  for (int j = 0; j < slices; ++j) T.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      T.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      T.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  for (int j = 0; j < slices; ++j) T.push_back({south, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
  return make_scene(std::move(V), std::move(T), "sphere");
}

Scene pipe_elbow(double bend, double outer, double inner, int along, int around) {
  std::vector<Vec3> V;
  std::vector<Tri> T;
  for (double r : {outer, inner}) {
    for (int i = 0; i <= along; ++i) {
      const double a = 0.5 * std::numbers::pi * i / along;
      const Vec3 radial(std::cos(a), std::sin(a), 0.0);
      for (int j = 0; j < around; ++j) {
        const double b = 2 * std::numbers::pi * j / around;
        V.push_back(bend * radial + r * (std::cos(b) * radial + Vec3(0, 0, std::sin(b))));
      }
    }
  }
  auto id = [&](int wall, int i, int j) {
    return static_cast<std::uint32_t>((wall * (along + 1) + i) * around + j % around);
  };
  for (int i = 0; i < along; ++i) {
    for (int j = 0; j < around; ++j) {
      T.push_back({id(0, i, j), id(0, i + 1, j), id(0, i + 1, j + 1)});  // outer wall, outward
      T.push_back({id(0, i, j), id(0, i + 1, j + 1), id(0, i, j + 1)});
      T.push_back({id(1, i, j), id(1, i + 1, j + 1), id(1, i + 1, j)});  // inner wall, inward
      T.push_back({id(1, i, j), id(1, i, j + 1), id(1, i + 1, j + 1)});
    }
  }
  for (int j = 0; j < around; ++j) {  // the two annular ends
    T.push_back({id(0, 0, j), id(0, 0, j + 1), id(1, 0, j + 1)});
    T.push_back({id(0, 0, j), id(1, 0, j + 1), id(1, 0, j)});
    T.push_back({id(0, along, j), id(1, along, j + 1), id(0, along, j + 1)});
    T.push_back({id(0, along, j), id(1, along, j), id(1, along, j + 1)});
  }
  return make_scene(std::move(V), std::move(T), "elbow");
}

Scene open_grid(int n, double size) {
  std::vector<Vec3> V;
  std::vector<Tri> T;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) V.push_back({size * i / n, size * j / n, 0.0});
  }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      T.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      T.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return make_scene(std::move(V), std::move(T), "grid");
}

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

std::vector<Vec3> random_points(const Scene& s, std::size_t n, double margin, std::mt19937_64& rng) {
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
  out.push_back({"slivers", make_scene({{0, 0, 0}, {10, 0, 0}, {5, 1e-6, 0}, {5, -1e-6, 1e-7},
                                        {0, 0, 1}, {10, 0.001, 1}},
                                       {{0, 1, 2}, {1, 0, 3}, {4, 5, 2}})});
  // Coplanar and touching triangles (a flat split square plus one touching at a vertex).
  out.push_back({"coplanar", make_scene({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 2, 0},
                                         {2, 1, 0}},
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
    out.push_back({"flat-fan", make_scene(V, T)});
  }
  out.push_back({"open-grid", vorotet_test::open_grid(4, 1.0)});
  out.push_back({"interpenetrating", vorotet_test::combine(
                                         {vorotet_test::box(Vec3(0, 0, 0), Vec3(2, 2, 2)),
                                          vorotet_test::uv_sphere(Vec3(2, 2, 2), 1.0, 6, 10)})});
  out.push_back({"large-coordinates",
                 vorotet_test::uv_sphere(Vec3(1e7, -3e7, 2e7), 0.05, 6, 10)});
  out.push_back({"box", vorotet_test::subdivided_box(Vec3(0, 0, 0), Vec3(1, 2, 3), 2)});
  return out;
}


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
    V.push_back(r);                                         // on the unit circle
    V.push_back(2.0 * r + 0.3 * t + Vec3(0, 0, 0.4));       // pointing outwards, tilted
    V.push_back(2.0 * r - 0.3 * t - Vec3(0, 0, 0.3));
    T.push_back({b, b + 1, b + 2});
  }
  return make_scene(std::move(V), std::move(T), "cocircular");
}

}  // namespace vorotet_test
