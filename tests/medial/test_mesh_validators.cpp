// The mesh validators of tests/common/mesh_validators.h against shapes with known answers:
// cubes closed / flipped / holed / touching / overlapping / nested, a UV sphere against its
// analytic distance (vertex error 0, face-sample error = the chord sagitta), face normals on a
// cube's planes (exact, rotated, perturbed), dihedral angles, and the medial::TriMesh overloads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "common/fixtures.h"
#include "common/mesh_validators.h"
#include "shapes/shapes.h"

using vorotet_test::SoupMesh;
using Vec3 = Eigen::Vector3d;
using Face = std::array<std::uint32_t, 3>;

namespace {

SoupMesh cube(const Vec3& lo, const Vec3& hi) {
  return vorotet_test::to_soup(vorotet_shapes::box(lo, hi));
}

/// Concatenation without welding (each part keeps its own vertices).
SoupMesh concat(const SoupMesh& a, const SoupMesh& b) {
  SoupMesh m = a;
  const auto off = static_cast<std::uint32_t>(a.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (Face f : b.faces) m.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  return m;
}

/// Merges vertices at identical positions.
SoupMesh weld(const SoupMesh& in) {
  std::map<std::array<double, 3>, std::uint32_t> index;
  std::vector<std::uint32_t> map(in.vertices.size());
  SoupMesh m;
  for (std::size_t i = 0; i < in.vertices.size(); ++i) {
    const Vec3& p = in.vertices[i];
    auto [it, fresh] = index.try_emplace({p.x(), p.y(), p.z()}, static_cast<std::uint32_t>(m.vertices.size()));
    if (fresh) m.vertices.push_back(p);
    map[i] = it->second;
  }
  for (Face f : in.faces) m.faces.push_back({map[f[0]], map[f[1]], map[f[2]]});
  return m;
}

SoupMesh flipped(SoupMesh m) {
  for (Face& f : m.faces) std::swap(f[1], f[2]);
  return m;
}

medial::TriMesh to_trimesh(const SoupMesh& s) {
  medial::TriMesh m;
  std::vector<OpenMesh::VertexHandle> h;
  for (const Vec3& p : s.vertices) h.push_back(m.add_vertex(medial::TriMesh::Point(p.x(), p.y(), p.z())));
  for (Face f : s.faces) m.add_face(h[f[0]], h[f[1]], h[f[2]]);
  return m;
}

std::vector<vorotet_test::ExpectedPlane> box_planes(const Vec3& lo, const Vec3& hi) {
  std::vector<vorotet_test::ExpectedPlane> p;
  for (int k = 0; k < 3; ++k) {
    p.push_back({-Vec3::Unit(k), -lo[k]});
    p.push_back({Vec3::Unit(k), hi[k]});
  }
  return p;
}

const Vec3 kLo(0, 0, 0), kHi(1, 2, 3);  // volume 6

}  // namespace

// ------------------------------------------------------------------------------------------------
// Topology, self-intersections, volume

TEST(MeshValidators, ClosedCube) {
  const SoupMesh m = cube(kLo, kHi);
  ASSERT_EQ(m.faces.size(), 12u);
  const auto t = vorotet_test::check_topology(m);
  EXPECT_TRUE(t.closed()) << t.summary();
  EXPECT_TRUE(t.manifold()) << t.summary();
  EXPECT_TRUE(t.oriented()) << t.summary();
  EXPECT_TRUE(t.valid_closed_manifold()) << t.summary();
  EXPECT_EQ(t.used_vertices, 8u);
  EXPECT_EQ(t.edges, 18u);
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.degenerate_faces, 0u);
  EXPECT_EQ(t.duplicate_faces, 0u);
  ASSERT_EQ(t.components.size(), 1u);
  EXPECT_EQ(t.components[0].euler(), 2);
  EXPECT_EQ(t.components[0].faces, 12u);
  EXPECT_TRUE(t.examples.empty()) << t.summary();
  EXPECT_DOUBLE_EQ(t.min_face_area, 1.0);  // the 1 x 2 faces' halves

