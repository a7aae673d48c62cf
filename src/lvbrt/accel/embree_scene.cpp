#include "lvbrt/accel/embree_scene.h"

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <stdexcept>
#include <string>

#include "lvbrt/base/stopwatch.h"

namespace lvbrt {

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

EmbreeScene::EmbreeScene(std::span<const TriangleVertices> triangles, int threads) : impl_(std::make_unique<Impl>()) {
  const std::string config = threads > 0 ? "threads=" + std::to_string(threads) : "";
  impl_->device = rtcNewDevice(config.c_str());
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device");
  Stopwatch clock;
  impl_->scene = rtcNewScene(impl_->device);
  // occluder() passes a filter function in its context; the other queries pass none.
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), triangles.size() * 3 + 1));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles.size()));
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const TriangleVertices& t = triangles[i];
    const Vec3f corners[3] = {t.a, t.b, t.c};
    for (int c = 0; c < 3; ++c) {
      vertices[9 * i + 3 * c + 0] = corners[c].x;
      vertices[9 * i + 3 * c + 1] = corners[c].y;
      vertices[9 * i + 3 * c + 2] = corners[c].z;
      indices[3 * i + c] = static_cast<unsigned>(3 * i + c);
    }
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  build_seconds_ = clock.seconds();
}

EmbreeScene::~EmbreeScene() = default;

namespace {

RTCRay to_rtc(const Ray& r) {
  RTCRay out{};
  out.org_x = r.org.x;
  out.org_y = r.org.y;
  out.org_z = r.org.z;
  out.tnear = r.tmin;
  out.dir_x = r.dir.x;
  out.dir_y = r.dir.y;
  out.dir_z = r.dir.z;
  out.time = 0;
  out.tfar = r.tmax;
  out.mask = 0xffffffffu;
  out.id = 0;
  out.flags = 0;
  return out;
}

}  // namespace

RayHit EmbreeScene::intersect(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray = to_rtc(ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  RayHit hit;
  hit.t = rh.ray.tfar;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    hit.triangle = rh.hit.primID;
    hit.u = rh.hit.u;
    hit.v = rh.hit.v;
  }
  return hit;
}

bool EmbreeScene::occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r = to_rtc(ray);
  rtcOccluded1(impl_->scene, &context, &r);
  return r.tfar < 0;  // Embree sets tfar to -inf on a hit
}

namespace {

// The context of occluder(): Embree's, extended by the triangle the filter saw (the context
// pointer Embree hands the filter is the one passed to rtcOccluded1).
struct OccluderContext {
  RTCIntersectContext context;
  std::uint32_t triangle = kNoHit;
};

// Accepts every hit (valid stays set, so the answer is rtcOccluded1's own) and records it.
void record_occluder(const RTCFilterFunctionNArguments* args) {
  for (unsigned i = 0; i < args->N; ++i)
    if (args->valid[i] != 0) {
      reinterpret_cast<OccluderContext*>(args->context)->triangle = RTCHitN_primID(args->hit, args->N, i);
      return;
    }
}

}  // namespace

std::uint32_t EmbreeScene::occluder(const Ray& ray) const {
  OccluderContext c;
  rtcInitIntersectContext(&c.context);
  c.context.filter = record_occluder;
  RTCRay r = to_rtc(ray);
  rtcOccluded1(impl_->scene, &c.context, &r);
  if (!(r.tfar < 0)) return kNoHit;
  if (c.triangle == kNoHit) throw std::logic_error("Embree reported an occlusion without calling the context filter");
  return c.triangle;
}

void EmbreeScene::intersect(std::span<const Ray> rays, std::span<RayHit> hits) const {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) hits[i] = intersect(rays[i]);
  });
}

void EmbreeScene::occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) blocked[i] = occluded(rays[i]) ? 1 : 0;
  });
}

std::string embree_version() {
  RTCDevice device = rtcNewDevice("verbose=0");
  if (!device) return "unknown";
  const auto v = static_cast<long>(rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_VERSION));  // 31305: 3.13.5
  rtcReleaseDevice(device);
  return std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." + std::to_string(v % 100);
}

}  // namespace lvbrt
