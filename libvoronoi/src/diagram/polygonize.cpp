// Polygonization of the labeled grid (paper section 6, non-manifold marching tetrahedra): every
// leaf through CellAnalysis (diagram/cell_analysis.h), blocks of leaves in parallel, welded by
// global element keys. docs/polygonize.md has the cases, the solvers and the degenerate rule.
#include "voronoi/polygonize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include <tbb/parallel_for.h>

#include "diagram/cell_analysis.h"
#include "diagram/cell_complex.h"
#include "diagram/leaf_patch.h"
#include "diagram/planar_sheets.h"
#include "voronoi/detail/no_throw.h"
#include "voronoi/detail/threads.h"
#include "voronoi/detail/union_find.h"
#include "voronoi/winding_number.h"

namespace voronoi {

namespace {

using diagram::CellAnalysis;
using diagram::CellComplex;
using diagram::CellPoint;
using diagram::CellStatus;
using diagram::ElementCache;
using diagram::LeafPatch;
using diagram::LocalTriangle;
using diagram::PointKey;
using diagram::PointKeyHash;
using diagram::scene_diagonal;
using diagram::Solver;
using diagram::TraceEdge;

double elapsed(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// What one block of leaves produced, with block-local point indices.
struct BlockOutput {
  std::vector<CellPoint> points;
  std::vector<VoronoiSurface::Triangle> triangles;
  std::vector<VoronoiSurface::Segment> segments;
  std::vector<VoronoiSurface::Vertex> vertices;
  std::uint64_t surface = 0, canonical = 0, fallback = 0, failed_faces = 0, failed_cells = 0;
  std::uint64_t complex = 0;  // of the canonical ones, polygonized by their in-cell complex
  std::uint64_t patched = 0;  // of the fallback ones, by a patch
  // Per leaf polygonized by its corner labels, where its records end: a leaf whose complex
  // replaces them after (a neighbour's complex asked for it) is skipped when welding.
  struct Leaf {
    std::uint32_t leaf = 0;
    std::uint32_t triangles = 0, segments = 0, vertices = 0;  // ends
    bool fallback = false;
    bool complex = false;  // polygonized by its in-cell complex (or a patch)
    bool patch = false;
    int failed_faces = 0, failed_cells = 0;
  };
  std::vector<Leaf> leaves;

  void end_leaf(Leaf record) {
    record.triangles = static_cast<std::uint32_t>(triangles.size());
    record.segments = static_cast<std::uint32_t>(segments.size());
    record.vertices = static_cast<std::uint32_t>(vertices.size());
    leaves.push_back(record);
  }
};

using LocalKeys = diagram::PointIndex;

// Adds points to a block by key, returning their block-local indices; an exact point replaces
// a neighbour's estimate of the same key.
auto block_add(BlockOutput& out, LocalKeys& local) {
  return [&out, &local](const CellPoint& p) { return diagram::add_by_key(out.points, local, p); };
}

// The medial filter's inside test, sheet component by sheet component. A true sheet never
// crosses the surface (its points are at positive distance), so the triangles of one pair that
// are connected through edges off the surface lie all inside or all outside: each component is
// decided once, at the triangle farthest from the surface, and kept or dropped whole. Deciding
// triangle by triangle instead tears holes where fallback triangles graze the surface.
void keep_inside_sheets(VoronoiSurface& s, const PairFilter& filter, double tol) {
  const std::size_t n = s.triangles.size();
  UnionFind components(n);
  auto root = [&](std::uint32_t x) { return components.find(x); };
  std::unordered_map<PointKey, std::uint32_t, PointKeyHash> first;  // (pair, edge) -> triangle
  for (std::uint32_t t = 0; t < n; ++t) {
    const auto& T = s.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = T.v[k], v = T.v[(k + 1) % 3];
      if (s.points[u].distance <= tol && s.points[v].distance <= tol) continue;  // on the surface
      PointKey key;
      key.dim = 3;
      key.k = {T.a, T.b, std::min(u, v), std::max(u, v)};
      auto [it, inserted] = first.try_emplace(key, t);
      if (!inserted) components.unite(it->second, t);
    }
  }
  // Representative of each component: the triangle whose nearest corner is farthest away.
  std::vector<std::uint32_t> best(n, 0xFFFFFFFFu);
  auto clearance = [&](std::uint32_t t) {
    const auto& v = s.triangles[t].v;
    return std::min({s.points[v[0]].distance, s.points[v[1]].distance, s.points[v[2]].distance});
  };
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::uint32_t r = root(t);
    if (best[r] == 0xFFFFFFFFu || clearance(t) > clearance(best[r])) best[r] = t;
  }
  std::vector<char> inside(n, 0);
  for (std::uint32_t t = 0; t < n; ++t) {
    if (root(t) != t) continue;
    const auto& v = s.triangles[best[t]].v;
    inside[t] = filter.inside(
        (s.points[v[0]].position + s.points[v[1]].position + s.points[v[2]].position) / 3.0);
  }
  std::vector<VoronoiSurface::Triangle> kept;
  for (std::uint32_t t = 0; t < n; ++t) {
    if (inside[root(t)]) kept.push_back(s.triangles[t]);
  }
  s.triangles = std::move(kept);
  diagram::drop_unused_points(s);
}

// A leaf whose corner labels fail it (not canonical, or a kept pair hidden from its corners):
// refined, or at the depth limit polygonized from its in-cell complex or as a fallback.
bool corners_fail(const CellAnalysis& cell, CellStatus status) {
  if (status == CellStatus::kNotCanonical) return true;
  // No kept pair among the corner labels: a hidden one fails, unless one label is all the cell
  // holds (extras_dominated needs the points of two or more).
  return status == CellStatus::kNoSurface && !cell.corners_complete() &&
         !(cell.distinct() == 1 && cell.extras_dominated());
}

// A leaf the corner labels fail whose in-cell complex was accepted (or finds no kept sheet).
struct Candidate {
  std::uint32_t leaf = 0;  // index into grid.leaves()
  unsigned char incompatible = 0;
  std::array<PointKey, 4> faces{};  // the faces' element keys (CellComplex::face_key)
};

Candidate candidate(std::uint32_t leaf, const CellComplex& complex) {
  Candidate c;
  c.leaf = leaf;
  c.incompatible = static_cast<unsigned char>(complex.incompatible_faces());
  for (int f = 0; f < 4; ++f) c.faces[f] = complex.face_key(f);
  return c;
}

// A leaf polygonized by its corner labels into its block.
template <typename Add>
void emit_cell(std::uint32_t leaf, const CellAnalysis& cell, CellStatus status, int failed_faces,
               int failed_cells, const PairFilter& filter, Add& add,
               std::vector<LocalTriangle>& tris, BlockOutput& out) {
  ++out.surface;
  const bool fallback = status != CellStatus::kCanonical;
  if (fallback) {
    ++out.fallback;
  } else {
    ++out.canonical;
  }
  out.failed_faces += failed_faces;
  out.failed_cells += failed_cells;
  BlockOutput::Leaf record;
  record.leaf = leaf;
  record.fallback = fallback;
  record.failed_faces = failed_faces;
  record.failed_cells = failed_cells;
  tris.clear();
  cell.triangles(tris);
  for (const LocalTriangle& t : tris) {
    VoronoiSurface::Triangle T;
    for (int k = 0; k < 3; ++k) T.v[k] = add(cell.point(t.v[k]));
    T.a = t.a;
    T.b = t.b;
    T.fallback = fallback || !cell.point(t.v[0]).exact || !cell.point(t.v[1]).exact ||
                 !cell.point(t.v[2]).exact;
    out.triangles.push_back(T);
  }
  cell.segments([&](int x, int y, const std::array<SiteId, 3>& g) {
    if (!cell.keeps_any_of(g)) return;
    if (filter.kind() == VoronoiFilter::kMedial &&
        !filter.inside(0.5 * (cell.point(x).position + cell.point(y).position))) {
      return;
    }
    VoronoiSurface::Segment s;
    s.v = {add(cell.point(x)), add(cell.point(y))};
    s.sites = g;
    s.fallback = fallback || !cell.point(x).exact || !cell.point(y).exact;
    out.segments.push_back(s);
  });
  if (cell.distinct() == 4) {
    const auto g = cell.all_labels_sorted();
    const CellPoint& p = cell.point(CellAnalysis::kCellIndex);
    bool kept = false;
    for (int x = 0; x < 4; ++x) {
      for (int y = x + 1; y < 4; ++y) kept = kept || filter.keep(g[x], g[y]);
    }
    if (kept && filter.inside(p.position)) {
      out.vertices.push_back({add(p), g, fallback || !p.exact});
    }
  }
  out.end_leaf(record);
}

// A leaf's in-cell complex or patch into its block: the same records a canonical cell gives.
// A patch is a fallback leaf, all its records fallback.
template <typename Add, typename Segments, typename Vertices>
void emit_polygons(std::uint32_t leaf, bool patch, const std::vector<CellPoint>& pts,
                   const std::vector<LocalTriangle>& tris, const Segments& segments,
                   const Vertices& vertices, const PairFilter& filter, Add& add, BlockOutput& out) {
  ++out.surface;
  ++(patch ? out.fallback : out.canonical);
  ++(patch ? out.patched : out.complex);
  BlockOutput::Leaf record;
  record.leaf = leaf;
  record.complex = true;
  record.patch = patch;
  record.fallback = patch;
  for (const LocalTriangle& t : tris) {
    VoronoiSurface::Triangle T;
    for (int k = 0; k < 3; ++k) T.v[k] = add(pts[t.v[k]]);
    T.a = t.a;
    T.b = t.b;
    T.fallback = patch || !pts[t.v[0]].exact || !pts[t.v[1]].exact || !pts[t.v[2]].exact;
    out.triangles.push_back(T);
  }
  const bool medial = filter.kind() == VoronoiFilter::kMedial;
  for (const auto& s : segments) {
    if (medial && !filter.inside(0.5 * (pts[s.a].position + pts[s.b].position))) continue;
    VoronoiSurface::Segment seg;
    seg.v = {add(pts[s.a]), add(pts[s.b])};
    seg.sites = s.sites;
    seg.fallback = patch || !pts[s.a].exact || !pts[s.b].exact;
    out.segments.push_back(seg);
  }
  for (const auto& v : vertices) {
    if (medial && !filter.inside(pts[v.v].position)) continue;
    out.vertices.push_back({add(pts[v.v]), v.sites, patch || !pts[v.v].exact});
  }
  out.end_leaf(record);
}

template <typename Add>
void emit_complex(std::uint32_t leaf, const CellComplex& complex, const PairFilter& filter,
                  Add& add, BlockOutput& out) {
  emit_polygons(leaf, false, complex.points(), complex.triangles(), complex.segments(),
                complex.vertices(), filter, add, out);
}

// A leaf's corners in ascending keys: the order faces are numbered in (kFaces), as CellComplex
// orders them.
std::array<const Corner*, 4> corners_by_key(const CellView& v) {
  std::array<const Corner*, 4> c = v.corners;
  std::sort(c.begin(), c.end(), [](const Corner* a, const Corner* b) { return a->key < b->key; });
  return c;
}

// The leaf across face f of a leaf (faces in kFaces order over its corners in ascending keys),
// or Cell::kNone outside the domain.
std::uint32_t leaf_across(const TetGrid& grid, const CellView& v, int f) {
  const std::array<const Corner*, 4> c = corners_by_key(v);
  const int* fc = diagram::kFaces[f];
  const int opposite = 6 - fc[0] - fc[1] - fc[2];
  const Vec3& a = c[fc[0]]->position;
  const Vec3& b = c[fc[1]]->position;
  const Vec3& d = c[fc[2]]->position;
  Vec3 n = (b - a).cross(d - a);
  if (n.dot(c[opposite]->position - a) > 0.0) n = -n;
  const double edge = std::min({(b - a).norm(), (d - b).norm(), (a - d).norm()});
  return grid.locate((a + b + d) / 3.0 + 1e-3 * edge * n.normalized());
}

// A leaf's complex, and where the default limits refuse it, its complex under the wide ones:
// the extraction gets only leaves the refinement did not split, so few pay for that.
CellComplex leaf_complex(const PairFilter& filter, const Solver& solver, const CellView& v) {
  CellComplex complex(filter, solver, v.corners, v.labels);
  if (complex.status() != CellComplex::Status::kNotExact) return complex;
  return CellComplex(filter, solver, v.corners, v.labels, CellComplex::Limits::kWide);
}

// A complex the extraction polygonizes the leaf by (when its neighbours let it): accepted, or
// with no kept sheet.
bool kept(const CellComplex& complex) {
  return complex.status() == CellComplex::Status::kAccepted ||
         complex.status() == CellComplex::Status::kNoSurface;
}

// Candidates whose complex differs from the corner labels on a face ask the leaf across it to
// use its complex too, when that is accepted (or finds no surface), even if its corner labels
// would do: without it the candidate would fall back to its corner labels, and a candidate is
// often a large leaf whose refinement stopped because its complex was accepted. Grown to its
// closure (every leaf reachable that way), so the set does not depend on the order; sorted by
// leaf.
void grow_candidates(const TetGrid& grid, const PairFilter& filter, const Solver& solver,
                     std::vector<Candidate>& cands, BlockOutput& out) {
  LocalKeys local;
  auto add = block_add(out, local);
  const auto leaves = grid.leaves();
  const std::size_t first = cands.size();
  std::unordered_set<std::uint32_t> seen;  // cells known: candidates or tried
  for (const Candidate& c : cands) seen.insert(leaves[c.leaf]);
  std::vector<std::size_t> work;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    if (cands[i].incompatible) work.push_back(i);
  }
  while (!work.empty()) {
    const std::size_t i = work.back();
    work.pop_back();
    const CellView v = grid.view(leaves[cands[i].leaf]);
    for (int f = 0; f < 4; ++f) {
      if (!(cands[i].incompatible >> f & 1u)) continue;
      const std::uint32_t cell = leaf_across(grid, v, f);
      if (cell == Cell::kNone) {  // the domain's boundary: no neighbour to crack against
        cands[i].incompatible &= static_cast<unsigned char>(~(1u << f));
        continue;
      }
      if (!seen.insert(cell).second) continue;
      const CellView w = grid.view(cell);
      const CellComplex complex = leaf_complex(filter, solver, w);
      if (!kept(complex)) continue;
      const auto li = static_cast<std::uint32_t>(
          std::lower_bound(leaves.begin(), leaves.end(), cell) - leaves.begin());
      cands.push_back(candidate(li, complex));
      if (complex.status() != CellComplex::Status::kNoSurface) {
        emit_complex(li, complex, filter, add, out);
      }
      if (cands.back().incompatible) work.push_back(cands.size() - 1);
    }
  }
  std::sort(cands.begin() + static_cast<std::ptrdiff_t>(first), cands.end(),
            [](const Candidate& a, const Candidate& b) { return a.leaf < b.leaf; });
}