  const auto v = vorotet_test::check_volume(m);
  EXPECT_NEAR(v.volume, 6.0, 1e-14);
  ASSERT_EQ(v.component_volumes.size(), 1u);
  EXPECT_NEAR(v.component_volumes[0], 6.0, 1e-14);
  EXPECT_EQ(v.positive_components, 1u);
  EXPECT_EQ(v.negative_components, 0u);
  // Inside-out: the same volume, negated.
  EXPECT_NEAR(vorotet_test::check_volume(flipped(m)).volume, -6.0, 1e-14);

  const auto si = vorotet_test::check_self_intersections(m);
  EXPECT_EQ(si.method, "surface_mesh");
  EXPECT_EQ(si.intersecting_pairs, 0u);
  EXPECT_EQ(si.degenerate_faces, 0u);
  EXPECT_TRUE(si.ok());
  EXPECT_EQ(vorotet_test::check_self_intersections(m, /*force_soup=*/true).intersecting_pairs, 0u);
}

TEST(MeshValidators, CubeWithOneFaceFlipped) {
  SoupMesh m = cube(kLo, kHi);
  std::swap(m.faces[4][1], m.faces[4][2]);
  const auto t = vorotet_test::check_topology(m);
  EXPECT_TRUE(t.closed()) << t.summary();
  EXPECT_TRUE(t.manifold()) << t.summary();
  EXPECT_FALSE(t.oriented());
  EXPECT_EQ(t.misoriented_edges, 3u) << t.summary();  // the flipped face's three edges
  EXPECT_FALSE(t.examples.empty());
  // Not a polygon mesh for CGAL any more: the soup path, still no intersection.
  const auto si = vorotet_test::check_self_intersections(m);
  EXPECT_EQ(si.method, "soup");
  EXPECT_EQ(si.intersecting_pairs, 0u);
  // The flipped triangle counts negatively: 6 - 2 * (its cone volume from the bbox centre).
  const Vec3 c = 0.5 * (kLo + kHi);
  const Face f = m.faces[4];
  const double cone = (m.vertices[f[0]] - c).dot((m.vertices[f[1]] - c).cross(m.vertices[f[2]] - c)) / 6.0;
  EXPECT_NEAR(vorotet_test::check_volume(m).volume, 6.0 + 2.0 * cone, 1e-14);
  EXPECT_LT(cone, 0.0);
}

TEST(MeshValidators, CubeWithOneFaceRemoved) {
  SoupMesh m = cube(kLo, kHi);
  m.faces.erase(m.faces.begin() + 7);
  const auto t = vorotet_test::check_topology(m);
  EXPECT_FALSE(t.closed());
  EXPECT_EQ(t.boundary_edges, 3u) << t.summary();
  EXPECT_TRUE(t.manifold()) << t.summary();  // a disk at every boundary vertex
  EXPECT_TRUE(t.oriented());
  ASSERT_EQ(t.components.size(), 1u);
  EXPECT_EQ(t.components[0].boundary_edges, 3u);
  EXPECT_EQ(t.components[0].euler(), 1);  // 8 - 18 + 11: a disk
}

TEST(MeshValidators, TwoCubesSharingOnlyAVertex) {
  const SoupMesh m = weld(concat(cube(Vec3(0, 0, 0), Vec3(1, 1, 1)), cube(Vec3(1, 1, 1), Vec3(2, 2, 2))));
  ASSERT_EQ(m.vertices.size(), 15u);
  const auto t = vorotet_test::check_topology(m);
  EXPECT_TRUE(t.closed()) << t.summary();  // every edge still used exactly twice
  EXPECT_EQ(t.nonmanifold_edges, 0u);
  EXPECT_EQ(t.nonmanifold_vertices, 1u) << t.summary();
  EXPECT_FALSE(t.manifold());
  EXPECT_TRUE(t.oriented());
  ASSERT_EQ(t.components.size(), 1u);      // joined through the shared vertex
  EXPECT_EQ(t.components[0].euler(), 3);   // 15 - 36 + 24
  // CGAL refuses the soup as a polygon mesh (non-manifold vertex): the soup path, which knows the
  // vertex is shared, finds no intersection.
  const auto si = vorotet_test::check_self_intersections(m);
  EXPECT_EQ(si.method, "soup");
  EXPECT_EQ(si.intersecting_pairs, 0u) << (si.examples.empty() ? "" : si.examples[0]);
  // Unwelded, the touching corners are distinct vertices at one point: an intersection.
  const SoupMesh apart = concat(cube(Vec3(0, 0, 0), Vec3(1, 1, 1)), cube(Vec3(1, 1, 1), Vec3(2, 2, 2)));
  const auto sa = vorotet_test::check_self_intersections(apart);
  EXPECT_EQ(sa.method, "surface_mesh");
  EXPECT_GT(sa.intersecting_pairs, 0u);
  EXPECT_EQ(vorotet_test::check_self_intersections(apart, true).intersecting_pairs, sa.intersecting_pairs);
}

