// Embree 3 scene over the world mesh. One triangle geometry; the scene is ROBUST so rays do not
// slip through shared edges of the procedural sheet (a LiDAR would see holes that are not there).
#include "saflip/sim/world/world.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <thread>
#include <vector>

namespace saflip::sim {
namespace {

void on_embree_error(void* user, RTCError code, const char* message) {
  auto* text = static_cast<std::string*>(user);
  if (text->empty()) {
    *text = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "");
  }
}

void fill_ray(const Ray& in, RTCRayHit& rh) {
  rh.ray.org_x = in.origin_m.x();
  rh.ray.org_y = in.origin_m.y();
  rh.ray.org_z = in.origin_m.z();
  rh.ray.dir_x = in.direction.x();
  rh.ray.dir_y = in.direction.y();
  rh.ray.dir_z = in.direction.z();
  rh.ray.tnear = in.t_min;
  rh.ray.tfar = in.t_max;
  rh.ray.time = 0.0F;
  rh.ray.mask = 0xFFFFFFFFU;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

struct NearestQuery {
  const TriangleMesh* mesh;
  Eigen::Vector3d p;
  SurfacePoint best;
};

bool nearest_callback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<NearestQuery*>(args->userPtr);
  const auto& t = q->mesh->triangles[args->primID];
  const auto& v = q->mesh->vertices_m;
  const Eigen::Vector3d c =
      closest_point_on_triangle(q->p, v[t[0]].cast<double>(), v[t[1]].cast<double>(), v[t[2]].cast<double>());
  const double d = (c - q->p).norm();
  if (d < q->best.distance_m) {
    q->best = {c, d, args->primID};
    args->query->radius = static_cast<float>(d);
    return true;  // the search radius shrank
  }
  return false;
}

}  // namespace

struct World::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<Eigen::Vector3f> normals;
  std::string embree_error;

  ~Impl() {
    if (scene != nullptr) {
      rtcReleaseScene(scene);
    }
    if (device != nullptr) {
      rtcReleaseDevice(device);
    }
  }
};

World::~World() = default;

std::unique_ptr<World> World::create(TriangleMesh mesh, std::string& error) {
  std::string why;
  if (!mesh.validate(why)) {
    error = "world mesh: " + why;
    return nullptr;
  }
  std::unique_ptr<World> w(new World());
  w->mesh_ = std::move(mesh);
  w->impl_ = std::make_unique<Impl>();
  Impl& im = *w->impl_;
  im.device = rtcNewDevice(nullptr);
  if (im.device == nullptr) {
    error =
        "Embree: cannot create a device (error " + std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")";
    return nullptr;
  }
  rtcSetDeviceErrorFunction(im.device, on_embree_error, &im.embree_error);
  const TriangleMesh& m = w->mesh_;
  RTCGeometry geom = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree-owned buffers: they come padded as its SIMD loads need (shared ones would not be).
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), m.vertices_m.size()));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), m.triangles.size()));
  if (vb == nullptr || ib == nullptr) {
    rtcReleaseGeometry(geom);
    error = "Embree: cannot allocate geometry buffers: " + im.embree_error;
    return nullptr;
  }
  for (std::size_t i = 0; i < m.vertices_m.size(); ++i) {
    vb[3 * i] = m.vertices_m[i].x();
    vb[3 * i + 1] = m.vertices_m[i].y();
    vb[3 * i + 2] = m.vertices_m[i].z();
  }
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      ib[3 * i + k] = m.triangles[i][k];
    }
  }
  rtcCommitGeometry(geom);
  im.scene = rtcNewScene(im.device);
  rtcSetSceneFlags(im.scene, RTC_SCENE_FLAG_ROBUST);
  rtcAttachGeometry(im.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(im.scene);
  if (!im.embree_error.empty()) {
    error = im.embree_error;
    return nullptr;
  }
  im.normals.resize(m.triangles.size());
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    im.normals[i] = m.normal(i).cast<float>();
  }
  return w;
}

RayHit World::cast(const Ray& ray) const {
  RTCIntersectContext ctx{};
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  fill_ray(ray, rh);
  rtcIntersect1(impl_->scene, &ctx, &rh);
  RayHit out;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    out.distance = rh.ray.tfar;
    out.triangle = rh.hit.primID;
    out.normal = impl_->normals[rh.hit.primID];
  }
  return out;
}

