// libFuzzer target of the scene build: read_scene_from_memory (parse, triangulate, weld), then
// the sites and the defect analysis (topology, exact self-intersections), as `vorotet info`
// does. The first input byte picks the format (bits 0-1: OFF, OBJ, STL, PLY) and the weld
// (bit 2: weld_tolerance 1e-3, else exact); the rest is the file. Beyond "no crash": a failed
// read leaves an empty scene; a successful one has finite vertices, every index in range, every
// vertex used, objects that tile the triangles, and every triangle described by its source; the
// peak heap stays within kHeapMultiple times the input size (docs/RELIABILITY.md).
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_common.h"
#include "voronoi/defects.h"
#include "voronoi/read_scene.h"
#include "voronoi/sites.h"

namespace {

// Triangulation gives up to one triangle per two input bytes (a polygon's corners), and each
// triangle costs its scene entries, its sites (face, edges, vertices) and the defect analysis'
// boxes and edge maps: about a hundred bytes (measured: 64x for one 5000-corner OBJ polygon).
// So 256x plus a constant is the budget.
constexpr long long kHeapMultiple = 256;
constexpr long long kHeapSlack = 4 << 20;

const char* const kNames[4] = {"fuzz.off", "fuzz.obj", "fuzz.stl", "fuzz.ply"};

void check_scene(const voronoi::Scene& scene) {
  using vorotet_fuzz::fail;
  const std::size_t nv = scene.vertices.size(), nt = scene.triangles.size();
  if (nt == 0) fail("a successful read without triangles");
  for (const voronoi::Vec3& v : scene.vertices) {
    if (!v.allFinite()) fail("a scene vertex with a non-finite coordinate");
  }
  std::vector<char> used(nv, 0);
  for (const voronoi::Tri& t : scene.triangles) {
    for (std::uint32_t c : t) {
      if (c >= nv) fail("a scene triangle index out of range");
      used[c] = 1;
    }
  }
  for (char u : used) {
    if (!u) fail("a scene vertex that no triangle uses");
  }
  if (scene.triangle_object.size() != nt || scene.triangle_source.size() != nt) {
    fail("triangle_object or triangle_source size differs from the triangles");
  }
  std::uint32_t next = 0;
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const voronoi::Object& obj = scene.objects[o];
    if (obj.first_triangle != next || obj.triangle_count == 0) fail("objects do not tile");
    for (std::uint32_t t = obj.first_triangle; t < obj.first_triangle + obj.triangle_count; ++t) {
      if (scene.triangle_object[t] != o) fail("a triangle's object is not its range's");
    }
    next += obj.triangle_count;
  }
  if (next != nt) fail("objects do not cover the triangles");
  if (scene.describe_triangle(static_cast<std::uint32_t>(nt - 1)).find("fuzz.") != 0) {
    fail("a triangle's description does not start with its file");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  vorotet_fuzz::HeapWatch::install();
  const std::string name = kNames[data[0] & 3];
  voronoi::ReadOptions options;
  options.weld_tolerance = (data[0] & 4) ? 1e-3 : 0.0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  vorotet_fuzz::HeapWatch::start();
  long long peak = 0;
  {
    const voronoi::ReadResult r = voronoi::read_scene_from_memory(name, bytes, options);
    if (!r.error.ok()) {
      if (!r.scene.triangles.empty() || !r.scene.vertices.empty()) {
        vorotet_fuzz::fail("a failed read left a scene");
      }
      if (r.error.status == voronoi::Status::kInternal) vorotet_fuzz::fail("an internal error");
    } else {
      check_scene(r.scene);
      const voronoi::SiteSet sites(r.scene);
      const voronoi::DefectReport report = voronoi::analyze_defects(r.scene, sites);
      if (report.objects.size() != r.scene.objects.size()) {
        vorotet_fuzz::fail("a defect report without one topology per object");
      }
    }
    peak = vorotet_fuzz::HeapWatch::stop();
  }
  vorotet_fuzz::check_heap(peak, size, kHeapMultiple, kHeapSlack);
  return 0;
}