TEST(MeshValidators, NonManifoldEdge) {
  // Three triangles on one edge (a "book"), plus a duplicate face.
  SoupMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {2, 0, 1}};
  const auto t = vorotet_test::check_topology(m);
  EXPECT_EQ(t.nonmanifold_edges, 1u) << t.summary();
  EXPECT_EQ(t.duplicate_faces, 1u) << t.summary();
  EXPECT_FALSE(t.manifold());
  EXPECT_FALSE(t.closed());
}

TEST(MeshValidators, DegenerateAndInvalidFaces) {
  SoupMesh m = cube(kLo, kHi);
  const auto n = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back(Vec3(0.5, 0, 0));
  m.vertices.push_back(Vec3(0.7, 0, 0));
  m.vertices.push_back(Vec3(0.9, 0, 0));
  m.faces.push_back({n, n + 1, n + 2});   // collinear: zero area
  m.faces.push_back({2, 2, 3});           // repeated index
  m.faces.push_back({0, 1, 99});          // out of range
  const auto t = vorotet_test::check_topology(m);
  EXPECT_EQ(t.degenerate_faces, 2u) << t.summary();
  EXPECT_EQ(t.repeated_index_faces, 1u);
  EXPECT_EQ(t.invalid_faces, 1u);
  EXPECT_EQ(t.min_face_area, 0.0);
  EXPECT_FALSE(t.valid_closed_manifold());
  const auto si = vorotet_test::check_self_intersections(m);
  EXPECT_EQ(si.method, "soup");
  EXPECT_EQ(si.degenerate_faces, 2u);  // collinear + repeated
  EXPECT_FALSE(si.ok());
}

TEST(MeshValidators, TwoOverlappingCubes) {
  const SoupMesh m = concat(cube(Vec3(0, 0, 0), Vec3(1, 1, 1)), cube(Vec3(0.5, 0.4, 0.3), Vec3(1.5, 1.4, 1.3)));
  const auto si = vorotet_test::check_self_intersections(m);
  EXPECT_EQ(si.method, "surface_mesh");
  EXPECT_GT(si.intersecting_pairs, 0u);
  EXPECT_FALSE(si.ok());
  EXPECT_FALSE(si.pairs.empty());
  // Every reported pair has one face from each cube (each cube alone is clean).
  for (auto [a, b] : si.pairs) EXPECT_TRUE(a < 12 && b >= 12) << a << " " << b;
  // The soup path (same predicates, soup indices) agrees pair for pair.
  const auto ss = vorotet_test::check_self_intersections(m, true, 1000);
  const auto sm = vorotet_test::check_self_intersections(m, false, 1000);
  EXPECT_EQ(ss.method, "soup");
  EXPECT_EQ(ss.intersecting_pairs, sm.intersecting_pairs);
  EXPECT_EQ(ss.pairs, sm.pairs);
  // Moved apart: none.
  const SoupMesh apart = concat(cube(Vec3(0, 0, 0), Vec3(1, 1, 1)), cube(Vec3(1.1, 0.4, 0.3), Vec3(2, 1.4, 1.3)));
  EXPECT_EQ(vorotet_test::check_self_intersections(apart).intersecting_pairs, 0u);
  const auto t = vorotet_test::check_topology(m);
  EXPECT_EQ(t.components.size(), 2u);  // topology alone cannot see the overlap
  EXPECT_TRUE(t.valid_closed_manifold());
}

