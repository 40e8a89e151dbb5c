// Mesh validators (mesh_validators.h). The only translation unit of tests/common that includes
// CGAL: exact predicates for degenerate faces and self-intersections.
#include "common/mesh_validators.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <tuple>

#include <Eigen/Geometry>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include "voronoi/detail/union_find.h"

namespace vorotet_test {

namespace {

using Vec3 = Eigen::Vector3d;
using Face = std::array<std::uint32_t, 3>;
using voronoi::UnionFind;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactPoint = EK::Point_3;

K::Point_3 to_cgal(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

bool valid_face(const SoupMesh& m, const Face& f) {
  return f[0] < m.vertices.size() && f[1] < m.vertices.size() && f[2] < m.vertices.size();
}
bool repeated(const Face& f) { return f[0] == f[1] || f[1] == f[2] || f[0] == f[2]; }


/// Components of the faces that are valid and have three distinct indices, joined through
/// shared vertices. component[f] = index (ordered by first face), or -1 for skipped faces.
struct Components {
  std::vector<int> of_face;
  std::vector<std::uint32_t> first_face;
  std::size_t count() const { return first_face.size(); }
};

Components components_of(const SoupMesh& m) {
  UnionFind uf(m.vertices.size());
  for (const Face& f : m.faces) {
    if (!valid_face(m, f) || repeated(f)) continue;
    uf.unite(f[0], f[1]);
    uf.unite(f[1], f[2]);
  }
  Components c;
  c.of_face.assign(m.faces.size(), -1);
  std::vector<int> id_of_root(m.vertices.size(), -1);
  for (std::uint32_t i = 0; i < m.faces.size(); ++i) {
    const Face& f = m.faces[i];
    if (!valid_face(m, f) || repeated(f)) continue;
    const std::uint32_t root = uf.find(f[0]);
    if (id_of_root[root] < 0) {
      id_of_root[root] = static_cast<int>(c.first_face.size());
      c.first_face.push_back(i);
    }
    c.of_face[i] = id_of_root[root];
  }
  return c;
}

/// Undirected edge uses: (lo, hi) vertex pair, the face, and whether the face runs lo -> hi.
struct EdgeUse {
  std::uint32_t lo, hi, face;
  std::uint8_t corner;  ///< the face corner where the edge starts (face[corner] -> face[corner+1])
  bool forward;
};

std::vector<EdgeUse> edge_uses(const SoupMesh& m) {
  std::vector<EdgeUse> e;
  e.reserve(3 * m.faces.size());
  for (std::uint32_t i = 0; i < m.faces.size(); ++i) {
    const Face& f = m.faces[i];
    if (!valid_face(m, f) || repeated(f)) continue;
    for (std::uint8_t k = 0; k < 3; ++k) {
      const std::uint32_t a = f[k], b = f[(k + 1) % 3];
      e.push_back({std::min(a, b), std::max(a, b), i, k, a < b});
    }
  }
  std::sort(e.begin(), e.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::tie(x.lo, x.hi, x.face, x.corner) < std::tie(y.lo, y.hi, y.face, y.corner);
  });
  return e;
}

/// Calls fn(begin, end) for each run of uses of one undirected edge.
template <class Fn>
void for_each_edge(const std::vector<EdgeUse>& e, Fn fn) {
  for (std::size_t i = 0; i < e.size();) {
    std::size_t j = i + 1;
    while (j < e.size() && e[j].lo == e[i].lo && e[j].hi == e[i].hi) ++j;
    fn(i, j);
    i = j;
  }
}

Vec3 face_cross(const SoupMesh& m, const Face& f) {
  const Vec3& a = m.vertices[f[0]];
  return (m.vertices[f[1]] - a).cross(m.vertices[f[2]] - a);
}

std::string face_str(const SoupMesh& m, std::uint32_t i) {
  std::ostringstream s;
  s << "face " << i;
  if (i < m.faces.size()) {
    const Face& f = m.faces[i];
    s << " (" << f[0] << " " << f[1] << " " << f[2] << ")";
  }
  return s.str();
}

std::string vec_str(const Vec3& p) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

void note(std::vector<std::string>& out, std::size_t& budget, const std::string& msg) {
  if (budget > 0) {
    out.push_back(msg);
    --budget;
  }
}

}  // namespace

// ------------------------------------------------------------------------------------------------

SoupMesh to_soup(const medial::TriMesh& mesh) {
  SoupMesh s;
  s.vertices.reserve(mesh.n_vertices());
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    const auto& p = mesh.point(OpenMesh::VertexHandle(static_cast<int>(i)));
    s.vertices.emplace_back(static_cast<double>(p[0]), static_cast<double>(p[1]),
                            static_cast<double>(p[2]));
  }
  s.faces.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    Face t{0, 0, 0};
    int k = 0;
    for (auto v : mesh.fv_range(f)) {
      if (k < 3) t[k] = static_cast<std::uint32_t>(v.idx());
      ++k;
    }
    s.faces.push_back(t);
  }
  return s;
}