// A used complex's sheets, kept for the patches beside it.
struct Sheets {
  std::vector<CellPoint> points;
  std::vector<LocalTriangle> triangles;
};
using SheetCache = std::unordered_map<std::uint32_t, Sheets>;  // by cell

// A leaf's patch (diagram/leaf_patch.h): on each face what the leaf across puts there, its
// complex's sheets (from `complexes`) where `complex_across` has the face's bit (a neighbour
// that polygonizes by its complex), else the leaf's own corner labels'.
bool patch_of(const TetGrid& grid, const PairFilter& filter, const Solver& solver,
              std::uint32_t cell, const std::array<std::uint32_t, 4>& across,
              unsigned complex_across, const SheetCache& complexes, LeafPatch& out) {
  const CellView v = grid.view(cell);
  const std::array<const Corner*, 4> c = corners_by_key(v);
  std::vector<CellPoint> own;
  std::vector<LocalTriangle> own_tris;
  if (complex_across != 0xFu) {
    CellAnalysis analysis(solver, filter, v.corners, v.labels);
    analysis.solve();
    own.resize(CellAnalysis::kCellIndex + 1);
    for (std::size_t i = 0; i < own.size(); ++i) {
      own[i] = analysis.point(static_cast<int>(i));
      own[i].exact = own[i].exact && own[i].valid;  // a fallback leaf's point is an estimate
    }
    analysis.triangles(own_tris);
  }
  std::vector<TraceEdge> traces;
  for (int f = 0; f < 4; ++f) {
    const int* fc = diagram::kFaces[f];
    const std::array<CornerKey, 3> face{c[fc[0]]->key, c[fc[1]]->key, c[fc[2]]->key};
    if (complex_across >> f & 1u) {
      const Sheets& n = complexes.at(across[f]);
      face_traces(n.points, n.triangles, face, traces);
    } else {
      face_traces(own, own_tris, face, traces);
    }
  }
  std::array<SiteId, 4> labels;
  for (int i = 0; i < 4; ++i) labels[i] = filter.carriers().representative(v.corners[i]->site);
  return build_patch(solver, filter, v.corners, labels, traces, out);
}

