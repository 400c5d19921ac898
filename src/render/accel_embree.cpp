// Accel over Embree 3: the only file that includes Embree.
//
// The calls follow Embree's tutorials/minimal/minimal.cpp: a device, a scene, one triangle
// geometry per mesh (vertex + index buffer, committed, attached), a scene commit, then
// rtcIntersect1/rtcOccluded1 with a stack RTCIntersectContext per query.
#include <glint/core/error.h>
#include <glint/core/memory_limit.h>
#include "render/accel.h"
#include "render/cutout.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>
#include <type_traits>
#include <utility>

// Our opaque handles must be Embree's.
static_assert(std::is_same_v<RTCDevice, RTCDeviceTy*>);
static_assert(std::is_same_v<RTCScene, RTCSceneTy*>);
// Positions are copied bytewise into an RTC_FORMAT_FLOAT3 buffer, indices shared as UINT3.
static_assert(sizeof(glm::vec3) == 3 * sizeof(float));

namespace glint {

namespace {

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_UNKNOWN: return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "unrecognized error";
}

// Owners for the handles while the build can still throw; released into the Accel at the end.
struct DeviceDeleter {
  void operator()(RTCDeviceTy* d) const { rtcReleaseDevice(d); }
};
struct SceneDeleter {
  void operator()(RTCSceneTy* s) const { rtcReleaseScene(s); }
};
struct GeometryDeleter {
  void operator()(RTCGeometryTy* g) const { rtcReleaseGeometry(g); }
};
using DevicePtr = std::unique_ptr<RTCDeviceTy, DeviceDeleter>;
using ScenePtr = std::unique_ptr<RTCSceneTy, SceneDeleter>;
using GeometryPtr = std::unique_ptr<RTCGeometryTy, GeometryDeleter>;

// Throws for a mesh Embree would read out of bounds.
void validate(const TriangleMesh& mesh, size_t mesh_id) {
  auto where = [&] { return "mesh " + std::to_string(mesh_id) + " ('" + mesh.name + "')"; };
  if (mesh.indices.size() % 3 != 0)
    throw Error(where() + ": index count " + std::to_string(mesh.indices.size()) +
                " is not a multiple of 3");
  if (mesh.triangle_count() >= std::numeric_limits<unsigned int>::max() ||
      mesh.positions.size() >= std::numeric_limits<unsigned int>::max())
    throw Error(where() + ": more than 2^32 - 1 triangles or vertices");
  for (size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= mesh.positions.size())
      throw Error(where() + ": triangle " + std::to_string(i / 3) + " uses vertex " +
                  std::to_string(mesh.indices[i]) + " but the mesh has " +
                  std::to_string(mesh.positions.size()) + " vertices");
}

// Rays Embree's contract excludes: we answer "miss" rather than pass them on. Embree's own
// check (RayK::valid, asserted in Debian's build) wants every origin and direction
// component within ±FLT_LARGE = 1.844e18, which also rules out NaN and ∞; its segment must
// satisfy 0 ≤ tnear ≤ tfar.
constexpr float kLarge = 1.844e18f;

bool valid(const Ray& ray) {
  return std::abs(ray.o.x) <= kLarge && std::abs(ray.o.y) <= kLarge &&
         std::abs(ray.o.z) <= kLarge && std::abs(ray.d.x) <= kLarge &&
         std::abs(ray.d.y) <= kLarge && std::abs(ray.d.z) <= kLarge &&
         (ray.d.x != 0.0f || ray.d.y != 0.0f || ray.d.z != 0.0f) &&
         std::max(ray.tmin, 0.0f) <= ray.tmax;  // false if either bound is NaN
}

void fill(const Ray& ray, RTCRay* r) {
  r->org_x = ray.o.x, r->org_y = ray.o.y, r->org_z = ray.o.z;
  r->tnear = std::max(ray.tmin, 0.0f);
  r->dir_x = ray.d.x, r->dir_y = ray.d.y, r->dir_z = ray.d.z;
  r->time = 0.0f;   // no motion blur
  r->tfar = ray.tmax;
  r->mask = 0xffffffffu;  // ray masks are compiled out of Debian's Embree; harmless if not
  r->id = 0;
  r->flags = 0;     // must be 0 (reserved)
}

// Embree's filter for the geometry of a mesh with holes, on hits of intersect and occluded
// alike: a hit the cut-out does not keep is invalidated, and traversal goes on past it.
void cutout_filter(const RTCFilterFunctionNArguments* args) {
  const auto* cutout = static_cast<const Cutout*>(args->geometryUserPtr);
  for (unsigned int i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const float o[3] = {RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i),
                        RTCRayN_org_z(args->ray, args->N, i)};
    const float d[3] = {RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                        RTCRayN_dir_z(args->ray, args->N, i)};
    if (!cutout->keeps(RTCHitN_primID(args->hit, args->N, i), RTCHitN_u(args->hit, args->N, i),
                       RTCHitN_v(args->hit, args->N, i), o, d))
      args->valid[i] = 0;
  }
}

}  // namespace

