// vorotet-mesh's TetGen meshes (apps/mesh/, docs/MESHING.md) of offset shells, checked against
// independent answers: the shell's volume in closed form (a cube's inward shell) and by the
// divergence theorem over the shell's own triangles, the boundary against the shell mesh
// triangle by triangle, its vertices' distances to the part by brute force, and the measures
// of tets whose angles are known.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <vector>

#include "medial/offset.h"
#include "quality.h"
#include "shapes/shapes.h"
#include "shell_surface.h"
#include "tetmesh.h"

namespace {

using voronoi::Vec3;
using vorotet_mesh::TetMesh;

/// The corners of face f, in its order.
std::array<Vec3, 3> corners_of(const medial::TriMesh& m, medial::TriMesh::FaceHandle f) {
  std::array<Vec3, 3> p;
  int k = 0;
  for (auto h : m.fv_range(f)) {
    const auto& q = m.point(h);
    p[k++] = Vec3(q[0], q[1], q[2]);
  }
  return p;
}

/// The volume a closed oriented triangle mesh encloses (divergence theorem).
double enclosed_volume(const medial::TriMesh& m) {
  double v = 0.0;
  for (auto f : m.faces()) {
    const std::array<Vec3, 3> p = corners_of(m, f);
    v += p[0].dot(p[1].cross(p[2])) / 6.0;
  }
  return v;
}

using Corners = std::array<std::array<double, 3>, 3>;

/// A triangle by its corners' coordinates, rotated so the smallest corner comes first (the
/// same triangle with the same orientation gives the same key).
Corners key(std::array<Vec3, 3> p) {
  Corners c;
  for (int k = 0; k < 3; ++k) c[k] = {p[k].x(), p[k].y(), p[k].z()};
  std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
  return c;
}

std::multiset<Corners> triangles_of(const medial::TriMesh& m) {
  std::multiset<Corners> out;
  for (auto f : m.faces()) {
    const std::array<Vec3, 3> p = corners_of(m, f);
    out.insert(key(p));
  }
  return out;
}

std::multiset<Corners> boundary_of(const TetMesh& t) {
  std::multiset<Corners> out;
  for (const auto& b : t.boundary)
    out.insert(key({t.points[b[0]], t.points[b[1]], t.points[b[2]]}));
  return out;
}

/// The distance from p to the surface of the unit cube [0, 1]^3, in closed form.
double distance_to_unit_cube(const Vec3& p) {
  const Vec3 q = (p - Vec3(0.5, 0.5, 0.5)).cwiseAbs() - Vec3(0.5, 0.5, 0.5);
  if (q.maxCoeff() <= 0.0) return -q.maxCoeff();  // inside: to the nearest face
  return q.cwiseMax(0.0).norm();
}

/// Every boundary vertex on the cube or at distance t from it (within 1e-9 L).
void expect_on_cube_or_offset(const TetMesh& m, double t) {
  const double L = std::sqrt(3.0);
  std::set<std::uint32_t> on_boundary;
  for (const auto& b : m.boundary) on_boundary.insert(b.begin(), b.end());
  ASSERT_FALSE(on_boundary.empty());
  for (std::uint32_t i : on_boundary) {
    const double d = distance_to_unit_cube(m.points[i]);
    EXPECT_LE(std::min(d, std::abs(d - t)), 1e-9 * L) << i;
  }
}

struct Meshed {
  medial::OffsetResult shell;
  TetMesh tets;
  voronoi::Error error;
};

Meshed mesh_shell(const voronoi::Scene& part, double t, medial::ShellSide side,
                  const vorotet_mesh::TetgenOptions& options = {}) {
  Meshed m;
  m.shell = medial::shell(part, t, {}, side);
  EXPECT_TRUE(m.shell.error.ok()) << m.shell.error.describe();
  m.error = vorotet_mesh::tetrahedralize(m.shell.mesh, options, m.tets);
  return m;
}

/// Every tet positively oriented, not flat; returns the sum of their volumes.
double checked_volume(const TetMesh& t) {
  double v = 0.0;
  for (const auto& c : t.tets) {
    const auto s =
        vorotet_mesh::tet_shape(t.points[c[0]], t.points[c[1]], t.points[c[2]], t.points[c[3]]);
    EXPECT_GT(s.volume, 0.0);
    EXPECT_GT(s.min_dihedral, 0.0);
    v += s.volume;
  }
  return v;
}

// A unit cube's inward shell at 0.1: its inward offset is the cube [0.1, 0.9]^3, so the tets
// fill 1 - 0.8^3 = 0.488, and the boundary is the shell mesh's triangles as given (-Y), every
// vertex on the cube or exactly 0.1 inside it.
TEST(TetMesh, CubeInwardShellHasItsVolumeAndBoundary) {
  const auto cube = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Meshed m = mesh_shell(cube, 0.1, medial::ShellSide::kInward);
  ASSERT_TRUE(m.error.ok()) << m.error.describe();
  EXPECT_NEAR(checked_volume(m.tets), 1.0 - 0.8 * 0.8 * 0.8, 1e-9 * 0.488);
  EXPECT_NEAR(checked_volume(m.tets), enclosed_volume(m.shell.mesh), 1e-9 * 0.488);
  EXPECT_EQ(boundary_of(m.tets), triangles_of(m.shell.mesh));
  expect_on_cube_or_offset(m.tets, 0.1);
  for (std::int32_t r : m.tets.region) EXPECT_EQ(r, 1);
}

// The cube's shell with its boundary refined for TetGen (edges at most the thickness, new
// vertices on the cube or projected onto the exact offset): the same volume, the boundary still
// the refined shell's triangles, every boundary vertex at 0 or t, and tets better shaped than
// over the unrefined boundary (whose faces are the cube's and the inner cube's 12 triangles).
TEST(TetMesh, RefinedSurfaceKeepsTheShellAndImprovesTheTets) {
  const auto cube = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Meshed plain = mesh_shell(cube, 0.1, medial::ShellSide::kInward);
  ASSERT_TRUE(plain.error.ok()) << plain.error.describe();
  medial::TriMesh boundary = plain.shell.mesh;
  const auto s = vorotet_mesh::refine_shell_surface(boundary, cube, 0.1, 0.1);
  EXPECT_GT(s.splits, 0u);
  EXPECT_EQ(s.inexact, 0u);
  TetMesh tets;
  const voronoi::Error e = vorotet_mesh::tetrahedralize(boundary, {}, tets);
  ASSERT_TRUE(e.ok()) << e.describe();
  EXPECT_NEAR(checked_volume(tets), 0.488, 1e-9 * 0.488);
  EXPECT_EQ(boundary_of(tets), triangles_of(boundary));
  expect_on_cube_or_offset(tets, 0.1);
  const auto before = vorotet_mesh::mesh_quality(plain.tets);
  const auto after = vorotet_mesh::mesh_quality(tets);
  EXPECT_LT(after.share_radius_edge_over_2, before.share_radius_edge_over_2);
  EXPECT_LT(after.share_dihedral_under_10, before.share_dihedral_under_10);
}

// Outward (a coating): the part's inside is dropped, the tets fill the offset solid less the
// cube. Against the shell mesh's volume to 1e-9, and against Steiner's formula for the exact
// offset, 1 + 6 t + 3 pi t^2 + 4/3 pi t^3, within the offset's tolerance times its area.
TEST(TetMesh, CubeOutwardShellDropsThePart) {
  const auto cube = vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const double t = 0.2, pi = std::numbers::pi;
  const Meshed m = mesh_shell(cube, t, medial::ShellSide::kOutward);
  ASSERT_TRUE(m.error.ok()) << m.error.describe();
  const double v = checked_volume(m.tets);
  EXPECT_NEAR(v, enclosed_volume(m.shell.mesh), 1e-9 * v);
  const double exact = 6 * t + 3 * pi * t * t + 4.0 / 3.0 * pi * t * t * t;
  const double area = 6 + 6 * pi * t + 4 * pi * t * t;  // the offset surface's
  EXPECT_NEAR(v, exact, area * 1e-3 * std::sqrt(3.0));
  EXPECT_EQ(boundary_of(m.tets), triangles_of(m.shell.mesh));
  expect_on_cube_or_offset(m.tets, t);
}

// A self-intersecting boundary (two boxes overlapping, given as one surface): TetGen fails,
// which it does by crashing after its error (it frees its memory twice); the child process
// keeps that out of ours and the call returns an error naming TetGen.
TEST(TetMesh, TetgenFailureIsAnErrorNotACrash) {
  medial::TriMesh m;
  for (const auto& box : {vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1)),
                          vorotet_shapes::box(Vec3(0.5, 0.5, 0.5), Vec3(1.5, 1.5, 1.5))}) {
    std::vector<medial::TriMesh::VertexHandle> vh;
    for (const Vec3& p : box.vertices) vh.push_back(m.add_vertex({p.x(), p.y(), p.z()}));
    for (const auto& t : box.triangles) m.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
  }
  TetMesh out;
  const voronoi::Error e = vorotet_mesh::tetrahedralize(m, {}, out);
  EXPECT_FALSE(e.ok());
  EXPECT_NE(e.message.find("TetGen failed"), std::string::npos) << e.message;
  EXPECT_TRUE(out.tets.empty());
}

