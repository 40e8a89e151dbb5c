// vorotet.load, info, nearest, distance_field: each does what its `vorotet` subcommand does
// (apps/vorotet/cmd_*.cpp), with arrays instead of files.
#include <algorithm>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "voronoi/defects.h"
#include "voronoi/distance_field.h"
#include "voronoi/nearest.h"
#include "voronoi/orient.h"
#include "voronoi/read_scene.h"
#include "voronoi/sites.h"

namespace vorotet_python {
namespace {

using voronoi::ReadResult;
using voronoi::Scene;

py::list load(py::object path, double weld_tolerance) {
  std::vector<std::string> paths;
  if (py::isinstance<py::list>(path) || py::isinstance<py::tuple>(path)) {
    for (py::handle p : path) paths.push_back(py::str(py::module_::import("os").attr("fspath")(p)));
  } else {
    paths.push_back(py::str(py::module_::import("os").attr("fspath")(path)));
  }
  voronoi::ReadOptions options;
  options.weld_tolerance = weld_tolerance;
  ReadResult r;
  {
    py::gil_scoped_release release;
    r = voronoi::read_scene(paths, options);
  }
  check(r.error);
  // Each object's vertices (those its triangles use, in scene order) and its local triangles.
  const Scene& s = r.scene;
  py::list out;
  std::vector<std::int64_t> local(s.vertices.size(), -1);
  for (const voronoi::Object& o : s.objects) {
    const std::span<const voronoi::Tri> tris(s.triangles.data() + o.first_triangle,
                                             o.triangle_count);
    std::vector<std::uint32_t> used;
    for (const voronoi::Tri& t : tris) used.insert(used.end(), t.begin(), t.end());
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    std::vector<voronoi::Vec3> V;
    for (std::uint32_t v : used) {
      local[v] = static_cast<std::int64_t>(V.size());
      V.push_back(s.vertices[v]);
    }
    std::vector<voronoi::Tri> F;
    for (const voronoi::Tri& t : tris) {
      F.push_back({static_cast<std::uint32_t>(local[t[0]]), static_cast<std::uint32_t>(local[t[1]]),
                   static_cast<std::uint32_t>(local[t[2]])});
    }
    out.append(py::make_tuple(points_array(V), triangles_array(F), o.name));
  }
  return out;
}

py::dict topology_dict(const voronoi::Topology& t) {
  py::dict d;
  d["boundary_edges"] = t.boundary_edges;
  d["non_manifold_edges"] = t.non_manifold_edges;
  d["non_manifold_vertices"] = t.non_manifold_vertices;
  d["inconsistent_edges"] = t.inconsistent_edges;
  d["components"] = t.components;
  d["closed"] = t.closed();
  d["manifold"] = t.manifold();
  d["consistently_oriented"] = t.consistently_oriented();
  return d;
}

py::list vec_list(const voronoi::Vec3& p) {
  py::list l;
  for (int k = 0; k < 3; ++k) l.append(p[k]);
  return l;
}

// The keys of `vorotet info --json`, less the file names.
py::object info(ReadResult rr, bool self_intersections) {
  const Scene& s = rr.scene;
  voronoi::DefectOptions opt;
  opt.check_self_intersections = self_intersections;
  std::optional<voronoi::SiteSet> sites;
  voronoi::DefectReport d;
  {
    py::gil_scoped_release release;
    sites.emplace(s);
    d = voronoi::analyze_defects(s, *sites, opt);
  }
  py::dict out;
  out["vertices"] = s.vertices.size();
  out["triangles"] = s.triangles.size();
  py::dict site_counts;
  site_counts["vertices"] = sites->num_vertices();
  site_counts["edges"] = sites->num_edges();
  site_counts["faces"] = sites->num_faces();
  out["sites"] = site_counts;
  out["bbox_min"] = vec_list(s.bbox().min());
  out["bbox_max"] = vec_list(s.bbox().max());
  out["diagonal"] = s.diagonal();
  py::dict read;
  read["raw_vertices"] = rr.stats.raw_vertices;
  read["raw_faces"] = rr.stats.raw_faces;
  read["welded_vertices"] = rr.stats.welded_vertices;
  read["unreferenced_vertices"] = rr.stats.unreferenced_vertices;
  read["polygons_triangulated"] = rr.stats.polygons_triangulated;
  out["read"] = read;
  py::dict defects = topology_dict(d.scene);
  defects["degenerate_faces"] = d.degenerate_faces;
  defects["duplicate_faces"] = d.duplicate_faces;
  defects["self_intersections_checked"] = d.self_intersections_checked;
  defects["self_intersecting_pairs"] = d.self_intersecting_pairs;
  py::list pairs;
  for (const auto& [a, b] : d.intersecting_triangles) pairs.append(py::make_tuple(a, b));
  defects["intersecting_triangles"] = pairs;
  defects["sign_method"] = std::string(voronoi::to_string(d.sign_method));
  out["defects"] = defects;
  py::list objects;
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    py::dict obj = topology_dict(d.objects[o]);
    obj["name"] = s.objects[o].name;
    obj["triangles"] = s.objects[o].triangle_count;
    objects.append(obj);
  }
  out["objects"] = objects;
  return out;
}

// Closed solids whose faces are not all oriented alike oriented first, as the CLI's signed
// queries do (load_oriented_scene), so that signs take the pseudonormal path.
Scene oriented(Scene scene) {
  voronoi::OrientResult o = voronoi::orient_solids(scene);
  check(o.error);
  return o.flipped_triangles > 0 ? std::move(o.scene) : std::move(scene);
}

py::object nearest(ReadResult rr, py::object points, bool signed_distance, bool grid, int threads) {
  const std::vector<voronoi::Vec3> p = points_of(points, "points");
  voronoi::NearestOptions options;
  options.use_grid = grid;
  options.threads = threads;
  check(voronoi::check_options(options));
  std::vector<voronoi::Nearest> answers;
  {
    py::gil_scoped_release release;
    const Scene scene = oriented(std::move(rr.scene));
    const voronoi::SiteSet sites(scene);
    const voronoi::DefectReport defects = voronoi::analyze_defects(scene, sites);
    const voronoi::NearestQuery query(sites, defects.sign_method, options);
    answers = query.nearest(p);
  }
  const auto n = static_cast<py::ssize_t>(answers.size());
  py::array_t<double> distance(n);
  py::array_t<std::int64_t> triangle(n);
  std::vector<voronoi::Vec3> closest;
  py::list kinds;
  for (py::ssize_t i = 0; i < n; ++i) {
    const voronoi::Nearest& a = answers[i];
    distance.mutable_data()[i] = signed_distance ? a.signed_distance : a.distance;
    triangle.mutable_data()[i] = a.triangle;
    closest.push_back(a.closest);
    kinds.append(std::string(voronoi::to_string(a.kind)));
  }
  const py::object kind = py::module_::import("numpy").attr("array")(kinds, "U6");
  return py::make_tuple(distance, points_array(closest), kind, triangle);
}

py::object distance_field(ReadResult rr, int resolution, double spacing, double margin,
                          bool signed_field, double band, bool closest_site, int threads) {
  if ((resolution > 0) == (spacing > 0.0)) {
    bad_argument("distance_field", "give exactly one of resolution (>= 2) or spacing (> 0)");
  }
  voronoi::DistanceFieldResult r;
  {
    py::gil_scoped_release release;
    const Scene scene = oriented(std::move(rr.scene));
    const voronoi::SiteSet sites(scene);
    voronoi::DistanceFieldOptions opt;
    opt.grid = voronoi::grid_for(scene, resolution, spacing, margin);
    if (opt.grid.size() == 0) {
      check(voronoi::make_error(voronoi::Status::kInvalidArgument,
                                "bad grid: resolution must be >= 2, spacing > 0, margin >= 0, "
                                "and at most 2^20 samples per axis"));
    }
    opt.signed_field = signed_field;
    opt.band = band;
    opt.closest_site = closest_site;
    opt.threads = threads;
    if (signed_field) opt.sign = voronoi::analyze_defects(scene, sites).sign_method;
    opt.progress = interruptible();
    r = voronoi::distance_field(scene, sites, opt);
  }
  rethrow_interrupt(r.error);
  check(r.error);
  const std::vector<py::ssize_t> shape{r.grid.dims[0], r.grid.dims[1], r.grid.dims[2]};
  py::array_t<float, py::array::f_style> values(shape);  // x fastest, as the NRRD's samples
  std::memcpy(values.mutable_data(), r.values.data(), r.values.size() * sizeof(float));
  py::array_t<double> origin(3);
  for (int k = 0; k < 3; ++k) origin.mutable_data()[k] = r.grid.origin[k];
  if (!closest_site) return py::make_tuple(values, origin, r.grid.spacing);
  py::array_t<std::uint32_t, py::array::f_style> ids(shape);
  std::memcpy(ids.mutable_data(), r.sites.data(), r.sites.size() * sizeof(std::uint32_t));
  return py::make_tuple(values, origin, r.grid.spacing, ids);
}

}  // namespace

