// vorotet.offset, shell, voronoi, convex_medial_axis: each does what its `vorotet` subcommand
// does (apps/vorotet/cmd_*.cpp), returning the arrays the CLI writes; equidistant (no
// subcommand yet) the mesh of medial::equidistant_mesh.
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "medial/convex_medial_axis.h"
#include "medial/equidistant.h"
#include "medial/mesh.h"
#include "medial/offset.h"
#include "voronoi/defects.h"
#include "voronoi/polygonize.h"
#include "voronoi/sites.h"

namespace vorotet_python {
namespace {

using voronoi::ReadResult;

// A UserWarning; raised instead when the warnings filter makes it an error.
void warn(const std::string& message) {
  if (PyErr_WarnEx(PyExc_UserWarning, message.c_str(), 1) != 0) throw py::error_already_set();
}

// The errors of a job on one object name it, as the CLI names its one file.
void check_job(voronoi::Error error, const voronoi::Scene& scene) {
  if (error.file.empty() && scene.files.size() == 1) error.file = scene.files[0];
  check(error);
}

// (V, F) of a mesh in the order write_mesh writes it.
py::tuple mesh_arrays(const medial::TriMesh& mesh) {
  std::vector<voronoi::Vec3> V;
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    V.emplace_back(p[0], p[1], p[2]);
  }
  std::vector<voronoi::Tri> F;
  for (auto f : mesh.faces()) {
    voronoi::Tri t{};
    int k = 0;
    for (auto v : mesh.fv_range(f)) t[k++] = static_cast<std::uint32_t>(v.idx());
    F.push_back(t);
  }
  return py::make_tuple(points_array(V), triangles_array(F));
}

// The keys of the CLI's --stats JSON (less files and write times).
py::dict offset_stats(const medial::OffsetResult& r, const medial::OffsetOptions& opt,
                      const voronoi::Scene& scene, double length, bool is_shell) {
  const medial::OffsetStats& s = r.stats;
  py::dict d;
  d[is_shell ? "thickness" : "distance"] = length;
  d["L"] = scene.diagonal();
  d["tolerance"] = opt.tolerance;
  d["resolution"] = opt.resolution;
  d["max_depth"] = s.max_depth;  // used: lower than asked when the lattice cannot hold it
  d["max_depth_asked"] = opt.max_depth;
  d["tube"] = s.tube;
  d["merged_objects"] = s.merged_objects;
  d["reoriented_objects"] = s.reoriented_objects;
  d["flipped_triangles"] = s.flipped_triangles;
  d["input_triangles"] = scene.triangles.size();
  d["cells"] = s.cells;
  d["leaves"] = s.leaves;
  d["surface_cells"] = s.surface_cells;
  d["crease_cells"] = s.crease_cells;
  d["fallback_cells"] = s.fallback_cells;
  d["inexact_vertices"] = s.inexact_vertices;
  d["folds"] = s.folds;
  d["folds_left"] = s.folds_left;
  d["rejected_triangles"] = s.rejected;
  d["vertices"] = s.vertices;
  d["triangles_before_simplify"] = s.triangles_before_simplify;
  d["simplify_retries"] = s.simplify_retries;
  d["shape_flips"] = s.shape_flips;
  d["needle_collapses"] = s.needle_collapses;
  d["triangles"] = s.triangles;
  py::dict seconds;
  seconds["grid"] = s.seconds_grid;
  seconds["extract"] = s.seconds_extract;
  seconds["simplify"] = s.seconds_simplify;
  seconds["offset"] = s.seconds_total;
  d["seconds"] = seconds;
  return d;
}

py::object offset_job(ReadResult rr, double distance, bool relative, bool is_shell,
                      medial::OffsetOptions opt, bool outward = false) {
  check(medial::check_options(opt));
  const voronoi::Scene& scene = rr.scene;
  const double length = relative ? distance * scene.diagonal() : distance;
  medial::OffsetResult r;
  {
    py::gil_scoped_release release;
    opt.progress = interruptible();  // Ctrl-C in Python stops the offset (KeyboardInterrupt)
    r = is_shell ? medial::shell(scene, length, opt,
                                 outward ? medial::ShellSide::kOutward : medial::ShellSide::kInward)
                 : medial::offset(scene, length, opt);
  }
  rethrow_interrupt(r.error);
  check_job(r.error, scene);
  if (r.stats.rejected > 0) {
    warn(std::to_string(r.stats.rejected) +
         " triangles were not 2-manifold and were left out: the mesh has small holes there (a "
         "bug: please report the input)");
  }
  py::tuple mesh = mesh_arrays(r.mesh);
  return py::make_tuple(mesh[0], mesh[1], offset_stats(r, opt, scene, length, is_shell));
}

// The options of offset and shell as keyword arguments, by OffsetOptions' fields.
medial::OffsetOptions offset_options(double tolerance, int resolution, int max_depth, int threads,
                                     bool merge_overlapping, bool simplify, double simplify_share,
                                     double feature_angle, double simplify_angle,
                                     double facet_angle_tolerance) {
  medial::OffsetOptions o;
  o.tolerance = tolerance;
  o.resolution = resolution;
  o.max_depth = max_depth;
  o.threads = threads;
  o.merge_overlapping = merge_overlapping;
  o.simplify = simplify;
  o.simplify_share = simplify_share;
  o.feature_angle = feature_angle;
  o.simplify_angle = simplify_angle;
  o.facet_angle_tolerance = facet_angle_tolerance;
  return o;
}

py::object offset_fn(ReadResult rr, double distance, bool relative, double tolerance,
                     int resolution, int max_depth, int threads, bool merge_overlapping,
                     bool simplify, double simplify_share, double feature_angle,
                     double simplify_angle, double facet_angle_tolerance) {
  return offset_job(
      std::move(rr), distance, relative, false,
      offset_options(tolerance, resolution, max_depth, threads, merge_overlapping, simplify,
                     simplify_share, feature_angle, simplify_angle, facet_angle_tolerance));
}

py::object shell_fn(ReadResult rr, double thickness, bool relative, double tolerance,
                    int resolution, int max_depth, int threads, bool merge_overlapping,
                    bool simplify, double simplify_share, double feature_angle,
                    double simplify_angle, double facet_angle_tolerance, bool outward) {
  return offset_job(
      std::move(rr), thickness, relative, true,
      offset_options(tolerance, resolution, max_depth, threads, merge_overlapping, simplify,
                     simplify_share, feature_angle, simplify_angle, facet_angle_tolerance),
      outward);
}

// The options of voronoi and equidistant as keyword arguments, checked.
voronoi::VoronoiOptions voronoi_options(voronoi::VoronoiFilter filter, int resolution,
                                        int max_depth, double tolerance, double margin,
                                        py::object domain, bool uniform, int threads,
                                        double facet_angle_tolerance, bool merge_planar_sheets) {
  voronoi::VoronoiOptions opt;
  opt.filter = filter;
  opt.resolution = resolution;
  opt.max_depth = max_depth;
  opt.tolerance = tolerance;
  opt.polygonize.merge_planar_sheets = merge_planar_sheets;
  opt.margin = margin;
  if (!domain.is_none()) {
    std::vector<double> box;
    try {
      for (py::handle x : domain) box.push_back(x.cast<double>());
    } catch (const py::cast_error&) {
      box.clear();
    }
    if (box.size() != 6) bad_argument("domain", "wants six numbers XMIN YMIN ZMIN XMAX YMAX ZMAX");
    opt.domain = Eigen::AlignedBox3d(voronoi::Vec3(box[0], box[1], box[2]),
                                     voronoi::Vec3(box[3], box[4], box[5]));
  }
  opt.uniform = uniform;
  opt.polygonize.threads = threads;
  opt.facet_angle_tolerance = facet_angle_tolerance;
  check(voronoi::check_options(opt));
  return opt;
}

py::object voronoi_job(ReadResult rr, const std::string& filter, int resolution, int max_depth,
                       double tolerance, double margin, py::object domain, bool uniform,
                       int threads, double facet_angle_tolerance, bool merge_planar_sheets) {
  const std::optional<voronoi::VoronoiFilter> kind = voronoi::parse_voronoi_filter(filter);
  if (!kind) {
    bad_argument("filter", "unknown filter '" + filter +
                               "': use all, faces, non-incident, medial or objects");
  }
  const voronoi::VoronoiOptions opt =
      voronoi_options(*kind, resolution, max_depth, tolerance, margin, domain, uniform, threads,
                      facet_angle_tolerance, merge_planar_sheets);
  const voronoi::Scene& scene = rr.scene;
  std::optional<voronoi::SiteSet> sites;
  std::optional<voronoi::Topology> topology;
  voronoi::VoronoiResult r;
  {
    py::gil_scoped_release release;
    sites.emplace(scene);
    if (*kind == voronoi::VoronoiFilter::kMedial) {
      voronoi::DefectOptions dopt;
      dopt.check_self_intersections = false;  // only closedness is reported
      topology = voronoi::analyze_defects(scene, *sites, dopt).scene;
    }
    r = voronoi::voronoi_diagram(*sites, opt);
  }
  if (topology && !topology->closed()) {
    warn("not closed (" + std::to_string(topology->boundary_edges) + " boundary edges, " +
         std::to_string(topology->non_manifold_edges) +
         " non-manifold edges); the medial filter takes 'inside' as generalized winding number "
         ">= 1/2, which is only a guess near the holes");
  }
  check_job(r.error, scene);
  const voronoi::PolygonizeStats& s = r.stats;
  py::dict stats;
  stats["filter"] = filter;
  stats["resolution"] = opt.resolution;
  stats["max_depth"] = opt.max_depth;
  stats["tolerance"] = opt.tolerance;
  stats["margin"] = opt.margin;
  stats["uniform"] = opt.uniform;
  stats["merge_planar_sheets"] = opt.polygonize.merge_planar_sheets;
  if (topology) stats["closed"] = topology->closed();
  stats["input_triangles"] = scene.triangles.size();
  stats["sites"] = sites->size();
  stats["cells"] = s.cells;
  stats["leaves"] = s.leaves;
  stats["surface_cells"] = s.surface_cells;
  stats["canonical_cells"] = s.canonical_cells;
  stats["fallback_cells"] = s.fallback_cells;
  stats["complex_cells"] = s.complex_cells;
  stats["patched_cells"] = s.patched_cells;
  stats["failed_face_solves"] = s.failed_face_solves;
  stats["failed_cell_solves"] = s.failed_cell_solves;
  stats["points"] = r.surface.points.size();
  stats["triangles"] = s.triangles;
  stats["grid_triangles"] = s.grid_triangles;
  stats["planar_sheets"] = s.planar_sheets;
  stats["segments"] = s.segments;
  stats["vertices"] = s.vertices;
  py::dict seconds;
  seconds["grid"] = s.seconds_grid;
  seconds["extract"] = s.seconds_extract;
  seconds["total"] = s.seconds_total;
  stats["seconds"] = seconds;
  return py::make_tuple(soup_dict(voronoi::sheets_to_ply(r.surface, *sites)),
                        soup_dict(voronoi::edges_to_ply(r.surface, *sites)), stats);
}

py::object equidistant(ReadResult rr, std::uint32_t a, std::uint32_t b, int resolution,
                       int max_depth, double tolerance, double margin, py::object domain,
                       bool uniform, int threads, double facet_angle_tolerance,
                       bool merge_planar_sheets) {
  const voronoi::VoronoiOptions opt =
      voronoi_options(voronoi::VoronoiFilter::kObjects, resolution, max_depth, tolerance, margin,
                      domain, uniform, threads, facet_angle_tolerance, merge_planar_sheets);
  medial::EquidistantResult r;
  voronoi::PolygonizeStats diagram;
  {
    py::gil_scoped_release release;
    const voronoi::SiteSet sites(rr.scene);
    voronoi::VoronoiResult v = voronoi::voronoi_diagram(sites, opt);
    if (v.error.ok()) {
      diagram = v.stats;
      r = medial::equidistant_mesh(v.surface, sites, a, b);
    } else {
      r.error = v.error;
    }
  }
  check(r.error);
  py::tuple mesh = mesh_arrays(r.mesh);
  py::dict stats;
  stats["triangles"] = r.triangles;
  stats["rejected_triangles"] = r.rejected;
  stats["boundary_edges"] = r.boundary_edges;
  stats["cells"] = diagram.cells;
  stats["fallback_cells"] = diagram.fallback_cells;
  stats["seconds"] = diagram.seconds_total;
  return py::make_tuple(mesh[0], mesh[1], stats);
}

py::object convex_medial_axis(ReadResult rr) {
  medial::ConvexMedialAxisResult r;
  {
    py::gil_scoped_release release;
    medial::ConvexMedialAxisOptions options;
    options.progress = interruptible();
    r = medial::convex_medial_axis(rr.scene, options);
  }
  rethrow_interrupt(r.error);
  check_job(r.error, rr.scene);
  const medial::ConvexMedialAxisStats& s = r.stats;
  py::dict stats;
  stats["input_triangles"] = s.input_triangles;
  stats["facets"] = s.facets;
  stats["polytope_vertices"] = s.polytope_vertices;
  stats["polytope_edges"] = s.polytope_edges;
  stats["sheets"] = s.sheets;
  stats["seams"] = s.seams;
  stats["junctions"] = s.junctions;
  stats["degenerate_junctions"] = s.degenerate_junctions;
  stats["hull_boundary_simplices"] = s.hull_boundary_simplices;
  stats["square_root_classes"] = s.square_root_classes;
  py::dict seconds;
  seconds["check"] = s.seconds_check;
  seconds["hull"] = s.seconds_hull;
  seconds["faces"] = s.seconds_faces;
  seconds["total"] = s.seconds_total;
  stats["seconds"] = seconds;
  return py::make_tuple(soup_dict(medial::sheets_to_ply(r)), soup_dict(medial::seams_to_ply(r)),
                        stats);
}

}  // namespace