TEST(MeshValidators, SoupPairCases) {
  // Known answers for each case of the soup path: crossing, sharing a vertex, sharing an edge.
  auto pairs = [](std::vector<Vec3> v, std::vector<Face> f) {
    SoupMesh m{std::move(v), std::move(f)};
    return vorotet_test::check_self_intersections(m, true).intersecting_pairs;
  };
  // Two triangles piercing each other (no shared index).
  EXPECT_EQ(pairs({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {1.5, 1.5, 1}},
                  {{0, 1, 2}, {3, 4, 5}}), 1u);
  // The same, moved apart.
  EXPECT_EQ(pairs({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {5.5, 0.5, -1}, {5.5, 0.5, 1}, {6.5, 1.5, 1}},
                  {{0, 1, 2}, {3, 4, 5}}), 0u);
  // Sharing vertex 0 only, meeting only there.
  EXPECT_EQ(pairs({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0.5}}, {{0, 1, 2}, {0, 3, 4}}), 0u);
  // Sharing vertex 0, the second crossing the first's interior.
  EXPECT_EQ(pairs({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}}, {{0, 1, 2}, {0, 3, 4}}), 1u);
  // Sharing an edge, coplanar, on opposite sides (a flat quad): none.
  EXPECT_EQ(pairs({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, -1, 0}}, {{0, 1, 2}, {1, 0, 3}}), 0u);
  // Sharing an edge, coplanar, folded onto the same side: overlap.
  EXPECT_EQ(pairs({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1, 2}, {1, 0, 3}}), 1u);
  // Sharing an edge at a dihedral angle: none.
  EXPECT_EQ(pairs({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 1}}, {{0, 1, 2}, {1, 0, 3}}), 0u);
}

TEST(MeshValidators, CubeWithInnerReversedCube) {
  const SoupMesh m = concat(cube(Vec3(0, 0, 0), Vec3(3, 3, 3)), flipped(cube(Vec3(1, 1, 1), Vec3(2, 2, 2))));
  const auto t = vorotet_test::check_topology(m);
  EXPECT_TRUE(t.valid_closed_manifold()) << t.summary();
  ASSERT_EQ(t.components.size(), 2u);
  EXPECT_EQ(t.components[0].euler(), 2);
  EXPECT_EQ(t.components[1].euler(), 2);
  EXPECT_EQ(t.components[0].first_face, 0u);
  EXPECT_EQ(t.components[1].first_face, 12u);
  const auto v = vorotet_test::check_volume(m);
  EXPECT_NEAR(v.volume, 26.0, 1e-13);
  ASSERT_EQ(v.component_volumes.size(), 2u);
  EXPECT_NEAR(v.component_volumes[0], 27.0, 1e-13);
  EXPECT_NEAR(v.component_volumes[1], -1.0, 1e-13);
  EXPECT_EQ(v.positive_components, 1u);
  EXPECT_EQ(v.negative_components, 1u);
  EXPECT_EQ(vorotet_test::check_self_intersections(m).intersecting_pairs, 0u);
  // The void's edges are concave seen from the solid, the outer cube's convex.
  const auto d = vorotet_test::check_dihedral_angles(m, 45.0);
  EXPECT_EQ(d.sharp_edges, 24u);
  EXPECT_EQ(d.convex_sharp_edges, 12u);
  EXPECT_EQ(d.concave_sharp_edges, 12u);
  EXPECT_NEAR(d.max_angle_deg, 90.0, 1e-12);
}