SoupMesh to_soup(const voronoi::Scene& scene) { return {scene.vertices, scene.triangles}; }

double used_diagonal(const SoupMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const Face& f : mesh.faces) {
    if (!valid_face(mesh, f)) continue;
    for (auto v : f) box.extend(mesh.vertices[v]);
  }
  return box.isEmpty() ? 0.0 : box.diagonal().norm();
}

// ------------------------------------------------------------------------------------------------
// Topology

TopologyReport check_topology(const SoupMesh& m, std::size_t max_examples) {
  TopologyReport r;
  r.faces = m.faces.size();
  std::size_t budget_per_kind[8];
  std::fill(std::begin(budget_per_kind), std::end(budget_per_kind), max_examples);
  auto example = [&](int kind, const std::string& msg) {
    if (budget_per_kind[kind] > 0 && r.examples.size() < 8 * max_examples) {
      r.examples.push_back(msg);
      --budget_per_kind[kind];
    }
  };

  std::vector<char> used(m.vertices.size(), 0);
  double min_area = std::numeric_limits<double>::infinity();
  std::vector<std::array<std::uint32_t, 4>> keys;  // sorted corners + face
  for (std::uint32_t i = 0; i < m.faces.size(); ++i) {
    const Face& f = m.faces[i];
    if (!valid_face(m, f)) {
      ++r.invalid_faces;
      example(0, face_str(m, i) + ": index out of range");
      continue;
    }
    for (auto v : f) used[v] = 1;
    min_area = std::min(min_area, 0.5 * face_cross(m, f).norm());
    if (repeated(f)) {
      ++r.repeated_index_faces;
      ++r.degenerate_faces;
      example(1, face_str(m, i) + ": repeated vertex index");
      continue;
    }
    if (CGAL::collinear(to_cgal(m.vertices[f[0]]), to_cgal(m.vertices[f[1]]),
                        to_cgal(m.vertices[f[2]]))) {
      ++r.degenerate_faces;
      example(1, face_str(m, i) + ": zero area (collinear corners)");
    }
    Face s = f;
    std::sort(s.begin(), s.end());
    keys.push_back({s[0], s[1], s[2], i});
  }
  r.min_face_area = std::isfinite(min_area) ? min_area : 0.0;
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (keys[i][0] == keys[i - 1][0] && keys[i][1] == keys[i - 1][1] &&
        keys[i][2] == keys[i - 1][2]) {
      ++r.duplicate_faces;
      example(2, face_str(m, keys[i][3]) + ": same vertices as " + face_str(m, keys[i - 1][3]));
    }
  }
  for (char u : used) {
    if (u) ++r.used_vertices;
  }
  r.unused_vertices = m.vertices.size() - r.used_vertices;

  // Edges; corners around a vertex joined across each edge into fans.
  const std::vector<EdgeUse> uses = edge_uses(m);
  UnionFind corners(3 * m.faces.size());
  auto corner_at = [&](std::uint32_t face, std::uint32_t vertex) {
    const Face& f = m.faces[face];
    const std::uint32_t k = f[0] == vertex ? 0 : (f[1] == vertex ? 1 : 2);
    return 3 * face + k;
  };
  const Components comp = components_of(m);
  r.components.resize(comp.count());
  for (std::size_t c = 0; c < comp.count(); ++c) r.components[c].first_face = comp.first_face[c];
  for_each_edge(uses, [&](std::size_t b, std::size_t e) {
    ++r.edges;
    const EdgeUse& u = uses[b];
    ComponentTopology& ct = r.components[comp.of_face[u.face]];
    ++ct.edges;
    const std::size_t n = e - b;
    const std::string name = "edge " + std::to_string(u.lo) + "-" + std::to_string(u.hi);
    if (n == 1) {
      ++r.boundary_edges;
      ++ct.boundary_edges;
      example(3, "boundary " + name + " (" + face_str(m, u.face) + ")");
    } else if (n > 2) {
      ++r.nonmanifold_edges;
      example(4, "non-manifold " + name + ": " + std::to_string(n) + " faces");
    } else if (uses[b].forward == uses[b + 1].forward) {
      ++r.misoriented_edges;
      example(5, "misoriented " + name + ": " + face_str(m, uses[b].face) + " and " +
                     face_str(m, uses[b + 1].face) + " run it the same way");
    }
    for (std::size_t i = b + 1; i < e; ++i) {
      corners.unite(corner_at(uses[b].face, u.lo), corner_at(uses[i].face, u.lo));
      corners.unite(corner_at(uses[b].face, u.hi), corner_at(uses[i].face, u.hi));
    }
  });
  // Fans per vertex: distinct corner roots.
  std::vector<std::vector<std::uint32_t>> roots(m.vertices.size());
  for (std::uint32_t i = 0; i < m.faces.size(); ++i) {
    const Face& f = m.faces[i];
    if (!valid_face(m, f) || repeated(f)) continue;
    ++r.components[comp.of_face[i]].faces;
    for (std::uint32_t k = 0; k < 3; ++k) roots[f[k]].push_back(corners.find(3 * i + k));
  }
  for (std::uint32_t v = 0; v < roots.size(); ++v) {
    auto& rv = roots[v];
    if (rv.empty()) continue;
    // the vertex belongs to the component of any of its faces
    ++r.components[comp.of_face[rv.front() / 3]].vertices;
    std::sort(rv.begin(), rv.end());
    const auto fans = static_cast<std::size_t>(std::unique(rv.begin(), rv.end()) - rv.begin());
    if (fans > 1) {
      ++r.nonmanifold_vertices;
      example(6, "non-manifold vertex " + std::to_string(v) + " " + vec_str(m.vertices[v]) +
                     ": " + std::to_string(fans) + " fans");
    }
  }
  return r;
}

