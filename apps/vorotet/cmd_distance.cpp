// vorotet distance FILE... (--resolution N | --spacing H) [--margin M] [--signed] [--band W]
//                 [--closest-site] -o OUT.nrrd : exact distance field as float32 NRRD.
#include <cstdio>

#include "cli.h"
#include "scene_loading.h"
#include "voronoi/defects.h"
#include "voronoi/distance_field.h"
#include "voronoi/nrrd.h"

namespace vorotet_cli {
namespace {

struct DistanceArgs {
  SceneInput input;
  int resolution = 0;
  double spacing = 0.0;
  double margin = voronoi::kDefaultGridMargin;
  bool signed_field = false;
  double band = 0.0;
  bool closest_site = false;
  int threads = 0;
  std::string output;
};

/// Peak bytes per sample of a field: its float. Measured as kBytesPerRootCell is (cli.h):
/// distance data/l_bracket.off, --resolution 150 -> 300: 13.6 -> 54.0 MB max RSS for 1.47 ->
/// 11.8 M samples, 4.0 B per sample (the recursion's boxes and label lists are small beside it,
/// the writer streams). --closest-site adds a uint32 per sample.
constexpr double kBytesPerSample = 4.0;

std::string sites_path(const std::string& out) {
  const std::string ext = ".nrrd";
  if (out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0) {
    return out.substr(0, out.size() - ext.size()) + ".sites.nrrd";
  }
  return out + ".sites.nrrd";
}

void run(const DistanceArgs& a, Global& g) {
  if ((a.resolution != 0) == (a.spacing != 0.0)) {
    g.exit_code = report(usage("give exactly one of --resolution N (>= 2) or --spacing H (> 0)"));
    return;
  }
  voronoi::DistanceFieldOptions opt;
  opt.signed_field = a.signed_field;
  opt.band = a.band;
  opt.closest_site = a.closest_site;
  opt.threads = a.threads;
  // The library checks its options; asked before the input is read, so a typo costs no load.
  voronoi::Error e = voronoi::check_grid_for(a.resolution, a.spacing, a.margin);
  if (e.ok()) e = voronoi::check_options(opt);
  if (!e.ok()) {
    g.exit_code = report(e);
    return;
  }
  Outputs outputs(g);
  const std::string sites_output = a.closest_site ? sites_path(a.output) : "";
  if (!outputs.open({{"--output", a.output}, {"--closest-site", sites_output}})) return;
  auto rr = load_oriented_scene(a.input, g);  // signs: solids oriented first
  if (!rr) return;
  const voronoi::Scene& scene = rr->scene;
  const voronoi::SiteSet sites(scene);
  opt.grid = voronoi::grid_for(scene, a.resolution, a.spacing, a.margin);
  if (opt.grid.size() == 0) {
    g.exit_code =
        report(usage("the grid would have more than 2^20 samples along an axis: lower "
                     "--resolution or raise --spacing"));
    return;
  }
  const double samples = static_cast<double>(opt.grid.size());
  char what[64];
  std::snprintf(what, sizeof what, "%.3g samples", samples);
  if (!within_budget(samples * (kBytesPerSample + (a.closest_site ? 4.0 : 0.0)), "the field", what,
                     a.spacing > 0.0 ? "raise --spacing" : "lower --resolution", g)) {
    return;
  }
  std::string sign = "unsigned";
  if (a.signed_field) {
    const voronoi::DefectReport d = voronoi::analyze_defects(scene, sites);
    opt.sign = d.sign_method;
    sign = std::string(voronoi::to_string(d.sign_method));
  }
  if (show_progress(g)) {
    opt.progress = [](double f) {
      std::fprintf(stderr, "\rvorotet distance: %3d%%", static_cast<int>(100 * f));
      return true;
    };
  }
  const voronoi::DistanceFieldResult r = voronoi::distance_field(scene, sites, opt);
  if (show_progress(g)) std::fprintf(stderr, "\n");
  if (!r.error.ok()) {
    g.exit_code = report(r.error);
    return;
  }
  voronoi::NrrdOptions nopt;
  nopt.content = a.signed_field ? "signed distance" : "distance";
  nopt.key_values = {{"vorotet_sign", sign},
                     {"vorotet_band_voxels", std::to_string(a.band)},
                     {"vorotet_background", std::to_string(r.background)}};
  if (!outputs.write(a.output, [&](const std::string& path) {
        return voronoi::write_nrrd(path, r.grid, r.values, nopt);
      })) {
    return;
  }
  if (a.closest_site && !outputs.write(sites_output, [&](const std::string& path) {
        voronoi::NrrdOptions sopt;
        sopt.content = "nearest site id";
        return voronoi::write_nrrd(path, r.grid, r.sites, sopt);
      })) {
    return;
  }
  Json j;
  j.begin_object()
      .value("samples", r.values.size())
      .value("nx", r.grid.dims[0])
      .value("ny", r.grid.dims[1])
      .value("nz", r.grid.dims[2])
      .value("spacing", r.grid.spacing)
      .value("sign", sign)
      .value("band", a.band)
      .value("leaves", r.stats.leaves)
      .value("mean_label_set", r.stats.mean_label_set)
      .value("max_label_set", r.stats.max_label_set)
      .value("exact_share", r.stats.exact_share)
      .value("seconds_labeling_cpu", r.stats.seconds_labeling)
      .value("seconds_evaluation_cpu", r.stats.seconds_evaluation)
      .value("seconds_total", r.stats.seconds_total)
      .end_object();
  if (!outputs.write_stats(j.str()) || !outputs.commit()) return;
  if (!g.quiet) {
    std::fprintf(stderr,
                 "vorotet distance: %d x %d x %d samples (spacing %.6g, %s) -> %s%s%s in %.3f s\n",
                 r.grid.dims[0], r.grid.dims[1], r.grid.dims[2], r.grid.spacing, sign.c_str(),
                 a.output.c_str(), a.closest_site ? " and " : "", sites_output.c_str(),
                 r.stats.seconds_total);
  }
}

}  // namespace

void register_distance(CLI::App& app, Global& g) {
  auto args = std::make_shared<DistanceArgs>();
  CLI::App* sub = app.add_subcommand("distance", "Exact distance field as a float32 NRRD");
  add_scene_input(*sub, args->input);
  sub->add_option("--resolution", args->resolution, "Samples along the longest bbox axis (>= 2)");
  sub->add_option("--spacing", args->spacing, "Sample spacing in scene units");
  sub->add_option("--margin", args->margin,
                  "Grid margin around the bbox, relative to the bbox diagonal L (default 0.05)");
  sub->add_flag("--signed", args->signed_field,
                "Negative inside (pseudonormals on clean closed meshes, else winding numbers)");
  sub->add_option("--band", args->band,
                  "Only samples within W voxels of the surface; others get +/- W * spacing");
  sub->add_flag("--closest-site", args->closest_site,
                "Also write OUT.sites.nrrd: nearest site id per sample (uint32; 4294967295 "
                "outside the band)");
  sub->add_option("--threads", args->threads,
                  "Worker threads (0: all cores; at most 1024); same output");
  sub->add_option("-o,--output", args->output, "Output NRRD file")->required();
  add_memory_option(*sub, g);
  add_global_options(*sub, g);
  sub->callback([args, &g] { run(*args, g); });
}

}  // namespace vorotet_cli