TEST(MeshValidators, TriMeshOverloads) {
  const SoupMesh s = concat(cube(Vec3(0, 0, 0), Vec3(3, 3, 3)), flipped(cube(Vec3(1, 1, 1), Vec3(2, 2, 2))));
  const medial::TriMesh m = to_trimesh(s);
  ASSERT_EQ(m.n_faces(), 24u);
  const SoupMesh back = vorotet_test::to_soup(m);
  EXPECT_EQ(back.faces.size(), 24u);
  const auto t = vorotet_test::check_topology(m);
  EXPECT_TRUE(t.valid_closed_manifold()) << t.summary();
  EXPECT_EQ(t.components.size(), 2u);
  EXPECT_NEAR(vorotet_test::check_volume(m).volume, 26.0, 1e-13);
  const auto si = vorotet_test::check_self_intersections(m);
  EXPECT_EQ(si.method, "surface_mesh");
  EXPECT_EQ(si.intersecting_pairs, 0u);
  EXPECT_EQ(vorotet_test::check_dihedral_angles(m, 45.0).sharp_edges, 24u);
  const auto p = vorotet_test::check_plane_normals(m, box_planes(Vec3(0, 0, 0), Vec3(3, 3, 3)), 1e-9);
  EXPECT_EQ(p.matched_faces, 12u);
  EXPECT_EQ(p.unmatched_faces, 12u);  // the void's faces lie on none of the outer planes
}

// ------------------------------------------------------------------------------------------------
// Distance error

TEST(MeshValidators, SphereDistanceSagitta) {
  const Vec3 c(0.3, -0.2, 0.1);
  const double R = 1.5;
  const SoupMesh m = vorotet_test::to_soup(vorotet_shapes::uv_sphere(c, R, 9, 14));
  const double L = 2 * R;
  auto d = [&](const Vec3& p) { return (p - c).norm() - R; };
  // The independent answer: for a point sum w_i v_i (sum w = 1) of a triangle inscribed in the
  // sphere, |p - c|^2 = R^2 - sum_{i<j} w_i w_j l_ij^2 (l_ij its edge lengths), so its depth is
  // R - sqrt(R^2 - sum w_i w_j l_ij^2); at an edge midpoint this is the chord's sagitta.
  auto depth = [&](const Face& f, double w0, double w1, double w2) {
    const Vec3 &a = m.vertices[f[0]], &b = m.vertices[f[1]], &q = m.vertices[f[2]];
    const double s = w0 * w1 * (a - b).squaredNorm() + w1 * w2 * (b - q).squaredNorm() +
                     w0 * w2 * (a - q).squaredNorm();
    return R - std::sqrt(R * R - s);
  };
  double chord = 0.0, grid3 = 0.0;
  for (const Face& f : m.faces) {
    chord = std::max({chord, depth(f, 0.5, 0.5, 0), depth(f, 0, 0.5, 0.5), depth(f, 0.5, 0, 0.5)});
    for (int x = 0; x <= 3; ++x) {
      for (int y = 0; x + y <= 3; ++y) grid3 = std::max(grid3, depth(f, x / 3.0, y / 3.0, (3 - x - y) / 3.0));
    }
  }
  grid3 = std::max(grid3, chord);
  ASSERT_GT(chord, 1e-3 * L);  // a coarse sphere: the sagitta is far above the tolerances below

  vorotet_test::DistanceOptions o;
  o.grid = 1;  // corners and edge midpoints only: the error is the largest chord sagitta
  const auto e1 = vorotet_test::check_distance(m, d, 0.0, L, o);
  EXPECT_LE(e1.max_vertex_error, 1e-15);
  EXPECT_NEAR(e1.max_sample_error, chord / L, 1e-9);
  EXPECT_NEAR(e1.max_midpoint_error, chord / L, 1e-9);
  EXPECT_EQ(e1.samples, m.faces.size() * 6);
  EXPECT_EQ(e1.vertices, m.vertices.size());

  const auto e3 = vorotet_test::check_distance(m, d, 0.0, L);  // default: 10-point grid + midpoints
  EXPECT_LE(e3.max_vertex_error, 1e-15);
  EXPECT_NEAR(e3.max_sample_error, grid3 / L, 1e-9);
  EXPECT_NEAR(e3.max_midpoint_error, chord / L, 1e-9);
  // On this UV sphere the deepest samples are midpoints of the quads' diagonals (near-right
  // triangles: the hypotenuse midpoint is the circumcentre).
  EXPECT_NEAR(e3.max_sample_error, e1.max_sample_error, 1e-15);
  EXPECT_EQ(e3.samples, m.faces.size() * 13);
  EXPECT_LE(e3.max_sample_signed, 1e-15);  // chords inside: d - r <= 0
  EXPECT_NEAR(e3.min_sample_signed, -grid3 / L, 1e-9);
  EXPECT_EQ(e3.vertices_over_tol, 0u);
  EXPECT_GT(e3.samples_over_tol, 0u);
  EXPECT_FALSE(e3.examples.empty());
  // The worst sample is where the report says it is.
  EXPECT_NEAR(std::abs(d(e3.worst_sample)) / L, e3.max_sample_error, 1e-15);

  // A target r: the same mesh against the sphere of radius R - r.
  auto d2 = [&](const Vec3& p) { return (p - c).norm() - (R - 0.25); };
  EXPECT_NEAR(vorotet_test::check_distance(m, d2, 0.25, L).max_sample_error, grid3 / L, 1e-9);

  // One vertex pushed out by 1e-6 L shows up at that vertex and is counted.
  SoupMesh moved = m;
  moved.vertices[5] = c + (moved.vertices[5] - c) * (1 + 1e-6 * L / R);
  const auto ev = vorotet_test::check_distance(moved, d, 0.0, L);
  EXPECT_NEAR(ev.max_vertex_error, 1e-6, 1e-12);
  EXPECT_EQ(ev.worst_vertex, 5u);
  EXPECT_EQ(ev.vertices_over_tol, 1u);

  // NaN distances are counted, never hidden in a maximum.
  auto dnan = [&](const Vec3& p) { return p.z() > c.z() + 1.4 ? std::nan("") : d(p); };
  const auto en = vorotet_test::check_distance(m, dnan, 0.0, L);
  EXPECT_GT(en.nonfinite, 0u);
  EXPECT_GT(en.vertices_over_tol, 0u);
}