// Which candidates polygonize by their complex, and the patches that let them. A candidate's
// complex that differs from the corner labels on a face needs the leaf across to use its
// complex too, or a patch taking the complex's sheets there. Where a patch does not close,
// its leaf keeps its corner labels and the complexes that needed it are not used: their leaves
// in turn get patches where other complexes need them. Run to its fixpoint (complexes are only
// taken out, so it ends), every round over the whole set: the result does not depend on the
// order. Returns per candidate whether its complex is used; `patches` gets (cell, patch) in
// cell order.
std::vector<char> plan_complexes(const TetGrid& grid, const PairFilter& filter,
                                 const Solver& solver, int threads,
                                 const std::vector<Candidate>& cands,
                                 std::vector<std::pair<std::uint32_t, LeafPatch>>& patches) {
  const auto leaves = grid.leaves();
  std::vector<char> used(cands.size(), 1);
  std::unordered_map<std::uint32_t, std::size_t> of;  // cell -> candidate
  for (std::size_t i = 0; i < cands.size(); ++i) of.emplace(leaves[cands[i].leaf], i);
  struct Need {
    std::array<std::uint32_t, 4> across{};
    std::array<PointKey, 4> faces{};  // as Candidate::faces
    unsigned mask = 0;                // faces whose neighbour uses its complex
    bool built = false, closed = false;
    LeafPatch patch;
  };
  std::map<std::uint32_t, Need> needs;  // by cell
  SheetCache complexes;
  // The leaves across the candidates' incompatible faces, found once.
  std::vector<std::pair<std::size_t, std::uint32_t>> across_incompatible;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    if (cands[i].incompatible == 0) continue;
    const CellView v = grid.view(leaves[cands[i].leaf]);
    for (int f = 0; f < 4; ++f) {
      if (!(cands[i].incompatible >> f & 1u)) continue;
      const std::uint32_t cell = leaf_across(grid, v, f);
      if (cell != Cell::kNone) across_incompatible.emplace_back(i, cell);
    }
  }
  for (;;) {
    // The leaves a used complex needs: across its incompatible faces, not using their own.
    std::set<std::uint32_t> needed;
    for (const auto& [i, cell] : across_incompatible) {
      if (!used[i]) continue;
      const auto it = of.find(cell);
      if (it == of.end() || !used[it->second]) needed.insert(cell);
    }
    std::vector<std::uint32_t> build;
    for (std::uint32_t cell : needed) {
      auto [it, fresh] = needs.try_emplace(cell);
      Need& n = it->second;
      if (fresh) {
        const CellView v = grid.view(cell);
        const std::array<const Corner*, 4> c = corners_by_key(v);
        for (int f = 0; f < 4; ++f) {
          n.across[f] = leaf_across(grid, v, f);
          n.faces[f] = CellComplex::face_key(c, f);
        }
      }
      unsigned mask = 0;
      for (int f = 0; f < 4; ++f) {
        const auto c = n.across[f] == Cell::kNone ? of.end() : of.find(n.across[f]);
        if (c != of.end() && used[c->second]) mask |= 1u << f;
      }
      if (!n.built || n.mask != mask) {
        n.mask = mask;
        build.push_back(cell);
      }
    }
    // The complexes beside them, each built once.
    std::vector<std::uint32_t> fresh;
    for (std::uint32_t cell : build) {
      const Need& n = needs.at(cell);
      for (int f = 0; f < 4; ++f) {
        if ((n.mask >> f & 1u) && !complexes.contains(n.across[f])) fresh.push_back(n.across[f]);
      }
    }
    std::sort(fresh.begin(), fresh.end());
    fresh.erase(std::unique(fresh.begin(), fresh.end()), fresh.end());
    std::vector<Sheets> sheets(fresh.size());
    auto work = [&] {
      tbb::parallel_for(std::size_t(0), fresh.size(), [&](std::size_t k) {
        const CellComplex complex = leaf_complex(filter, solver, grid.view(fresh[k]));
        sheets[k] = {complex.points(), complex.triangles()};
      });
      for (std::size_t k = 0; k < fresh.size(); ++k)
        complexes.emplace(fresh[k], std::move(sheets[k]));
      tbb::parallel_for(std::size_t(0), build.size(), [&](std::size_t k) {
        Need& n = needs.at(build[k]);
        n.closed = patch_of(grid, filter, solver, build[k], n.across, n.mask, complexes, n.patch);
        n.built = true;
      });
    };
    run_with_threads(threads, work);
    // A patch that does not close: the complexes that needed it are not used.
    bool changed = false;
    for (std::uint32_t cell : needed) {
      const Need& n = needs.at(cell);
      if (n.closed) continue;
      for (int f = 0; f < 4; ++f) {
        if (!(n.mask >> f & 1u)) continue;
        // The neighbour's face toward it, by key: one where the complex matches the corner
        // labels needs nothing.
        const std::size_t i = of.at(n.across[f]);
        for (int g = 0; g < 4; ++g) {
          if ((cands[i].incompatible >> g & 1u) && cands[i].faces[g] == n.faces[f]) {
            used[i] = 0;
            changed = true;
          }
        }
      }
    }
    if (!changed) {
      for (std::uint32_t cell : needed) patches.emplace_back(cell, std::move(needs.at(cell).patch));
      return used;
    }
  }
}

}  // namespace

