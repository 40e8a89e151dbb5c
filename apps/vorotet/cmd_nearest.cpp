// vorotet nearest FILE... --points PTS -o OUT.csv: exact nearest feature of every query point.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "scene_loading.h"
#include "voronoi/defects.h"
#include "voronoi/nearest.h"
#include "voronoi/output.h"
#include "voronoi/points_io.h"

namespace vorotet_cli {
namespace {

struct NearestArgs {
  SceneInput input;
  std::string points;
  std::string output;
  std::string grid = "auto";
};

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void run(const NearestArgs& a, Global& g) {
  const auto t0 = std::chrono::steady_clock::now();
  Outputs outputs(g);
  if (!outputs.open({{"--output", a.output}})) return;
  auto rr = load_oriented_scene(a.input, g);  // signs: solids oriented first
  if (!rr) return;
  const voronoi::PointsResult pts = voronoi::read_points(a.points);
  if (!pts.error.ok()) {
    g.exit_code = report(pts.error);
    return;
  }
  const double t_read = seconds_since(t0);
  const voronoi::Scene& scene = rr->scene;
  const voronoi::SiteSet sites(scene);
  const voronoi::DefectReport defects = voronoi::analyze_defects(scene, sites);
  const auto t1 = std::chrono::steady_clock::now();
  // The labeled grid pays for its build only over many queries (measured on fandisk: ~5 s of
  // build for 2.6x the BVH's query rate), so it is used from 20 points per site on.
  voronoi::NearestOptions qopt;
  qopt.use_grid = a.grid == "on" || (a.grid == "auto" && pts.points.size() >= 20 * sites.size());
  const voronoi::NearestQuery query(sites, defects.sign_method, qopt);
  const double t_build = seconds_since(t1);
  const auto t2 = std::chrono::steady_clock::now();
  const std::vector<voronoi::Nearest> answers = query.nearest(pts.points);
  const double t_query = seconds_since(t2);

  const auto write_csv = [&](const std::string& path) {
    return voronoi::write_file_atomically(path, [&](std::ostream& out, voronoi::Error&) {
      out << "x,y,z,distance,signed_distance,site_kind,site_id,triangle,object,cx,cy,cz\n";
      char buf[512];
      for (std::size_t i = 0; i < answers.size(); ++i) {
        const auto& p = pts.points[i];
        const auto& n = answers[i];
        std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%s,%u,%u,", p.x(), p.y(),
                      p.z(), n.distance, n.signed_distance,
                      std::string(voronoi::to_string(n.kind)).c_str(), n.site, n.triangle);
        out << buf << csv_field(scene.objects[n.object].name);
        std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g\n", n.closest.x(), n.closest.y(),
                      n.closest.z());
        out << buf;
      }
      return true;
    });
  };
  if (!outputs.write(a.output, write_csv)) return;
  const std::string method(voronoi::to_string(query.sign_method()));
  Json j;
  j.begin_object()
      .value("points", pts.points.size())
      .value("sites", sites.size())
      .value("sign_method", method)
      .value("grid", qopt.use_grid)
      .value("seconds_read", t_read)
      .value("seconds_build", t_build)
      .value("seconds_query", t_query)
      .value("queries_per_second", t_query > 0 ? pts.points.size() / t_query : 0.0)
      .value("output", a.output)
      .end_object();
  if (!outputs.write_stats(j.str()) || !outputs.commit()) return;
  if (!g.quiet) {
    std::fprintf(stderr, "vorotet nearest: %zu points -> %s (signs by %s%s)\n", pts.points.size(),
                 a.output.c_str(), method.c_str(),
                 defects.sign_method == voronoi::SignMethod::kWindingNumber
                     ? ": the mesh is open, non-manifold, inconsistently oriented or "
                       "self-intersecting"
                     : "");
  }
}

}  // namespace

void register_nearest(CLI::App& app, Global& g) {
  auto args = std::make_shared<NearestArgs>();
  CLI::App* sub = app.add_subcommand("nearest", "Exact nearest feature of query points");
  add_scene_input(*sub, args->input);
  sub->add_option("--points", args->points, "Point file: one 'x y z' a line ('#' comments)")
      ->required();
  sub->add_option("-o,--output", args->output, "Output CSV")->required();
  sub->add_option("--grid", args->grid,
                  "Locate points in the labeled tetrahedral grid: on, off, or auto (on from 20 "
                  "points per site); answers are identical")
      ->check(CLI::IsMember({"on", "off", "auto"}));
  add_global_options(*sub, g);
  sub->callback([args, &g] { run(*args, g); });
}

}  // namespace vorotet_cli