TEST(MeshValidators, OctahedronDistanceCentroid) {
  // An octahedron inscribed in the sphere of radius R: the deepest point of each face is its
  // centroid (at R / sqrt 3, a sample of the 10-point grid), of each edge its midpoint (R / sqrt 2).
  const double R = 2.0, L = 2 * R;
  SoupMesh m;
  m.vertices = {{R, 0, 0}, {-R, 0, 0}, {0, R, 0}, {0, -R, 0}, {0, 0, R}, {0, 0, -R}};
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  const auto t = vorotet_test::check_topology(m);
  ASSERT_TRUE(t.valid_closed_manifold()) << t.summary();
  EXPECT_NEAR(vorotet_test::check_volume(m).volume, 4.0 / 3.0 * R * R * R, 1e-14);
  auto d = [&](const Vec3& p) { return p.norm() - R; };
  const auto e3 = vorotet_test::check_distance(m, d, 0.0, L);
  EXPECT_NEAR(e3.max_sample_error, (1 - 1 / std::sqrt(3.0)) * R / L, 1e-12);
  EXPECT_NEAR(e3.max_midpoint_error, (1 - 1 / std::sqrt(2.0)) * R / L, 1e-12);
  EXPECT_NEAR(e3.worst_sample.norm(), R / std::sqrt(3.0), 1e-12);
  vorotet_test::DistanceOptions o;
  o.grid = 1;
  EXPECT_NEAR(vorotet_test::check_distance(m, d, 0.0, L, o).max_sample_error,
              (1 - 1 / std::sqrt(2.0)) * R / L, 1e-12);
  o.grid = 2;  // (1/2, 1/2, 0)-type points only: midpoints again
  EXPECT_NEAR(vorotet_test::check_distance(m, d, 0.0, L, o).max_sample_error,
              (1 - 1 / std::sqrt(2.0)) * R / L, 1e-12);
}

// ------------------------------------------------------------------------------------------------
// Face normals on expected planes, dihedral angles

