// vorotet info FILE... [--json]: counts, bbox, diagonal, objects and every defect.
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "scene_loading.h"
#include "voronoi/defects.h"
#include "voronoi/read_scene.h"
#include "voronoi/sites.h"

namespace vorotet_cli {
namespace {

struct InfoArgs {
  SceneInput input;
  bool json = false;
  bool skip_self_intersections = false;
};

void topology_json(Json& j, const voronoi::Topology& t) {
  j.value("boundary_edges", t.boundary_edges)
      .value("non_manifold_edges", t.non_manifold_edges)
      .value("non_manifold_vertices", t.non_manifold_vertices)
      .value("inconsistent_edges", t.inconsistent_edges)
      .value("components", t.components)
      .value("closed", t.closed())
      .value("manifold", t.manifold())
      .value("consistently_oriented", t.consistently_oriented());
}

std::string info_json(const voronoi::ReadResult& rr, const voronoi::SiteSet& sites,
                      const voronoi::DefectReport& d) {
  const voronoi::Scene& s = rr.scene;
  Json j;
  j.begin_object();
  j.begin_array("files");
  for (const auto& f : s.files) j.value("", f);
  j.end_array();
  j.value("vertices", s.vertices.size()).value("triangles", s.triangles.size());
  j.begin_object("sites")
      .value("vertices", sites.num_vertices())
      .value("edges", sites.num_edges())
      .value("faces", sites.num_faces())
      .end_object();
  const auto b = s.bbox();
  j.begin_array("bbox_min");
  for (int k = 0; k < 3; ++k) j.value("", b.min()[k]);
  j.end_array().begin_array("bbox_max");
  for (int k = 0; k < 3; ++k) j.value("", b.max()[k]);
  j.end_array();
  j.value("diagonal", s.diagonal());
  j.begin_object("read")
      .value("raw_vertices", rr.stats.raw_vertices)
      .value("raw_faces", rr.stats.raw_faces)
      .value("welded_vertices", rr.stats.welded_vertices)
      .value("unreferenced_vertices", rr.stats.unreferenced_vertices)
      .value("polygons_triangulated", rr.stats.polygons_triangulated)
      .end_object();
  j.begin_object("defects");
  j.value("degenerate_faces", d.degenerate_faces).value("duplicate_faces", d.duplicate_faces);
  topology_json(j, d.scene);
  j.value("self_intersections_checked", d.self_intersections_checked)
      .value("self_intersecting_pairs", d.self_intersecting_pairs);
  j.begin_array("intersecting_triangles");
  for (const auto& [a, c] : d.intersecting_triangles) {
    j.begin_array().value("", a).value("", c).end_array();
  }
  j.end_array();
  j.value("sign_method", std::string(voronoi::to_string(d.sign_method)));
  j.end_object();
  j.begin_array("objects");
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    j.begin_object()
        .value("name", s.objects[o].name)
        .value("file", s.files[s.objects[o].file])
        .value("triangles", s.objects[o].triangle_count);
    topology_json(j, d.objects[o]);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  return j.str();
}

void print_text(const voronoi::ReadResult& rr, const voronoi::SiteSet& sites,
                const voronoi::DefectReport& d) {
  const voronoi::Scene& s = rr.scene;
  const auto b = s.bbox();
  std::printf("vertices   %zu (raw %llu, welded %llu, unreferenced %llu)\n", s.vertices.size(),
              (unsigned long long)rr.stats.raw_vertices,
              (unsigned long long)rr.stats.welded_vertices,
              (unsigned long long)rr.stats.unreferenced_vertices);
  std::printf("triangles  %zu (raw faces %llu, polygons triangulated %llu)\n", s.triangles.size(),
              (unsigned long long)rr.stats.raw_faces,
              (unsigned long long)rr.stats.polygons_triangulated);
  std::printf("sites      %zu: %u vertices, %u edges, %u faces\n", sites.size(),
              sites.num_vertices(), sites.num_edges(), sites.num_faces());
  std::printf("bbox       [%.17g %.17g %.17g] - [%.17g %.17g %.17g]\n", b.min().x(), b.min().y(),
              b.min().z(), b.max().x(), b.max().y(), b.max().z());
  std::printf("diagonal L %.17g\n", s.diagonal());
  auto topo = [](const voronoi::Topology& t) {
    std::printf("boundary edges %llu, non-manifold edges %llu, non-manifold vertices %llu, "
                "inconsistent edges %llu, components %llu, %s, %s, %s\n",
                (unsigned long long)t.boundary_edges, (unsigned long long)t.non_manifold_edges,
                (unsigned long long)t.non_manifold_vertices,
                (unsigned long long)t.inconsistent_edges, (unsigned long long)t.components,
                t.closed() ? "closed" : "open", t.manifold() ? "manifold" : "non-manifold",
                t.consistently_oriented() ? "consistently oriented" : "inconsistently oriented");
  };
  std::printf("defects    degenerate faces %llu, duplicate faces %llu\n",
              (unsigned long long)d.degenerate_faces, (unsigned long long)d.duplicate_faces);
  std::printf("           ");
  topo(d.scene);
  if (d.self_intersections_checked) {
    std::printf("           self-intersecting face pairs %llu\n",
                (unsigned long long)d.self_intersecting_pairs);
    for (const auto& [a, c] : d.intersecting_triangles) {
      std::printf("             %s  x  %s\n", s.describe_triangle(a).c_str(),
                  s.describe_triangle(c).c_str());
    }
  } else {
    std::printf("           self-intersections not checked\n");
  }
  std::printf("sign       signed distances use %s\n",
              std::string(voronoi::to_string(d.sign_method)).c_str());
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    std::printf("object %zu  '%s' (%s), %u triangles: ", o, s.objects[o].name.c_str(),
                s.files[s.objects[o].file].c_str(), s.objects[o].triangle_count);
    topo(d.objects[o]);
  }
}

}  // namespace

void register_info(CLI::App& app, Global& g) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* sub = app.add_subcommand("info", "Counts, bounding box, objects and mesh defects");
  add_scene_input(*sub, args->input);
  sub->add_flag("--json", args->json, "Print JSON instead of text");
  sub->add_flag("--no-self-intersections", args->skip_self_intersections,
                "Skip the (exact, slower) self-intersection check");
  add_global_options(*sub, g);
  sub->callback([args, &g] {
    Outputs outputs(g);
    if (!outputs.open({})) return;
    auto rr = load_scene(args->input, g);
    if (!rr) return;
    const voronoi::SiteSet sites(rr->scene);
    voronoi::DefectOptions opt;
    opt.check_self_intersections = !args->skip_self_intersections;
    const voronoi::DefectReport d = voronoi::analyze_defects(rr->scene, sites, opt);
    const std::string json = info_json(*rr, sites, d);
    if (args->json) {
      std::fwrite(json.data(), 1, json.size(), stdout);
    } else {
      print_text(*rr, sites, d);
    }
    if (outputs.write_stats(json)) outputs.commit();
  });
}

}  // namespace vorotet_cli