void bind_queries(py::module_& m) {
  m.def("load", &load, py::arg("path"), py::kw_only(),
        py::arg("weld_tolerance") = voronoi::ReadOptions{}.weld_tolerance,
        "Reads a mesh file (OFF, OBJ, STL, PLY), or a list of files, as `vorotet` does: a list of\n"
        "(V, F, name) tuples, one per object (per file, per OBJ group), welded. V: (n, 3)\n"
        "float64, F: (m, 3) int64. weld_tolerance: relative to the object's bbox diagonal.");
  const voronoi::DefectOptions defect_defaults;
  def_over_meshes(m, "info", &info,
                  "Counts, bbox, diagonal and every defect, as a dict with the keys of\n"
                  "`vorotet info --json` (less the file names).",
                  py::kw_only(),
                  py::arg("self_intersections") = defect_defaults.check_self_intersections);
  const voronoi::NearestOptions nearest_defaults;
  def_over_meshes(m, "nearest", &nearest,
                  "Exact nearest feature of each of the (k, 3) points: (distance (k,) float64,\n"
                  "closest point (k, 3), site kind (k,) str 'vertex'|'edge'|'face', triangle (k,)\n"
                  "int64: the lowest-index triangle holding the site). signed: negative inside\n"
                  "(solids oriented first, as `vorotet nearest`). grid: locate points in the\n"
                  "labeled grid (same answers). threads: for the grid build, 0 = all cores.",
                  py::arg("points"), py::kw_only(), py::arg("signed") = false,
                  py::arg("grid") = nearest_defaults.use_grid,
                  py::arg("threads") = nearest_defaults.threads);
  const voronoi::DistanceFieldOptions field_defaults;
  def_over_meshes(m, "distance_field", &distance_field,
                  "Exact (signed) distance field on a regular grid over the bbox grown by\n"
                  "margin * L, with `resolution` samples along its longest axis or the given\n"
                  "`spacing` (exactly one): (values (nx, ny, nz) float32 with values[i, j, k] at\n"
                  "origin + spacing * (i, j, k), origin (3,), spacing), and the nearest site id\n"
                  "per sample (uint32) as a fourth item when closest_site. As `vorotet distance`.",
                  py::kw_only(), py::arg("resolution") = 0, py::arg("spacing") = 0.0,
                  py::arg("margin") = voronoi::kDefaultGridMargin,
                  py::arg("signed") = field_defaults.signed_field,
                  py::arg("band") = field_defaults.band,
                  py::arg("closest_site") = field_defaults.closest_site,
                  py::arg("threads") = field_defaults.threads);
}

}  // namespace vorotet_python
