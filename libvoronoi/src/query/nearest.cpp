#include "voronoi/nearest.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <tbb/parallel_for.h>

#include "voronoi/detail/threads.h"
#include "voronoi/tet_grid.h"
#include "voronoi/winding_number.h"

namespace voronoi {

namespace {

Nearest finish(const SiteSet& sites, const SiteCandidate& b) {
  Nearest n;
  n.distance = std::sqrt(b.sq);
  n.signed_distance = n.distance;
  n.closest = b.point;
  n.site = b.site;
  n.kind = b.kind;
  n.triangle = sites.site(b.site).triangle;
  n.object = sites.owner(b.site);
  return n;
}

}  // namespace

Error check_options(const NearestOptions& options) {
  if (options.threads < 0 || options.threads > kMaxThreads) {
    return make_error(Status::kInvalidArgument,
                      "threads must be in [0, " + std::to_string(kMaxThreads) +
                          "] (0: all cores), got " + std::to_string(options.threads));
  }
  if (options.grid_max_depth < 0 || options.grid_max_depth > 60) {
    return make_error(Status::kInvalidArgument, "grid_max_depth must be in [0, 60], got " +
                                                    std::to_string(options.grid_max_depth));
  }
  return {};
}

Nearest nearest_brute_force(const SiteSet& sites, const Vec3& p) {
  SiteCandidate b;
  for (SiteId id = 0; id < sites.size(); ++id) sites.offer(b, id, p);
  return finish(sites, b);
}

double winding_number_brute_force(const SiteSet& sites, const Vec3& p) {
  double sum = 0.0;
  for (SiteId f = sites.first_face(); f < sites.size(); ++f) {
    const auto& v = sites.site(f).v;
    sum += solid_angle(p, sites.point(v[0]), sites.point(v[1]), sites.point(v[2]));
  }
  return sum / (4.0 * std::numbers::pi);
}

// BVH over site bounding boxes: median split on the longest axis of the centroids.
struct NearestQuery::Impl {
  struct Node {
    Eigen::AlignedBox3d box;
    std::uint32_t first;  // leaf: first index into order; inner: index of the left child
    std::uint32_t count;  // leaf: number of sites; inner: 0 (right child = left + 1)
  };
  std::vector<Node> nodes;
  std::vector<SiteId> order;
  std::unique_ptr<WindingNumber> winding;  // when signs come from the winding number
  std::unique_ptr<TetGrid> grid;           // when NearestOptions::use_grid
  static constexpr std::uint32_t kLeafSize = 4;

  static double box_sq(const Eigen::AlignedBox3d& b, const Vec3& p) {
    return b.squaredExteriorDistance(p);
  }

  void build(const SiteSet& sites) {
    const std::size_t n = sites.size();
    order.resize(n);
    std::vector<Eigen::AlignedBox3d> boxes(n);
    std::vector<Vec3> centroid(n);
    for (SiteId id = 0; id < n; ++id) {
      const Site& s = sites.site(id);
      const int corners = s.kind == SiteKind::kVertex ? 1 : (s.kind == SiteKind::kEdge ? 2 : 3);
      for (int i = 0; i < corners; ++i) boxes[id].extend(sites.point(s.v[i]));
      centroid[id] = boxes[id].center();
      order[id] = id;
    }
    nodes.reserve(2 * n / kLeafSize + 2);
    nodes.push_back({});
    struct Task { std::uint32_t node, begin, end; };
    std::vector<Task> stack{{0, 0, static_cast<std::uint32_t>(n)}};
    while (!stack.empty()) {
      const Task t = stack.back();
      stack.pop_back();
      Eigen::AlignedBox3d box, cbox;
      for (std::uint32_t i = t.begin; i < t.end; ++i) {
        box.extend(boxes[order[i]]);
        cbox.extend(centroid[order[i]]);
      }
      nodes[t.node].box = box;
      if (t.end - t.begin <= kLeafSize) {
        nodes[t.node].first = t.begin;
        nodes[t.node].count = t.end - t.begin;
        continue;
      }
      int axis;
      (cbox.max() - cbox.min()).maxCoeff(&axis);
      const std::uint32_t mid = t.begin + (t.end - t.begin) / 2;
      std::nth_element(order.begin() + t.begin, order.begin() + mid, order.begin() + t.end,
                       [&](SiteId a, SiteId b) {
                         const double ca = centroid[a][axis], cb = centroid[b][axis];
                         return ca != cb ? ca < cb : a < b;
                       });
      const auto left = static_cast<std::uint32_t>(nodes.size());
      nodes.push_back({});
      nodes.push_back({});
      nodes[t.node].first = left;
      nodes[t.node].count = 0;
      stack.push_back({left + 1, mid, t.end});
      stack.push_back({left, t.begin, mid});
    }
  }