std::function<bool(const CellView&)> voronoi_refinement(const PairFilter& filter,
                                                        const PolygonizeTolerances& tol,
                                                        double tolerance) {
  const double L = scene_diagonal(filter.sites());
  const double abs_tol = tol.residual * L;
  const double sheet_tol = tolerance * L;
  return [&filter, abs_tol, sheet_tol](const CellView& v) {
    if (v.labels.size() < 2 || !filter.keeps_any(v.labels)) return false;
    if (!filter.cell_may_hold(v)) return false;
    Solver solver(filter.sites(), abs_tol, &filter.carriers());
    CellAnalysis cell(solver, filter, v.corners, v.labels);
    if (cell.extras_may_be_dominated()) {
      const CellStatus status = cell.solve();
      if (!corners_fail(cell, status)) {
        return status == CellStatus::kCanonical && cell.sheet_deviation() > sheet_tol;
      }
    }
    // The corner labels fail the cell: its in-cell complex, when accepted, has every point
    // exact, and refines only while a curved sheet's chords are off by more than the tolerance.
    // (One that differs from the corner labels on a face needs no more: where the leaf across
    // cannot use its own complex, it gets a patch.)
    const CellComplex complex(filter, solver, v.corners, v.labels);
    if (complex.status() == CellComplex::Status::kNoSurface) return false;
    return complex.status() != CellComplex::Status::kAccepted || complex.deviation() > sheet_tol;
  };
}

