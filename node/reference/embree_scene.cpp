#include "node/reference/embree_scene.hpp"

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "core/errors.hpp"

namespace cl {

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<glm::vec3> albedos;  // per geometry ID
};

namespace {

void check(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw InternalError(std::string("Embree: ") + what + " failed (error " +
                        std::to_string(static_cast<int>(e)) + ")");
}

}  // namespace

EmbreeScene::EmbreeScene(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw EnvironmentError("Embree: cannot create a device");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  for (const Mesh& mesh : scene.meshes) {
    if (mesh.triangleCount() == 0) continue;
    RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangleCount()));
    check(impl_->device, "allocating geometry buffers");
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
      std::memcpy(v + 3 * i, &mesh.positions[i], 3 * sizeof(float));
    std::memcpy(idx, mesh.indices.data(), mesh.indices.size() * sizeof(unsigned));
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(impl_->scene, g);
    rtcReleaseGeometry(g);
    if (impl_->albedos.size() <= id) impl_->albedos.resize(id + 1);
    impl_->albedos[id] = mesh.albedo;
  }
  rtcCommitScene(impl_->scene);
  check(impl_->device, "building the scene");
}

EmbreeScene::~EmbreeScene() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

RayHit EmbreeScene::trace(const glm::vec3& origin, const glm::vec3& direction, float tNear,
                          float tFar) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = origin.x, rh.ray.org_y = origin.y, rh.ray.org_z = origin.z;
  rh.ray.dir_x = direction.x, rh.ray.dir_y = direction.y, rh.ray.dir_z = direction.z;
  rh.ray.tnear = tNear;
  rh.ray.tfar = tFar;
  rh.ray.time = 0.0f;
  rh.ray.mask = ~0u;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  RayHit out;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.hit = true;
  out.distance = rh.ray.tfar;
  glm::vec3 n = glm::normalize(glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
  out.normal = glm::dot(n, direction) > 0.0f ? -n : n;
  out.albedo = impl_->albedos[rh.hit.geomID];
  return out;
}

}  // namespace cl