  void near(const Eigen::AlignedBox3d& box, double radius, std::vector<SiteId>& out) const {
    const double r2 = radius * radius;
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes[stack[--top]];
      // Squared distance between two boxes: per axis gap.
      const Vec3 gap = (box.min() - node.box.max()).cwiseMax(node.box.min() - box.max()).cwiseMax(0.0);
      if (gap.squaredNorm() > r2) continue;
      if (node.count > 0) {
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) out.push_back(order[i]);
      } else {
        stack[top++] = node.first;
        stack[top++] = node.first + 1;
      }
    }
  }

  SiteCandidate query(const SiteSet& sites, const Vec3& p) const {
    SiteCandidate b;
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes[stack[--top]];
      if (box_sq(node.box, p) > b.sq) continue;  // '>' keeps exact ties: they need the tie-break
      if (node.count > 0) {
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
          sites.offer(b, order[i], p);
        }
        continue;
      }
      const double dl = box_sq(nodes[node.first].box, p);
      const double dr = box_sq(nodes[node.first + 1].box, p);
      // Push the farther child first so the nearer one is searched first.
      if (dl <= dr) {
        if (dr <= b.sq) stack[top++] = node.first + 1;
        if (dl <= b.sq) stack[top++] = node.first;
      } else {
        if (dl <= b.sq) stack[top++] = node.first;
        if (dr <= b.sq) stack[top++] = node.first + 1;
      }
    }
    return b;
  }
};

NearestQuery::NearestQuery(const SiteSet& sites, SignMethod sign, const NearestOptions& options)
    : impl_(std::make_unique<Impl>()), sites_(&sites), sign_(sign) {
  impl_->build(sites);
  if (options.use_grid && sites.size() > 0) {
    TetGridOptions g;
    g.max_depth = options.grid_max_depth;
    g.threads = options.threads;
    const std::size_t most = std::max<std::size_t>(1, options.grid_max_labels);
    g.refine = [most](const CellView& v) { return v.labels.size() > most && !v.exact(); };
    impl_->grid = std::make_unique<TetGrid>(sites, g);
  }
  if (sign == SignMethod::kWindingNumber) impl_->winding = std::make_unique<WindingNumber>(sites);
}
NearestQuery::~NearestQuery() = default;
NearestQuery::NearestQuery(NearestQuery&&) noexcept = default;
NearestQuery& NearestQuery::operator=(NearestQuery&&) noexcept = default;

Nearest NearestQuery::nearest_unsigned(const Vec3& p) const {
  if (impl_->grid) {
    const std::uint32_t leaf = impl_->grid->locate(p);
    if (leaf != Cell::kNone) {
      // The leaf's set holds the label of every point of the leaf (sound labeling), so the
      // minimum over it is the brute-force answer, bit for bit.
      return finish(*sites_,
                    sites_->nearest_among(impl_->grid->labels(impl_->grid->cells()[leaf]), p));
    }
  }
  return finish(*sites_, impl_->query(*sites_, p));
}

int NearestQuery::side(const Vec3& p, const Nearest& n) const {
  if (n.distance == 0.0) return 0;
  if (sign_ == SignMethod::kPseudonormal) {
    const double s = (p - n.closest).dot(sites_->pseudonormal(n.site));
    return s < 0.0 ? -1 : 1;
  }
  return impl_->winding->inside(p) ? -1 : 1;
}

Nearest NearestQuery::nearest(const Vec3& p) const {
  Nearest n = nearest_unsigned(p);
  n.signed_distance = side(p, n) < 0 ? -n.distance : n.distance;
  return n;
}

std::vector<SiteId> NearestQuery::sites_near(const Eigen::AlignedBox3d& box, double radius) const {
  std::vector<SiteId> out;
  impl_->near(box, radius, out);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Nearest> NearestQuery::nearest(std::span<const Vec3> points) const {
  std::vector<Nearest> out(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) out[i] = nearest(points[i]);
                    });
  return out;
}

}  // namespace voronoi