namespace {

VoronoiResult extract(const TetGrid& grid, const PairFilter& filter,
                      const PolygonizeOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const Solver solver(filter.sites(), options.tolerances.residual * scene_diagonal(filter.sites()),
                      &filter.carriers());
  const auto leaves = grid.leaves();
  constexpr std::size_t kBlock = 512;
  const std::size_t nblocks = (leaves.size() + kBlock - 1) / kBlock;
  // Per block of leaves: what their corner labels give, and what the complexes of the candidates
  // among them give (kept or not once their neighbours are known); then what the candidates
  // grown from them give (in the order the serial growth finds them), and the corner labels of
  // the candidates that are not kept. Welded in that order, the blocks in leaf order: the
  // numbering depends only on the grid.
  std::vector<BlockOutput> blocks(2 * nblocks + 2);
  std::vector<std::vector<Candidate>> block_cands(nblocks);
  auto work = [&] {
    tbb::parallel_for(std::size_t(0), nblocks, [&](std::size_t bi) {
      BlockOutput& out = blocks[bi];
      BlockOutput& complexes = blocks[nblocks + bi];
      LocalKeys local, local_complexes;
      auto add = block_add(out, local);
      auto add_complex = block_add(complexes, local_complexes);
      std::vector<LocalTriangle> tris;
      ElementCache cache;
      const std::size_t end = std::min(leaves.size(), (bi + 1) * kBlock);
      for (std::size_t li = bi * kBlock; li < end; ++li) {
        const CellView v = grid.view(leaves[li]);
        CellAnalysis cell(solver, filter, v.corners, v.labels, &cache);
        int ff = 0, fc = 0;
        const CellStatus status = cell.solve(&ff, &fc);
        if (corners_fail(cell, status)) {
          const CellComplex complex = leaf_complex(filter, solver, v);
          if (kept(complex)) {
            block_cands[bi].push_back(candidate(static_cast<std::uint32_t>(li), complex));
            if (complex.status() != CellComplex::Status::kNoSurface) {
              emit_complex(static_cast<std::uint32_t>(li), complex, filter, add_complex, complexes);
            }
            continue;
          }
        }
        if (status == CellStatus::kNoSurface) continue;
        emit_cell(static_cast<std::uint32_t>(li), cell, status, ff, fc, filter, add, tris, out);
      }
    });
  };
  run_with_threads(options.threads, work);
  std::vector<Candidate> cands;
  for (auto& bc : block_cands) cands.insert(cands.end(), bc.begin(), bc.end());
  const std::size_t first_pass = cands.size();
  grow_candidates(grid, filter, solver, cands, blocks[2 * nblocks]);
  std::vector<std::pair<std::uint32_t, LeafPatch>> patches;
  const std::vector<char> usable =
      plan_complexes(grid, filter, solver, options.threads, cands, patches);
  // Leaves whose complex is not used; leaves whose corner labels are replaced (grown
  // candidates whose complex is used, patched leaves).
  std::vector<std::uint32_t> dropped, replaced;
  std::vector<std::size_t> redo;  // first-pass candidates to polygonize by corner labels
  std::vector<std::uint32_t> patched;
  {
    // The patches, after the grown candidates.
    BlockOutput& out = blocks[2 * nblocks + 1];
    LocalKeys local;
    auto add = block_add(out, local);
    for (const auto& [cell, p] : patches) {
      const auto li = static_cast<std::uint32_t>(
          std::lower_bound(leaves.begin(), leaves.end(), cell) - leaves.begin());
      emit_polygons(li, true, p.points, p.triangles, p.segments, p.vertices, filter, add, out);
      replaced.push_back(li);
      patched.push_back(li);
    }
  }
  for (std::size_t i = 0; i < cands.size(); ++i) {
    if (usable[i]) {
      if (i >= first_pass) replaced.push_back(cands[i].leaf);
      continue;
    }
    dropped.push_back(cands[i].leaf);
    if (i < first_pass && !std::binary_search(patched.begin(), patched.end(), cands[i].leaf)) {
      redo.push_back(i);
    }
  }
  std::sort(dropped.begin(), dropped.end());
  std::sort(replaced.begin(), replaced.end());
  const std::size_t nredo = (redo.size() + kBlock - 1) / kBlock;
  blocks.resize(2 * nblocks + 2 + nredo);
  auto deferred = [&] {
    tbb::parallel_for(std::size_t(0), nredo, [&](std::size_t bi) {
      BlockOutput& out = blocks[2 * nblocks + 2 + bi];
      LocalKeys local;
      auto add = block_add(out, local);
      std::vector<LocalTriangle> tris;
      const std::size_t end = std::min(redo.size(), (bi + 1) * kBlock);
      for (std::size_t k = bi * kBlock; k < end; ++k) {
        const std::uint32_t li = cands[redo[k]].leaf;
        const CellView v = grid.view(leaves[li]);
        CellAnalysis cell(solver, filter, v.corners, v.labels);
        int ff = 0, fc = 0;
        const CellStatus status = cell.solve(&ff, &fc);
        if (status != CellStatus::kNoSurface)
          emit_cell(li, cell, status, ff, fc, filter, add, tris, out);
      }
    });
  };
  run_with_threads(options.threads, deferred);

  // Weld blocks in order by global keys.
  VoronoiSurface surface;
  std::unordered_map<PointKey, std::uint32_t, PointKeyHash> global;
  PolygonizeStats st;
  std::vector<std::uint32_t> remap;
  auto skipped = [&](const BlockOutput::Leaf& r) {
    if (r.patch) return false;
    const auto& set = r.complex ? dropped : replaced;
    return std::binary_search(set.begin(), set.end(), r.leaf);
  };
  bool any_skipped = false;
  for (BlockOutput& b : blocks) {
    if (std::any_of(b.leaves.begin(), b.leaves.end(), skipped)) {
      // Drop the records of skipped leaves (and their counts).
      any_skipped = true;
      std::vector<VoronoiSurface::Triangle> tris;
      std::vector<VoronoiSurface::Segment> segs;
      std::vector<VoronoiSurface::Vertex> verts;
      std::uint32_t t0 = 0, s0 = 0, v0 = 0;
      for (const BlockOutput::Leaf& r : b.leaves) {
        if (!skipped(r)) {
          tris.insert(tris.end(), b.triangles.begin() + t0, b.triangles.begin() + r.triangles);
          segs.insert(segs.end(), b.segments.begin() + s0, b.segments.begin() + r.segments);
          verts.insert(verts.end(), b.vertices.begin() + v0, b.vertices.begin() + r.vertices);
        } else {
          --b.surface;
          --(r.fallback ? b.fallback : b.canonical);
          if (r.complex && !r.fallback) --b.complex;
          if (r.patch) --b.patched;
          b.failed_faces -= r.failed_faces;
          b.failed_cells -= r.failed_cells;
        }
        t0 = r.triangles;
        s0 = r.segments;
        v0 = r.vertices;
      }
      b.triangles = std::move(tris);
      b.segments = std::move(segs);
      b.vertices = std::move(verts);
    }
    remap.resize(b.points.size());
    for (std::size_t i = 0; i < b.points.size(); ++i) {
      const CellPoint& p = b.points[i];
      auto [it, inserted] =
          global.try_emplace(p.key, static_cast<std::uint32_t>(surface.points.size()));
      if (inserted) {
        surface.points.push_back({p.position, p.distance, p.origin, p.exact});
      } else if (p.exact && !surface.points[it->second].exact) {
        surface.points[it->second] = {p.position, p.distance, p.origin, p.exact};
      }
      remap[i] = it->second;
    }
    for (VoronoiSurface::Triangle t : b.triangles) {
      for (auto& v : t.v) v = remap[v];
      surface.triangles.push_back(t);
    }
    for (VoronoiSurface::Segment seg : b.segments) {
      for (auto& v : seg.v) v = remap[v];
      surface.segments.push_back(seg);
    }
    for (VoronoiSurface::Vertex v : b.vertices) {
      v.v = remap[v.v];
      surface.vertices.push_back(v);
    }
    st.surface_cells += b.surface;
    st.canonical_cells += b.canonical;
    st.complex_cells += b.complex;
    st.patched_cells += b.patched;
    st.fallback_cells += b.fallback;
    st.failed_face_solves += b.failed_faces;
    st.failed_cell_solves += b.failed_cells;
  }
  if (any_skipped) diagram::drop_unused_points(surface);  // the skipped leaves' points
  if (filter.kind() == VoronoiFilter::kMedial) keep_inside_sheets(surface, filter, solver.tol());
  st.grid_triangles = surface.triangles.size();
  if (options.merge_planar_sheets) {
    // Boundary runs straight within 1e-6 L: far below any tolerance a user asks, and above the
    // facet angle tolerance's kinks (a facet's faces are coplanar within 1e-6).
    const auto merged = diagram::merge_planar_sheets(surface, filter.sites(),
                                                     1e-6 * scene_diagonal(filter.sites()));
    st.planar_sheets = merged.sheets;
  }
  st.cells = grid.cells().size();
  st.leaves = leaves.size();
  st.triangles = surface.triangles.size();
  st.segments = surface.segments.size();
  st.vertices = surface.vertices.size();
  st.seconds_extract = elapsed(t0);
  st.seconds_total = st.seconds_extract;
  VoronoiResult result;
  result.surface = std::move(surface);
  result.stats = st;
  return result;
}

VoronoiResult diagram_of(const SiteSet& sites, const VoronoiOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (Error e = check_options(options); !e.ok()) {
    VoronoiResult failed;
    failed.error = std::move(e);
    return failed;
  }
  TetGridOptions g = grid_options(options);
  // What the options ask the memory to hold: the root tetrahedra, 6 per base cube, times the
  // 2^max_depth leaves per root of a uniform grid.
  const GridLayout layout = grid_layout(sites, g);
  const double roots = 6.0 * layout.cubes[0] * layout.cubes[1] * layout.cubes[2];
  if (const double cells = options.uniform ? roots * std::ldexp(2.0, options.max_depth) : roots;
      cells > 2.0e9) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", cells);
    VoronoiResult failed;
    failed.error =
        make_error(Status::kInvalidArgument, std::string("the grid would need about ") + buf +
                                                 " cells (more than 2e9): lower the resolution" +
                                                 (options.uniform ? " or max-depth" : ""));
    return failed;
  }
  // The medial filter's inside test: the certified generalized winding number.
  std::unique_ptr<WindingNumber> wn;
  if (options.filter == VoronoiFilter::kMedial) wn = std::make_unique<WindingNumber>(sites);
  const PairFilter filter(sites, options.filter, wn.get(), options.facet_angle_tolerance);
  if (options.uniform) {
    g.refine = [](const CellView&) { return true; };
  } else {
    g.refine = voronoi_refinement(filter, options.polygonize.tolerances, options.tolerance);
  }
  g.max_cells = options.max_cells;
  const TetGrid grid(sites, g);
  if (grid.budget_reached()) {
    VoronoiResult failed;
    failed.error =
        make_error(Status::kInvalidArgument,
                   "the refinement would take the grid past " + std::to_string(options.max_cells) +
                       " cells (" + std::to_string(grid.cells().size()) +
                       " made): lower the resolution or max-depth, raise the "
                       "tolerance or the memory budget");
    return failed;
  }
  const double seconds_grid = elapsed(t0);
  VoronoiResult result = extract(grid, filter, options.polygonize);
  result.stats.seconds_grid = seconds_grid;
  result.stats.seconds_total = elapsed(t0);
  return result;
}

}  // namespace