// The measures against tets whose angles are known: the regular tet (dihedral acos(1/3) =
// 70.53 deg everywhere, radius-edge sqrt(6)/4) and the corner tet (0, e1, e2, e3): three right
// dihedral angles at the origin, acos(1/sqrt(3)) = 54.74 deg at the others, circumradius
// sqrt(3)/2 over the shortest edge 1.
TEST(TetMesh, ShapeMeasuresOfKnownTets) {
  const auto reg =
      vorotet_mesh::tet_shape(Vec3(1, 1, 1), Vec3(-1, 1, -1), Vec3(1, -1, -1), Vec3(-1, -1, 1));
  const double deg = 180.0 / std::numbers::pi;
  EXPECT_NEAR(reg.min_dihedral, std::acos(1.0 / 3.0) * deg, 1e-9);
  EXPECT_NEAR(reg.max_dihedral, std::acos(1.0 / 3.0) * deg, 1e-9);
  EXPECT_NEAR(reg.radius_edge, std::sqrt(6.0) / 4.0, 1e-12);
  EXPECT_NEAR(reg.volume, 8.0 / 3.0, 1e-12);
  const auto corner =
      vorotet_mesh::tet_shape(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1));
  EXPECT_NEAR(corner.max_dihedral, 90.0, 1e-9);
  EXPECT_NEAR(corner.min_dihedral, std::acos(1.0 / std::sqrt(3.0)) * deg, 1e-9);
  EXPECT_NEAR(corner.radius_edge, std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_NEAR(corner.volume, 1.0 / 6.0, 1e-15);
}

}  // namespace