TopologyReport check_topology(const medial::TriMesh& mesh, std::size_t max_examples) {
  return check_topology(to_soup(mesh), max_examples);
}

std::string TopologyReport::summary() const {
  std::ostringstream s;
  s << faces << " faces, " << used_vertices << " vertices, " << edges << " edges, "
    << components.size() << " components (euler";
  for (const auto& c : components) s << " " << c.euler();
  s << "); boundary " << boundary_edges << ", non-manifold edges " << nonmanifold_edges
    << ", non-manifold vertices " << nonmanifold_vertices << ", misoriented " << misoriented_edges
    << ", degenerate " << degenerate_faces << ", duplicate " << duplicate_faces << ", invalid "
    << invalid_faces;
  for (const auto& e : examples) s << "\n  " << e;
  return s.str();
}

// ------------------------------------------------------------------------------------------------
// Self-intersections

namespace {

/// Do faces f and g of a soup meet anywhere but in what they share? Decided on what their
/// intersection is, computed exactly (Epeck constructions): empty when they share nothing, their
/// shared vertex, or their shared edge. Independent of the library's test (voronoi::
/// check_closed_mesh decides the same question with predicates, case by case).
bool soup_faces_intersect(const std::vector<ExactPoint>& P, const Face& f, const Face& g) {
  std::vector<std::uint32_t> shared;
  for (std::uint32_t a : f) {
    if (std::find(g.begin(), g.end(), a) != g.end()) shared.push_back(a);
  }
  if (shared.size() == 3) return true;  // the same triangle twice
  const auto x = CGAL::intersection(EK::Triangle_3(P[f[0]], P[f[1]], P[f[2]]),
                                    EK::Triangle_3(P[g[0]], P[g[1]], P[g[2]]));
  if (!x) return false;
  if (shared.empty()) return true;
  if (const auto* p = boost::get<ExactPoint>(&*x)) return shared.size() != 1 || *p != P[shared[0]];
  if (const auto* s = boost::get<EK::Segment_3>(&*x)) {
    if (shared.size() != 2) return true;
    const ExactPoint &a = P[shared[0]], &b = P[shared[1]];
    return !((s->source() == a && s->target() == b) || (s->source() == b && s->target() == a));
  }
  return true;  // a triangle or a polygon: the faces overlap in their plane
}

}  // namespace