TetGridOptions grid_options(const VoronoiOptions& options) {
  TetGridOptions g;
  g.domain = options.domain;
  g.margin = options.margin;
  g.stagger = options.stagger;
  g.base_cubes = std::max(1, options.resolution);
  g.max_depth = options.max_depth;
  g.threads = options.polygonize.threads;
  return g;
}

Error check_options(const VoronoiOptions& o) {
  auto bad = [](std::string message) {
    return make_error(Status::kInvalidArgument, std::move(message));
  };
  auto got = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(", got ") + buf;
  };
  if (o.resolution < 1) {
    return bad("resolution must be >= 1 (base cubes along the longest domain axis)" +
               got(o.resolution));
  }
  if (o.max_depth < 0 || o.max_depth > 60) {
    return bad(
        "max-depth must be in [0, 60] (bisections below a base cube's tetrahedra, 3 per "
        "halving)" +
        got(o.max_depth));
  }
  if (!(o.margin >= 0.0) || !std::isfinite(o.margin)) {
    return bad("margin must be a finite number >= 0 (relative to the bbox diagonal L)" +
               got(o.margin));
  }
  if (!o.domain.isEmpty() && (!o.domain.min().allFinite() || !o.domain.max().allFinite() ||
                              !(o.domain.min().array() < o.domain.max().array()).all())) {
    return bad("the domain must be finite with each min < max");
  }
  if (o.polygonize.threads < 0 || o.polygonize.threads > kMaxThreads) {
    return bad("threads must be in [0, " + std::to_string(kMaxThreads) + "] (0: all cores)" +
               got(o.polygonize.threads));
  }
  if (!(o.facet_angle_tolerance >= 0.0) || !std::isfinite(o.facet_angle_tolerance)) {
    return bad("facet angle tolerance must be a finite number >= 0" + got(o.facet_angle_tolerance));
  }
  if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance)) {
    return bad("tolerance must be a finite number > 0 (relative to the bbox diagonal L)" +
               got(o.tolerance));
  }
  const double r = o.polygonize.tolerances.residual;
  if (!(r > 0.0) || !std::isfinite(r)) {
    return bad("the residual tolerance must be a finite number > 0" + got(r));
  }
  return {};
}

VoronoiResult polygonize(const TetGrid& grid, const PairFilter& filter,
                         const PolygonizeOptions& options) {
  return no_throw<VoronoiResult>([&] { return extract(grid, filter, options); });
}

VoronoiResult voronoi_diagram(const SiteSet& sites, const VoronoiOptions& options) {
  return no_throw<VoronoiResult>([&] { return diagram_of(sites, options); });
}

}  // namespace voronoi