void bind_jobs(py::module_& m) {
  const medial::OffsetOptions o;
  auto offset_kwargs = [&](auto leading, auto... trailing) {
    return std::make_tuple(
        leading, py::kw_only(), py::arg("relative") = false, py::arg("tolerance") = o.tolerance,
        py::arg("resolution") = o.resolution, py::arg("max_depth") = o.max_depth,
        py::arg("threads") = o.threads, py::arg("merge_overlapping") = o.merge_overlapping,
        py::arg("simplify") = o.simplify, py::arg("simplify_share") = o.simplify_share,
        py::arg("feature_angle") = o.feature_angle, py::arg("simplify_angle") = o.simplify_angle,
        py::arg("facet_angle_tolerance") = o.facet_angle_tolerance, trailing...);
  };
  std::apply(
      [&](const auto&... args) {
        def_over_meshes(
            m, "offset", &offset_fn,
            "Offset surface at signed `distance` (scene units; with relative=True a fraction of\n"
            "the bbox diagonal L, so 0.02 is `vorotet offset --distance 2%`): outward (> 0) or\n"
            "inward (< 0) for closed solids, the tube of radius |distance| around open\n"
            "surfaces. Returns (V (n, 3) float64, F (m, 3) int64, stats dict): a closed,\n"
            "oriented mesh, the vertices and faces `vorotet offset` writes, in its order.\n"
            "Options: medial::OffsetOptions (docs/offset.md); tolerance relative to L.",
            args...);
      },
      offset_kwargs(py::arg("distance")));
  std::apply(
      [&](const auto&... args) {
        def_over_meshes(
            m, "shell", &shell_fn,
            "Hollow shell of a closed solid: its surface and its inward offset at `thickness`\n"
            "(> 0; relative=True: a fraction of L), as one closed mesh (V, F, stats), as\n"
            "`vorotet shell`; outward=True: the solid between the surface and its outward\n"
            "offset (`vorotet shell --outward`). Options as for offset.",
            args...);
      },
      offset_kwargs(py::arg("thickness"), py::arg("outward") = false));
  const voronoi::VoronoiOptions v;
  // The grid options voronoi and equidistant share, after their own leading keywords.
  auto voronoi_kwargs = [&](auto... leading) {
    return std::make_tuple(py::kw_only(), leading..., py::arg("resolution") = v.resolution,
                           py::arg("max_depth") = v.max_depth, py::arg("tolerance") = v.tolerance,
                           py::arg("margin") = v.margin, py::arg("domain") = py::none(),
                           py::arg("uniform") = v.uniform,
                           py::arg("threads") = v.polygonize.threads,
                           py::arg("facet_angle_tolerance") = v.facet_angle_tolerance,
                           py::arg("merge_planar_sheets") = v.polygonize.merge_planar_sheets);
  };
  std::apply(
      [&](const auto&... args) {
        def_over_meshes(
            m, "voronoi", &voronoi_job,
            "Voronoi diagram of the triangles' sites (vertices, open edges, open faces), as\n"
            "`vorotet voronoi`: (sheets, edges, stats). sheets: dict with 'vertices' (n, 3),\n"
            "'faces' (m, 3), per-vertex properties in sheets['vertex'] (distance, exact) and\n"
            "per-face ones in sheets['face'] (site_a, site_b, kind_a, kind_b, object_a, object_b,\n"
            "fallback); edges: the same points, 'edges' (e, 2) with edges['edge'] site_a/b/c and\n"
            "edges['vertex']['generators']. filter: all, faces, non-incident, medial or objects;\n"
            "domain: None or (xmin, ymin, zmin, xmax, ymax, zmax).",
            args...);
      },
      voronoi_kwargs(py::arg("filter") = std::string(voronoi::to_string(v.filter))));
  std::apply(
      [&](const auto&... args) {
        def_over_meshes(
            m, "equidistant", &equidistant,
            "Surface equidistant to objects a and b (indices into the objects), from the Voronoi\n"
            "diagram with the `objects` filter (medial/equidistant.h): (V, F, stats), oriented\n"
            "from a towards b, cut by the domain box. Options as for voronoi.",
            args...);
      },
      voronoi_kwargs(py::arg("a") = 0u, py::arg("b") = 1u));
  def_over_meshes(
      m, "convex_medial_axis", &convex_medial_axis,
      "Exact medial axis of a convex polytope (closed, outward-oriented, convex), as\n"
      "`vorotet convex-medial`: (sheets, seams, stats). sheets: 'vertices' (n, 3), 'faces'\n"
      "(a list of polygons, or (m, 3) when all are triangles), sheets['vertex'] radius and\n"
      "junction, sheets['face'] facet_a, facet_b, sheet; seams: the same vertices, 'edges'\n"
      "(s, 2) with seams['edge'] seam, facet_count, facet_0..2.");
}

}  // namespace vorotet_python
