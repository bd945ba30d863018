#include "sim_hal/world/embree_triangle_scene.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace deckloc::sim::world {
namespace {

void throw_on_device_error(RTCDevice device, const char* step) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE) {
    throw std::runtime_error(std::string("Embree: ") + step + " failed with error " +
                             std::to_string(static_cast<int>(error)));
  }
}

}  // namespace

EmbreeTriangleScene::EmbreeTriangleScene(const TriangleMesh& mesh) {
  device_ = rtcNewDevice(nullptr);
  if (device_ == nullptr) throw std::runtime_error("Embree: cannot create a device");
  scene_ = rtcNewScene(device_);
  // Robust mode: rays that graze shared triangle edges (box corners, fan diagonals of the deck
  // top, rays cast straight down at round coordinates) must not slip through the crack.
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);

  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices_D.size()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
  throw_on_device_error(device_, "allocating the mesh buffers");
  for (std::size_t i = 0; i < mesh.vertices_D.size(); ++i) {
    for (int k = 0; k < 3; ++k) vertices[3 * i + k] = static_cast<float>(mesh.vertices_D[i][k]);
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = mesh.triangles[i][k];
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);  // the scene keeps its own reference
  rtcCommitScene(scene_);
  throw_on_device_error(device_, "building the scene");
}

EmbreeTriangleScene::~EmbreeTriangleScene() {
  if (scene_ != nullptr) rtcReleaseScene(scene_);
  if (device_ != nullptr) rtcReleaseDevice(device_);
}

std::optional<EmbreeTriangleScene::Hit> EmbreeTriangleScene::intersect(const Eigen::Vector3d& origin_D,
                                                                       const Eigen::Vector3d& direction_D,
                                                                       double max_range_m) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query{};
  query.ray.org_x = static_cast<float>(origin_D.x());
  query.ray.org_y = static_cast<float>(origin_D.y());
  query.ray.org_z = static_cast<float>(origin_D.z());
  query.ray.dir_x = static_cast<float>(direction_D.x());
  query.ray.dir_y = static_cast<float>(direction_D.y());
  query.ray.dir_z = static_cast<float>(direction_D.z());
  query.ray.tnear = 0.f;
  query.ray.tfar = static_cast<float>(max_range_m);
  query.ray.mask = std::numeric_limits<unsigned>::max();
  query.ray.flags = 0;
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  query.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return Hit{query.hit.primID, query.ray.tfar};
}

}  // namespace deckloc::sim::world