bool World::cast_batch(std::span<const Ray> rays, std::span<RayHit> hits) const {
  if (rays.size() != hits.size()) {
    return false;
  }
  // Packets of 16 consecutive rays: a scan's consecutive rays fan out from one origin, so a
  // packet traverses the BVH together (SIMD over the rays). Measured faster than both the
  // stream API and single rays (bench BM_WorldCastBatch vs BM_WorldCastSingle).
  constexpr std::size_t kPacket = 16;
  RTCIntersectContext ctx{};
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 packet{};
  alignas(64) int valid[kPacket];
  for (std::size_t start = 0; start < rays.size(); start += kPacket) {
    const std::size_t n = std::min(kPacket, rays.size() - start);
    for (std::size_t i = 0; i < kPacket; ++i) {
      const Ray& r = rays[start + std::min(i, n - 1)];  // pad with the last ray, masked off
      valid[i] = i < n ? -1 : 0;
      packet.ray.org_x[i] = r.origin_m.x();
      packet.ray.org_y[i] = r.origin_m.y();
      packet.ray.org_z[i] = r.origin_m.z();
      packet.ray.dir_x[i] = r.direction.x();
      packet.ray.dir_y[i] = r.direction.y();
      packet.ray.dir_z[i] = r.direction.z();
      packet.ray.tnear[i] = r.t_min;
      packet.ray.tfar[i] = r.t_max;
      packet.ray.time[i] = 0.0F;
      packet.ray.mask[i] = 0xFFFFFFFFU;
      packet.ray.id[i] = static_cast<unsigned>(i);
      packet.ray.flags[i] = 0;
      packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &ctx, &packet);
    for (std::size_t i = 0; i < n; ++i) {
      RayHit& out = hits[start + i];
      out = RayHit{};
      if (packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) {
        out.distance = packet.ray.tfar[i];
        out.triangle = packet.hit.primID[i];
        out.normal = impl_->normals[packet.hit.primID[i]];
      }
    }
  }
  return true;
}

bool World::cast_batch_parallel(std::span<const Ray> rays, std::span<RayHit> hits, unsigned threads) const {
  if (rays.size() != hits.size()) {
    return false;
  }
  constexpr std::size_t kMinRaysToSplit = 4096;
  if (threads <= 1 || rays.size() < kMinRaysToSplit) {
    return cast_batch(rays, hits);
  }
  const std::size_t parts = std::min<std::size_t>(threads, rays.size() / (kMinRaysToSplit / 2));
  // Split on multiples of the packet size so every packet but the last is full.
  const std::size_t per = (rays.size() / parts + 15) / 16 * 16;
  std::vector<std::thread> workers;
  workers.reserve(parts - 1);
  for (std::size_t k = 1; k < parts; ++k) {
    const std::size_t begin = std::min(rays.size(), k * per);
    const std::size_t end = std::min(rays.size(), begin + per);
    if (begin == end) {
      break;
    }
    workers.emplace_back([this, rays, hits, begin, end] {
      cast_batch(rays.subspan(begin, end - begin), hits.subspan(begin, end - begin));
    });
  }
  const std::size_t first = std::min(rays.size(), per);
  cast_batch(rays.first(first), hits.first(first));
  for (auto& w : workers) {
    w.join();
  }
  return true;
}

bool World::occluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double margin_m) const {
  const Eigen::Vector3d d = to - from;
  const double len = d.norm();
  if (!(len > margin_m)) {
    return false;
  }
  const Eigen::Vector3d u = d / len;
  RTCIntersectContext ctx{};
  rtcInitIntersectContext(&ctx);
  RTCRay ray{};
  ray.org_x = static_cast<float>(from.x());
  ray.org_y = static_cast<float>(from.y());
  ray.org_z = static_cast<float>(from.z());
  ray.dir_x = static_cast<float>(u.x());
  ray.dir_y = static_cast<float>(u.y());
  ray.dir_z = static_cast<float>(u.z());
  ray.tnear = 0.0F;
  ray.tfar = static_cast<float>(len - margin_m);
  ray.time = 0.0F;
  ray.mask = 0xFFFFFFFFU;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(impl_->scene, &ctx, &ray);
  return ray.tfar < 0.0F;  // Embree sets tfar to -inf on a hit
}

bool World::nearest(const Eigen::Vector3d& p_map_m, double max_distance_m, SurfacePoint& out) const {
  if (!p_map_m.allFinite() || !(max_distance_m > 0.0)) {
    return false;
  }
  NearestQuery q{&mesh_, p_map_m, SurfacePoint{}};
  q.best.distance_m = max_distance_m;
  RTCPointQuery query{};
  query.x = static_cast<float>(p_map_m.x());
  query.y = static_cast<float>(p_map_m.y());
  query.z = static_cast<float>(p_map_m.z());
  query.time = 0.0F;
  query.radius = static_cast<float>(std::min(max_distance_m, 1.0e9));
  RTCPointQueryContext ctx{};
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(impl_->scene, &query, &ctx, nearest_callback, &q);
  if (q.best.triangle == std::numeric_limits<std::uint32_t>::max()) {
    return false;
  }
  out = q.best;
  return true;
}

}  // namespace saflip::sim
