// Embree 3 as a benchmark peer (apps/bench/peer_embree.h).
#include "bench/peer_embree.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "voronoi/geometry.h"

namespace vorotet_bench {

namespace {

struct Query {
  const voronoi::Scene* scene;
  voronoi::Vec3 p;
  EmbreePeer::Answer best;
  float pad;
};

bool callback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<Query*>(args->userPtr);
  const std::uint32_t t = args->primID;
  const auto& tri = q->scene->triangles[t];
  const auto& V = q->scene->vertices;
  const voronoi::TriangleClosest c =
      voronoi::closest_on_triangle(q->p, V[tri[0]], V[tri[1]], V[tri[2]]);
  if (c.sq_distance < q->best.sq || (c.sq_distance == q->best.sq && t < q->best.triangle)) {
    q->best = {c.sq_distance, t, c.point};
    const float r = std::nextafter(static_cast<float>(std::sqrt(c.sq_distance)),
                                   std::numeric_limits<float>::infinity());
    if (r + q->pad < args->query->radius) {
      args->query->radius = r + q->pad;
      return true;
    }
  }
  return false;
}

}  // namespace

EmbreePeer::EmbreePeer(const voronoi::Scene& s, int threads) : scene_(&s) {
  const std::string config = "threads=" + std::to_string(std::max(1, threads));
  device_ = rtcNewDevice(config.c_str());
  rtc_ = rtcNewScene(device_);
  RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), s.vertices.size()));
  double scale = 0.0;
  for (std::size_t i = 0; i < s.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(s.vertices[i][k]);
    scale = std::max(scale, s.vertices[i].cwiseAbs().maxCoeff());
  }
  auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), s.triangles.size()));
  for (std::size_t i = 0; i < s.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) t[3 * i + k] = s.triangles[i][k];
  }
  rtcCommitGeometry(g);
  rtcAttachGeometry(rtc_, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(rtc_);
  pad_ = static_cast<float>(1e-6 * (scale + s.diagonal()));
}

EmbreePeer::~EmbreePeer() {
  rtcReleaseScene(rtc_);
  rtcReleaseDevice(device_);
}

EmbreePeer::Answer EmbreePeer::closest(const voronoi::Vec3& p) const {
  Query q{scene_, p, {}, pad_};
  RTCPointQuery pq;
  pq.x = static_cast<float>(p.x());
  pq.y = static_cast<float>(p.y());
  pq.z = static_cast<float>(p.z());
  pq.time = 0.0f;
  pq.radius = std::numeric_limits<float>::infinity();
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(rtc_, &pq, &ctx, &callback, &q);
  return q.best;
}

double EmbreePeer::distance(const voronoi::Vec3& p) const { return std::sqrt(closest(p).sq); }

}  // namespace vorotet_bench