SelfIntersectionReport check_self_intersections(const SoupMesh& m, bool force_soup,
                                                std::size_t max_examples) {
  SelfIntersectionReport r;
  std::vector<Point> P;
  P.reserve(m.vertices.size());
  for (const Vec3& v : m.vertices) P.push_back(to_cgal(v));
  std::vector<std::uint32_t> soup_index;  // of each valid face
  std::vector<std::array<std::size_t, 3>> polys;
  for (std::uint32_t i = 0; i < m.faces.size(); ++i) {
    const Face& f = m.faces[i];
    if (!valid_face(m, f)) continue;
    soup_index.push_back(i);
    polys.push_back({f[0], f[1], f[2]});
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> found;  // soup indices, degenerate (f, f)

  namespace PMP = CGAL::Polygon_mesh_processing;
  if (!force_soup && !polys.empty() && PMP::is_polygon_soup_a_polygon_mesh(polys)) {
    r.method = "surface_mesh";
    using SM = CGAL::Surface_mesh<Point>;
    SM sm;
    PMP::polygon_soup_to_polygon_mesh(P, polys, sm);
    // polygon_soup_to_polygon_mesh adds the faces in the order given: face k is polys[k].
    std::vector<std::pair<SM::Face_index, SM::Face_index>> out;
    if (sm.number_of_faces() == polys.size()) {
      PMP::self_intersections(sm, std::back_inserter(out));
      for (const auto& [a, b] : out) {
        found.emplace_back(soup_index[static_cast<std::size_t>(a)],
                           soup_index[static_cast<std::size_t>(b)]);
      }
    } else {
      r.method.clear();  // could not convert: fall through to the soup path
    }
  }
  if (r.method.empty()) {
    r.method = "soup";
    using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t,
                                                           CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;
    std::vector<Box> boxes;
    boxes.reserve(polys.size());
    for (std::size_t k = 0; k < polys.size(); ++k) {
      const auto& f = polys[k];
      if (CGAL::collinear(P[f[0]], P[f[1]], P[f[2]])) {
        found.emplace_back(soup_index[k], soup_index[k]);
      } else {
        boxes.emplace_back(P[f[0]].bbox() + P[f[1]].bbox() + P[f[2]].bbox(), soup_index[k]);
      }
    }
    std::vector<const Box*> ptr;
    ptr.reserve(boxes.size());
    for (const Box& b : boxes) ptr.push_back(&b);
    std::vector<ExactPoint> X;
    X.reserve(m.vertices.size());
    for (const Vec3& v : m.vertices) X.emplace_back(v.x(), v.y(), v.z());
    auto callback = [&](const Box* a, const Box* b) {
      const Face& f = m.faces[a->info()];
      const Face& g = m.faces[b->info()];
      if (soup_faces_intersect(X, f, g)) {
        found.emplace_back(std::min(a->info(), b->info()), std::max(a->info(), b->info()));
      }
    };
    CGAL::box_self_intersection_d(ptr.begin(), ptr.end(), callback);
  }
  std::size_t budget = max_examples;
  for (auto [a, b] : found) {
    if (a == b) {
      ++r.degenerate_faces;
      note(r.examples, budget, face_str(m, a) + ": degenerate (collinear)");
    } else {
      if (a > b) std::swap(a, b);
      ++r.intersecting_pairs;
      if (r.pairs.size() < max_examples) r.pairs.emplace_back(a, b);
      note(r.examples, budget, face_str(m, a) + " intersects " + face_str(m, b));
    }
  }
  std::sort(r.pairs.begin(), r.pairs.end());
  return r;
}

SelfIntersectionReport check_self_intersections(const medial::TriMesh& mesh,
                                                std::size_t max_examples) {
  return check_self_intersections(to_soup(mesh), false, max_examples);
}

// ------------------------------------------------------------------------------------------------
// Volume

VolumeReport check_volume(const SoupMesh& m) {
  VolumeReport r;
  const Components comp = components_of(m);
  Eigen::AlignedBox3d box;
  for (const Face& f : m.faces) {
    if (!valid_face(m, f)) continue;
    for (auto v : f) box.extend(m.vertices[v]);
  }
  if (box.isEmpty()) return r;
  const Vec3 c = box.center();
  r.component_volumes.assign(comp.count(), 0.0);
  for (std::uint32_t i = 0; i < m.faces.size(); ++i) {
    const Face& f = m.faces[i];
    if (!valid_face(m, f)) continue;
    const double v = (m.vertices[f[0]] - c).dot((m.vertices[f[1]] - c).cross(m.vertices[f[2]] - c)) / 6.0;
    r.volume += v;
    if (comp.of_face[i] >= 0) r.component_volumes[comp.of_face[i]] += v;
  }
  for (double v : r.component_volumes) {
    if (v > 0) ++r.positive_components;
    if (v < 0) ++r.negative_components;
  }
  return r;
}

VolumeReport check_volume(const medial::TriMesh& mesh) { return check_volume(to_soup(mesh)); }

// ------------------------------------------------------------------------------------------------
// Distance

DistanceReport check_distance(const SoupMesh& m, const DistanceFunction& d, double r, double L,
                              const DistanceOptions& options, std::size_t max_examples) {
  DistanceReport rep;
  rep.L = L;
  const double inv_L = 1.0 / L;
  const double tol = options.tol;
  std::size_t budget = max_examples;
  std::vector<char> used(m.vertices.size(), 0);
  for (const Face& f : m.faces) {
    if (!valid_face(m, f)) continue;
    for (auto v : f) used[v] = 1;
  }
  for (std::uint32_t v = 0; v < m.vertices.size(); ++v) {
    if (!used[v]) continue;
    ++rep.vertices;
    const double e = std::abs(d(m.vertices[v]) - r) * inv_L;
    if (!std::isfinite(e)) {
      ++rep.nonfinite;
      ++rep.vertices_over_tol;
      note(rep.examples, budget, "vertex " + std::to_string(v) + " " + vec_str(m.vertices[v]) + ": non-finite distance");
      continue;
    }
    if (e > rep.max_vertex_error) {
      rep.max_vertex_error = e;
      rep.worst_vertex = v;
    }
    if (e > tol) {
      ++rep.vertices_over_tol;
      if (rep.vertices_over_tol <= 2)
        note(rep.examples, budget, "vertex " + std::to_string(v) + " " + vec_str(m.vertices[v]) +
                                       ": |d - r| / L = " + std::to_string(e));
    }
  }
  const int n = std::max(1, options.grid);
  double sum = 0.0;
  std::size_t finite = 0;
  rep.min_sample_signed = std::numeric_limits<double>::infinity();
  rep.max_sample_signed = -std::numeric_limits<double>::infinity();
  auto sample = [&](std::uint32_t face, const Vec3& p, bool midpoint) {
    ++rep.samples;
    const double s = (d(p) - r) * inv_L;
    const double e = std::abs(s);
    if (!std::isfinite(e)) {
      ++rep.nonfinite;
      ++rep.samples_over_tol;
      note(rep.examples, budget, face_str(m, face) + " sample " + vec_str(p) + ": non-finite distance");
      return;
    }
    ++finite;
    sum += e;
    rep.min_sample_signed = std::min(rep.min_sample_signed, s);
    rep.max_sample_signed = std::max(rep.max_sample_signed, s);
    if (e > rep.max_sample_error) {
      rep.max_sample_error = e;
      rep.worst_face = face;
      rep.worst_sample = p;
    }
    if (midpoint) rep.max_midpoint_error = std::max(rep.max_midpoint_error, e);
    if (e > tol) {
      ++rep.samples_over_tol;
      if (rep.samples_over_tol <= 2)
        note(rep.examples, budget, face_str(m, face) + " sample " + vec_str(p) +
                                       ": |d - r| / L = " + std::to_string(e));
    }
  };
  for (std::uint32_t i = 0; i < m.faces.size(); ++i) {
    const Face& f = m.faces[i];
    if (!valid_face(m, f)) continue;
    const Vec3 &a = m.vertices[f[0]], &b = m.vertices[f[1]], &c = m.vertices[f[2]];
    for (int x = 0; x <= n; ++x) {
      for (int y = 0; x + y <= n; ++y) {
        const int z = n - x - y;
        sample(i, (double(x) / n) * a + (double(y) / n) * b + (double(z) / n) * c, false);
      }
    }
    sample(i, 0.5 * (a + b), true);
    sample(i, 0.5 * (b + c), true);
    sample(i, 0.5 * (c + a), true);
  }
  if (finite > 0) {
    rep.mean_sample_error = sum / static_cast<double>(finite);
  } else {
    rep.min_sample_signed = rep.max_sample_signed = 0.0;
  }
  return rep;
}

DistanceReport check_distance(const medial::TriMesh& mesh, const DistanceFunction& d, double r,
                              double L, const DistanceOptions& options,
                              std::size_t max_examples) {
  return check_distance(to_soup(mesh), d, r, L, options, max_examples);
}

// ------------------------------------------------------------------------------------------------
// Plane normals

namespace {
double angle_deg(const Vec3& a, const Vec3& b) {  // a, b non-zero
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}
}  // namespace

PlaneNormalReport check_plane_normals(const SoupMesh& m, const std::vector<ExpectedPlane>& planes,
                                      double tol, std::size_t max_examples) {
  PlaneNormalReport r;
  r.planes.resize(planes.size());
  std::vector<Vec3> un(planes.size());
  std::vector<double> ub(planes.size());
  for (std::size_t p = 0; p < planes.size(); ++p) {
    const double len = planes[p].normal.norm();
    un[p] = planes[p].normal / len;
    ub[p] = planes[p].offset / len;
  }
  std::vector<std::pair<double, std::uint32_t>> worst;  // (angle, face)
  for (std::uint32_t i = 0; i < m.faces.size(); ++i) {
    const Face& f = m.faces[i];
    if (!valid_face(m, f)) continue;
    const Vec3 cr = face_cross(m, f);
    if (cr.norm() == 0.0 || !std::isfinite(cr.norm())) {
      ++r.degenerate_faces;
      continue;
    }
    const Vec3 nf = cr.normalized();
    const Vec3 c = (m.vertices[f[0]] + m.vertices[f[1]] + m.vertices[f[2]]) / 3.0;
    int best = -1;
    double best_angle = 0.0;
    for (std::size_t p = 0; p < planes.size(); ++p) {
      if (std::abs(un[p].dot(c) - ub[p]) > tol) continue;
      const double a = angle_deg(nf, un[p]);
      if (best < 0 || a < best_angle) {
        best = static_cast<int>(p);
        best_angle = a;
      }
    }
    if (best < 0) {
      ++r.unmatched_faces;
      continue;
    }
    ++r.matched_faces;
    PlaneNormalStats& s = r.planes[best];
    ++s.faces;
    s.area += 0.5 * cr.norm();
    if (best_angle > s.max_angle_deg || s.faces == 1) {
      s.max_angle_deg = std::max(s.max_angle_deg, best_angle);
      s.worst_face = i;
    }
    r.max_angle_deg = std::max(r.max_angle_deg, best_angle);
    worst.emplace_back(best_angle, i);
  }
  std::partial_sort(worst.begin(), worst.begin() + std::min(max_examples, worst.size()),
                    worst.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t k = 0; k < std::min(max_examples, worst.size()); ++k) {
    if (worst[k].first == 0.0) break;
    r.examples.push_back(face_str(m, worst[k].second) + ": " + std::to_string(worst[k].first) +
                         " degrees off its plane");
  }
  return r;
}

PlaneNormalReport check_plane_normals(const medial::TriMesh& mesh,
                                      const std::vector<ExpectedPlane>& planes, double tol,
                                      std::size_t max_examples) {
  return check_plane_normals(to_soup(mesh), planes, tol, max_examples);
}

// ------------------------------------------------------------------------------------------------
// Dihedral angles

DihedralReport check_dihedral_angles(const SoupMesh& m, double threshold_deg) {
  DihedralReport r;
  const std::vector<EdgeUse> uses = edge_uses(m);
  for_each_edge(uses, [&](std::size_t b, std::size_t e) {
    if (e - b != 2) return;
    const Face& f = m.faces[uses[b].face];
    const Face& g = m.faces[uses[b + 1].face];
    const Vec3 nf = face_cross(m, f), ng = face_cross(m, g);
    if (nf.norm() == 0.0 || ng.norm() == 0.0) return;
    const double a = angle_deg(nf, ng);
    const std::array<std::uint32_t, 2> edge{uses[b].lo, uses[b].hi};
    if (a > r.max_angle_deg) {
      r.max_angle_deg = a;
      r.worst_edge = edge;
    }
    if (a > threshold_deg) {
      ++r.sharp_edges;
      r.sharp.push_back(edge);
      // the corner of g off the edge, against f's plane
      const std::uint32_t o = g[(uses[b + 1].corner + 2) % 3];
      const double side = nf.dot(m.vertices[o] - m.vertices[edge[0]]);
      if (side > 0) {
        ++r.concave_sharp_edges;
      } else {
        ++r.convex_sharp_edges;
      }
    }
  });
  return r;
}

DihedralReport check_dihedral_angles(const medial::TriMesh& mesh, double threshold_deg) {
  return check_dihedral_angles(to_soup(mesh), threshold_deg);
}

}  // namespace vorotet_test