TEST(MeshValidators, CubePlaneNormals) {
  const SoupMesh m = cube(kLo, kHi);
  const auto planes = box_planes(kLo, kHi);
  const auto r = vorotet_test::check_plane_normals(m, planes, 1e-9);
  EXPECT_EQ(r.matched_faces, 12u);
  EXPECT_EQ(r.unmatched_faces, 0u);
  EXPECT_EQ(r.max_angle_deg, 0.0);
  ASSERT_EQ(r.planes.size(), 6u);
  const double areas[3] = {6.0, 3.0, 2.0};  // faces normal to x, y, z
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(r.planes[k].faces, 2u) << k;
    EXPECT_NEAR(r.planes[k].area, areas[k / 2], 1e-14) << k;
  }
  EXPECT_TRUE(r.examples.empty());

  // One face flipped: 180 degrees on its plane.
  SoupMesh f = m;
  std::swap(f.faces[0][1], f.faces[0][2]);
  EXPECT_NEAR(vorotet_test::check_plane_normals(f, planes, 1e-9).max_angle_deg, 180.0, 1e-12);

  const auto d = vorotet_test::check_dihedral_angles(m, 45.0);
  EXPECT_EQ(d.sharp_edges, 12u);
  EXPECT_EQ(d.convex_sharp_edges, 12u);
  EXPECT_EQ(d.concave_sharp_edges, 0u);
  EXPECT_NEAR(d.max_angle_deg, 90.0, 1e-12);
  EXPECT_EQ(vorotet_test::check_dihedral_angles(m, 90.5).sharp_edges, 0u);
}

TEST(MeshValidators, RotatedCubePlaneNormals) {
  // Rotated by alpha about z (around its centre): the four side faces are alpha off, top and
  // bottom exact.
  const double alpha = 2.0 * std::numbers::pi / 180.0;
  SoupMesh m = cube(kLo, kHi);
  const Vec3 c = 0.5 * (kLo + kHi);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(alpha, Vec3::UnitZ()).toRotationMatrix();
  for (Vec3& p : m.vertices) p = c + rot * (p - c);
  const auto r = vorotet_test::check_plane_normals(m, box_planes(kLo, kHi), 0.1);
  EXPECT_EQ(r.matched_faces, 12u);
  EXPECT_NEAR(r.max_angle_deg, 2.0, 1e-9);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(r.planes[k].max_angle_deg, 2.0, 1e-9) << k;
  for (int k = 4; k < 6; ++k) EXPECT_NEAR(r.planes[k].max_angle_deg, 0.0, 1e-9) << k;
  EXPECT_FALSE(r.examples.empty());
  // With a tight tolerance the side faces' centroids are off their planes: unmatched.
  const auto tight = vorotet_test::check_plane_normals(m, box_planes(kLo, kHi), 1e-6);
  EXPECT_EQ(tight.unmatched_faces, 8u);
  EXPECT_EQ(tight.matched_faces, 4u);
}

TEST(MeshValidators, PerturbedCubePlaneNormals) {
  SoupMesh m = cube(kLo, kHi);
  std::uint32_t corner = 0;
  for (std::uint32_t i = 0; i < m.vertices.size(); ++i) {
    if (m.vertices[i] == kHi) corner = i;
  }
  ASSERT_EQ(m.vertices[corner], kHi);
  m.vertices[corner] += Vec3(0.0, 0.0, 0.05);
  const auto r = vorotet_test::check_plane_normals(m, box_planes(kLo, kHi), 0.1);
  EXPECT_EQ(r.matched_faces, 12u);
  EXPECT_GT(r.max_angle_deg, 0.5);
  EXPECT_LT(r.max_angle_deg, 5.0);
  // The worst face is one of the faces at the moved corner.
  const auto& w = m.faces[std::max_element(r.planes.begin(), r.planes.end(), [](const auto& a, const auto& b) {
                            return a.max_angle_deg < b.max_angle_deg;
                          })->worst_face];
  EXPECT_TRUE(w[0] == corner || w[1] == corner || w[2] == corner);
  // The bottom face (z = 0) does not touch the corner: exact.
  EXPECT_EQ(r.planes[4].max_angle_deg, 0.0);
  // Still 12 sharp edges; a face diagonal at the corner now bends a little (not flat, not sharp).
  const auto d = vorotet_test::check_dihedral_angles(m, 45.0);
  EXPECT_EQ(d.sharp_edges, 12u);
  EXPECT_EQ(vorotet_test::check_dihedral_angles(cube(kLo, kHi), 0.0).sharp_edges, 12u);
  EXPECT_GT(vorotet_test::check_dihedral_angles(m, 0.0).sharp_edges, 12u);
}
