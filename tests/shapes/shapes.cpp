// Building scenes and the primitive shapes (tests/shapes/shapes.h).
#include "shapes/shapes.h"

#include <cmath>
#include <numbers>
#include <utility>

namespace vorotet_shapes {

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
      V.push_back(c +
                  r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  }
  V.push_back(c + Vec3(0, 0, -r));
  const auto south = static_cast<std::uint32_t>(V.size() - 1);
  auto ring = [&](int i, int j) {
    return static_cast<std::uint32_t>(1 + (i - 1) * slices + (j % slices));
  };
  for (int j = 0; j < slices; ++j) T.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      T.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      T.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  for (int j = 0; j < slices; ++j)
    T.push_back({south, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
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

Scene torus(const std::string& name, double R, double r, int n, int m, const Vec3& centre,
            const Vec3& u, const Vec3& v) {
  const Vec3 w = u.cross(v);
  std::vector<Vec3> V;
  std::vector<Tri> T;
  auto idx = [&](int i, int j) { return std::uint32_t((i % n) * m + (j % m)); };
  for (int i = 0; i < n; ++i) {
    const double th = 2.0 * std::numbers::pi * double(i) / double(n);
    const Vec3 radial = std::cos(th) * u + std::sin(th) * v;
    for (int j = 0; j < m; ++j) {
      const double ph = 2.0 * std::numbers::pi * double(j) / double(m);
      V.push_back(centre + (R + r * std::cos(ph)) * radial + r * std::sin(ph) * w);
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      // (i, j) -> (i+1, j) -> (i+1, j+1) -> (i, j+1) is counter-clockwise seen from outside.
      T.push_back({idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)});
      T.push_back({idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)});
    }
  }
  return make_scene(std::move(V), std::move(T), name);
}

}  // namespace vorotet_shapes