// Embree reports errors through a callback, possibly from its build threads; the first
// message is kept until the next check() turns it into a glint::Error.
struct Accel::ErrorSink {
  std::mutex mutex;
  std::string message;

  static void callback(void* user, RTCError code, const char* str) {
    auto* self = static_cast<ErrorSink*>(user);
    std::lock_guard lock(self->mutex);
    if (self->message.empty())
      self->message = std::string(error_name(code)) + (str ? std::string(": ") + str : "");
  }
  void check(const std::string& what) {
    std::lock_guard lock(mutex);
    if (message.empty()) return;
    std::string text = "Embree: " + message + " (" + what + ")";
    message.clear();
    throw Error(text);
  }
};

Accel::Accel(const std::vector<TriangleMesh>& meshes, const AccelOptions& options,
             const std::vector<const Cutout*>& cutouts)
    : m_errors(std::make_unique<ErrorSink>()), m_mesh_count(meshes.size()) {
  if (meshes.size() >= std::numeric_limits<unsigned int>::max())
    throw Error("Accel: too many meshes (" + std::to_string(meshes.size()) + ")");
  for (size_t i = 0; i < meshes.size(); ++i) validate(meshes[i], i);
  // Embree's copies of the vertices and indices and its high-quality (spatial split) BVH,
  // per triangle: measured ~60 bytes after the build on a 1M-triangle grid, twice that
  // for the builder's temporary memory (docs/results.md "Memory").
  constexpr double kBuildPeakBytesPerTriangle = 128.0;
  size_t triangles = 0;
  for (const TriangleMesh& m : meshes) triangles += m.triangle_count();
  ensure_memory_fits(double(triangles) * kBuildPeakBytesPerTriangle,
                     "the ray-tracing BVH of " + std::to_string(triangles) + " triangles");

  // A device with the default configuration: the build uses all hardware threads.
  DevicePtr device(rtcNewDevice(nullptr));
  if (!device)
    throw Error(std::string("Embree: cannot create a device: ") +
                error_name(rtcGetDeviceError(nullptr)));
  rtcSetDeviceErrorFunction(device.get(), &ErrorSink::callback, m_errors.get());

  // The scene: the top-level container that is built into a BVH by rtcCommitScene.
  ScenePtr scene(rtcNewScene(device.get()));
  m_errors->check("rtcNewScene");
  // A static scene is built once and traced billions of times: spend build time (HIGH
  // enables spatial splits) for faster traversal.
  rtcSetSceneBuildQuality(scene.get(), RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(scene.get(), options.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
  m_errors->check("scene setup");

  if (std::any_of(cutouts.begin(), cutouts.end(), [](const Cutout* c) { return c != nullptr; }) &&
      !rtcGetDeviceProperty(device.get(), RTC_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED))
    throw Error("this Embree library is built without filter functions, which masks (cut-outs) need");
  for (size_t i = 0; i < meshes.size(); ++i) {
    const TriangleMesh& mesh = meshes[i];
    if (mesh.triangle_count() == 0) continue;  // nothing to trace; the id stays reserved
    const std::string what = "mesh " + std::to_string(i) + " ('" + mesh.name + "')";

    GeometryPtr geometry(rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
    m_errors->check("rtcNewGeometry, " + what);
    // Vertices: a new Embree-owned buffer (padded for its 16-byte loads), filled by a copy.
    void* vertices = rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0,
                                             RTC_FORMAT_FLOAT3, sizeof(glm::vec3),
                                             mesh.positions.size());
    m_errors->check("vertex buffer, " + what);
    std::memcpy(vertices, mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
    // Indices: shared with the mesh, no copy (the mesh must outlive the Accel).
    rtcSetSharedGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               mesh.indices.data(), 0, 3 * sizeof(uint32_t),
                               mesh.triangle_count());
    m_errors->check("index buffer, " + what);
    if (i < cutouts.size() && cutouts[i]) {
      rtcSetGeometryUserData(geometry.get(), const_cast<Cutout*>(cutouts[i]));
      rtcSetGeometryIntersectFilterFunction(geometry.get(), &cutout_filter);
      rtcSetGeometryOccludedFilterFunction(geometry.get(), &cutout_filter);
      m_errors->check("cut-out filter, " + what);
    }
    // Commit the geometry, then attach it under its index in `meshes`: that is the geomID
    // Embree reports, so Hit::mesh_id needs no lookup table. The scene keeps a reference,
    // so our handle is released at the end of the iteration.
    rtcCommitGeometry(geometry.get());
    rtcAttachGeometryByID(scene.get(), geometry.get(), static_cast<unsigned int>(i));
    m_errors->check("attaching " + what);
    m_triangle_count += mesh.triangle_count();
  }

  // Build the BVH. After this the scene is immutable and safe for concurrent queries.
  rtcCommitScene(scene.get());
  m_errors->check("rtcCommitScene");

  if (m_triangle_count > 0) {
    RTCBounds b;
    rtcGetSceneBounds(scene.get(), &b);
    m_bounds.lower = glm::vec3(b.lower_x, b.lower_y, b.lower_z);
    m_bounds.upper = glm::vec3(b.upper_x, b.upper_y, b.upper_z);
  }
  m_scene = scene.release();
  m_device = device.release();
}

Accel::Accel() = default;
Accel::~Accel() { release(); }

void Accel::release() {
  // The scene holds a reference to the device: release it first.
  if (m_scene) rtcReleaseScene(m_scene);
  if (m_device) rtcReleaseDevice(m_device);
  m_scene = nullptr;
  m_device = nullptr;
}

Accel::Accel(Accel&& other) noexcept
    : m_device(std::exchange(other.m_device, nullptr)),
      m_scene(std::exchange(other.m_scene, nullptr)),
      m_errors(std::move(other.m_errors)),
      m_bounds(std::exchange(other.m_bounds, Bounds{})),
      m_mesh_count(std::exchange(other.m_mesh_count, 0)),
      m_triangle_count(std::exchange(other.m_triangle_count, 0)) {}

Accel& Accel::operator=(Accel&& other) noexcept {
  if (this != &other) {
    release();
    m_device = std::exchange(other.m_device, nullptr);
    m_scene = std::exchange(other.m_scene, nullptr);
    m_errors = std::move(other.m_errors);
    m_bounds = std::exchange(other.m_bounds, Bounds{});
    m_mesh_count = std::exchange(other.m_mesh_count, 0);
    m_triangle_count = std::exchange(other.m_triangle_count, 0);
  }
  return *this;
}

bool Accel::intersect(const Ray& ray, Hit* hit) const {
  if (!m_scene || !valid(ray)) return false;
  // The context carries per-query state (filter functions, instance stack); on the stack,
  // so queries from many threads share nothing.
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  fill(ray, &rh.ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(m_scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit->t = rh.ray.tfar;
  hit->prim_id = rh.hit.primID;
  hit->mesh_id = rh.hit.geomID;
  hit->u = rh.hit.u;
  hit->v = rh.hit.v;
  hit->ng = glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  return true;
}

bool Accel::occluded(const Ray& ray) const {
  if (!m_scene || !valid(ray)) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  fill(ray, &r);
  rtcOccluded1(m_scene, &context, &r);
  return r.tfar == -std::numeric_limits<float>::infinity();  // Embree's "hit" mark
}

}  // namespace glint
