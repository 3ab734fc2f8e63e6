#include "dwa3d/sim/sensors/embree_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "../one_line.h"
#include "dwa3d/sim/mujoco_handle.h"

namespace dwa3d::sim::sensors {
namespace {

// Half-extent used for the bounds of infinite planes; far beyond any sensor's range.
constexpr double kInfinitePlaneHalfSize_m = 1e5;
// Triangles with less area than this are degenerate (never hit, and Embree's behaviour on them is
// unspecified).
constexpr double kMinTriangleArea_m2 = 1e-12;

struct Primitive {
  int type = mjGEOM_SPHERE;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // geom frame in the space's frame
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  int geom_id = -1;
  // An unturned plane (R the identity: a floor) takes IntersectUnturnedPlane.
  bool unturned_plane = false;
};

bool AllFinite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

const char* GeomTypeName(int type) {
  switch (type) {
    case mjGEOM_PLANE:
      return "plane";
    case mjGEOM_HFIELD:
      return "hfield";
    case mjGEOM_SPHERE:
      return "sphere";
    case mjGEOM_CAPSULE:
      return "capsule";
    case mjGEOM_ELLIPSOID:
      return "ellipsoid";
    case mjGEOM_CYLINDER:
      return "cylinder";
    case mjGEOM_BOX:
      return "box";
    case mjGEOM_MESH:
      return "mesh";
    default:
      return "unknown";
  }
}

namespace {

// Nearest root-of-ray intersection kept while scanning candidates.
struct Nearest {
  double tnear, tfar;
  double t = std::numeric_limits<double>::infinity();
  Eigen::Vector3d n_local = Eigen::Vector3d::UnitZ();
  void Consider(double candidate, const Eigen::Vector3d& normal) {
    if (candidate >= tnear && candidate <= tfar && candidate < t) {
      t = candidate;
      n_local = normal;
    }
  }
  bool found() const { return std::isfinite(t); }
};

// Roots of a t^2 + 2 b t + c = 0; returns false when there are none.
bool Roots(double a, double b, double c, double& t0, double& t1) {
  if (a <= 0.0) return false;
  const double disc = b * b - a * c;
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  t0 = (-b - s) / a;
  t1 = (-b + s) / a;
  return true;
}

// A plane's hit in its own frame (ray origin o, direction d there), as mj_ray: only the front face
// (+z), within the half-sizes that are positive. The general primitive and the unturned-plane
// shortcut both take it.
inline bool PlaneHit(const Eigen::Vector3d& s, double ox, double oy, double oz, double dx,
                     double dy, double dz, double* t) {
  if (dz > -mjMINVAL) return false;
  const double candidate = -oz / dz;
  const double qx = ox + candidate * dx, qy = oy + candidate * dy;
  if (!((s.x() <= 0 || std::abs(qx) <= s.x()) && (s.y() <= 0 || std::abs(qy) <= s.y()))) {
    return false;
  }
  *t = candidate;
  return true;
}

// Analytic intersection in the primitive's own frame (o, d: ray origin and direction there).
void IntersectLocal(const Primitive& g, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                    Nearest& best) {
  const Eigen::Vector3d& s = g.size;
  double t0 = 0, t1 = 0;
  switch (g.type) {
    case mjGEOM_PLANE: {
      double t = 0;
      if (PlaneHit(s, o.x(), o.y(), o.z(), d.x(), d.y(), d.z(), &t)) {
        best.Consider(t, Eigen::Vector3d::UnitZ());
      }
      return;
    }
    case mjGEOM_SPHERE:
      if (Roots(d.dot(d), o.dot(d), o.dot(o) - s.x() * s.x(), t0, t1)) {
        best.Consider(t0, o + t0 * d);
        best.Consider(t1, o + t1 * d);
      }
      return;
    case mjGEOM_ELLIPSOID: {
      const Eigen::Vector3d os = o.cwiseQuotient(s), ds = d.cwiseQuotient(s);
      if (Roots(ds.dot(ds), os.dot(ds), os.dot(os) - 1.0, t0, t1)) {
        const Eigen::Vector3d s2 = s.cwiseProduct(s);
        best.Consider(t0, (o + t0 * d).cwiseQuotient(s2));
        best.Consider(t1, (o + t1 * d).cwiseQuotient(s2));
      }
      return;
    }
    case mjGEOM_CYLINDER:
    case mjGEOM_CAPSULE: {
      const double r = s.x(), h = s.y();
      // Side.
      if (Roots(d.x() * d.x() + d.y() * d.y(), o.x() * d.x() + o.y() * d.y(),
                o.x() * o.x() + o.y() * o.y() - r * r, t0, t1)) {
        for (double t : {t0, t1}) {
          const Eigen::Vector3d q = o + t * d;
          if (std::abs(q.z()) <= h) best.Consider(t, Eigen::Vector3d(q.x(), q.y(), 0.0));
        }
      }
      if (g.type == mjGEOM_CYLINDER) {
        if (std::abs(d.z()) > mjMINVAL) {
          for (double zc : {-h, h}) {
            const double t = (zc - o.z()) / d.z();
            const Eigen::Vector3d q = o + t * d;
            if (q.x() * q.x() + q.y() * q.y() <= r * r) {
              best.Consider(t, Eigen::Vector3d(0, 0, zc));
            }
          }
        }
      } else {
        for (double zc : {-h, h}) {
          const Eigen::Vector3d oc = o - Eigen::Vector3d(0, 0, zc);
          if (!Roots(d.dot(d), oc.dot(d), oc.dot(oc) - r * r, t0, t1)) continue;
          for (double t : {t0, t1}) {
            const Eigen::Vector3d q = oc + t * d;
            if (q.z() * zc >= 0.0) best.Consider(t, q);  // the cap's outer half only
          }
        }
      }
      return;
    }
    default:
      return;
  }
}

// Axis-aligned bounds, in the space's frame, of a primitive.
void PrimitiveBounds(const Primitive& g, RTCBounds& b) {
  Eigen::Vector3d half;
  const Eigen::Vector3d& s = g.size;
  switch (g.type) {
    case mjGEOM_PLANE:
      half = {s.x() > 0 ? s.x() : kInfinitePlaneHalfSize_m,
              s.y() > 0 ? s.y() : kInfinitePlaneHalfSize_m, 0.0};
      break;
    case mjGEOM_SPHERE:
      half = Eigen::Vector3d::Constant(s.x());
      break;
    case mjGEOM_CAPSULE:
      half = {s.x(), s.x(), s.y() + s.x()};
      break;
    case mjGEOM_CYLINDER:
      half = {s.x(), s.x(), s.y()};
      break;
    default:
      half = s;
      break;  // box, ellipsoid
  }
  // Float bounds: pad so that rounding never cuts a surface off.
  const Eigen::Vector3d ext = g.R.cwiseAbs() * half;
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(1e-4) + 1e-6 * (g.p.cwiseAbs() + ext);
  const Eigen::Vector3d lo = g.p - ext - pad, hi = g.p + ext + pad;
  b.lower_x = static_cast<float>(lo.x());
  b.lower_y = static_cast<float>(lo.y());
  b.lower_z = static_cast<float>(lo.z());
  b.upper_x = static_cast<float>(hi.x());
  b.upper_y = static_cast<float>(hi.y());
  b.upper_z = static_cast<float>(hi.z());
}

void ThrowOnDeviceError(RTCDevice device, const std::string& what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) {
    throw SceneError("Embree failed (" + what + "), error code " +
                     std::to_string(static_cast<int>(err)));
  }
}

}  // namespace

// Geoms expressed in one frame: the world (static geoms) or a moving body's frame.
struct EmbreeScene::Space {
  bool plane_fast_path = true;  // SceneConfig::plane_fast_path
  ScenePtr scene;
  std::vector<Primitive> prims;
  unsigned prims_geometry = RTC_INVALID_GEOMETRY_ID;
  std::vector<float> vertices;  // x y z, 3 per vertex (the triangle geometry's buffer is shared)
  std::vector<unsigned> triangles;
  std::vector<int> triangle_geom;  // MuJoCo geom of each triangle
  unsigned triangles_geometry = RTC_INVALID_GEOMETRY_ID;

  bool empty() const { return prims.empty() && triangle_geom.empty(); }
  int GeomOf(unsigned geometry, unsigned prim) const {
    return geometry == prims_geometry ? prims[prim].geom_id : triangle_geom[prim];
  }
};

namespace {

void BoundsFn(const RTCBoundsFunctionArguments* args) {
  const auto* space = static_cast<const EmbreeScene::Space*>(args->geometryUserPtr);
  PrimitiveBounds(space->prims[args->primID], *args->bounds_o);
}

// Intersects one ray with one primitive.
bool IntersectPrim(const EmbreeScene::Space& space, unsigned prim_id, const RTCRay& ray, double& t,
                   Eigen::Vector3d& n_space) {
  const Primitive& g = space.prims[prim_id];
  const Eigen::Vector3d o(ray.org_x, ray.org_y, ray.org_z), d(ray.dir_x, ray.dir_y, ray.dir_z);
  Nearest best{ray.tnear, ray.tfar};
  IntersectLocal(g, g.R.transpose() * (o - g.p), g.R.transpose() * d, best);
  if (!best.found()) return false;
  t = best.t;
  n_space = g.R * best.n_local;
  return true;
}

// IntersectPrim on an unturned plane (Primitive::unturned_plane): with R the identity, R^T (o - p)
// is o - p and R^T d is d but for the sign of a zero, which no step below can see, so the same
// steps give the same t without the two products. Half of a LiDAR frame's rays end on the floor.
// Tested against IntersectPrim (SceneConfig::plane_fast_path).
bool IntersectUnturnedPlane(const Primitive& g, RTCRayN* rays, unsigned N, unsigned i, double& t) {
  // A ray from behind ends here, before the ray's other fields are read (PlaneHit tests it again).
  if (RTCRayN_dir_z(rays, N, i) > -mjMINVAL) return false;
  double candidate = 0;
  if (!PlaneHit(g.size, RTCRayN_org_x(rays, N, i) - g.p.x(), RTCRayN_org_y(rays, N, i) - g.p.y(),
                RTCRayN_org_z(rays, N, i) - g.p.z(), RTCRayN_dir_x(rays, N, i),
                RTCRayN_dir_y(rays, N, i), RTCRayN_dir_z(rays, N, i), &candidate)) {
    return false;
  }
  // Nearest::Consider, from no hit.
  const double tnear = RTCRayN_tnear(rays, N, i), tfar = RTCRayN_tfar(rays, N, i);
  if (!(candidate >= tnear && candidate <= tfar &&
        candidate < std::numeric_limits<double>::infinity())) {
    return false;
  }
  t = candidate;
  return true;
}

// Embree calls these with N = 1 (rtcIntersect1) or N = 16 (rtcIntersect16); each valid lane is
// intersected exactly as a single ray.
void IntersectFn(const RTCIntersectFunctionNArguments* args) {
  const unsigned N = args->N;
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, N);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, N);
  const auto* space = static_cast<const EmbreeScene::Space*>(args->geometryUserPtr);
  const Primitive& prim = space->prims[args->primID];
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] == 0) continue;
    double t = 0;
    Eigen::Vector3d n;
    if (prim.unturned_plane) {
      if (!IntersectUnturnedPlane(prim, rays, N, i, t)) continue;
      n = Eigen::Vector3d::UnitZ();  // R times the local +z, as IntersectPrim finds it: R is I
    } else if (!IntersectPrim(*space, args->primID, rtcGetRayFromRayN(rays, N, i), t, n)) {
      continue;
    }
    RTCRayN_tfar(rays, N, i) = static_cast<float>(t);
    RTCHitN_Ng_x(hits, N, i) = static_cast<float>(n.x());
    RTCHitN_Ng_y(hits, N, i) = static_cast<float>(n.y());
    RTCHitN_Ng_z(hits, N, i) = static_cast<float>(n.z());
    RTCHitN_u(hits, N, i) = 0.f;
    RTCHitN_v(hits, N, i) = 0.f;
    RTCHitN_primID(hits, N, i) = args->primID;
    RTCHitN_geomID(hits, N, i) = args->geomID;
    RTCHitN_instID(hits, N, i, 0) = args->context->instID[0];
  }
}

void OccludedFn(const RTCOccludedFunctionNArguments* args) {
  const unsigned N = args->N;
  const auto* space = static_cast<const EmbreeScene::Space*>(args->geometryUserPtr);
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] == 0) continue;
    const RTCRay ray = rtcGetRayFromRayN(args->ray, N, i);
    double t = 0;
    Eigen::Vector3d n;
    if (IntersectPrim(*space, args->primID, ray, t, n)) {
      RTCRayN_tfar(args->ray, N, i) = -std::numeric_limits<float>::infinity();
    }
  }
}

// Appends geom `g` of `model`, posed at (R, p) in the space's frame, to `space`.
void AddGeom(const mjModel& model, int g, const Eigen::Matrix3d& R, const Eigen::Vector3d& p,
             EmbreeScene::Space& space, std::vector<std::string>& warnings) {
  const int type = model.geom_type[g];
  // A name is the model's own text: one line in messages (found by fuzz_mjcf_include).
  const std::string who = "geom '" + OneLine(GeomName(model, g)) + "' (" + GeomTypeName(type) + ")";
  if (!R.allFinite() || !p.allFinite()) throw SceneError(who + ": pose is not finite");
  const double* size = model.geom_size + 3 * g;
  if (!AllFinite(size, 3)) throw SceneError(who + ": size is not finite");
  auto require_positive = [&](int n) {
    for (int i = 0; i < n; ++i) {
      if (!(size[i] > 0.0)) throw SceneError(who + ": size must be positive");
    }
  };
  switch (type) {
    case mjGEOM_PLANE:
      if (size[0] < 0 || size[1] < 0) throw SceneError(who + ": size must not be negative");
      break;
    case mjGEOM_SPHERE:
      require_positive(1);
      break;
    case mjGEOM_CAPSULE:
    case mjGEOM_CYLINDER:
      require_positive(2);
      break;
    case mjGEOM_ELLIPSOID:
    case mjGEOM_BOX:
      require_positive(3);
      break;
    case mjGEOM_MESH:
      break;
    default:
      throw SceneError(who + ": geom type not supported by the ray-casting scene");
  }
  if (type == mjGEOM_BOX) {
    // Flat faces are exact as triangles, and triangles take Embree's fastest path.
    const unsigned base = static_cast<unsigned>(space.vertices.size() / 3);
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d local((corner & 1 ? 1 : -1) * size[0], (corner & 2 ? 1 : -1) * size[1],
                                  (corner & 4 ? 1 : -1) * size[2]);
      const Eigen::Vector3d q = R * local + p;
      for (int i = 0; i < 3; ++i) space.vertices.push_back(static_cast<float>(q[i]));
    }
    static constexpr unsigned kBoxTriangles[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6},
                                                      {0, 1, 5}, {0, 5, 4}, {2, 6, 7}, {2, 7, 3},
                                                      {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
    for (const auto& t : kBoxTriangles) {
      for (unsigned i : t) space.triangles.push_back(base + i);
      space.triangle_geom.push_back(g);
    }
    return;
  }
  if (type != mjGEOM_MESH) {
    Primitive& prim =
        space.prims.emplace_back(type, Eigen::Vector3d(size[0], size[1], size[2]), R, p, g);
    if (type == mjGEOM_PLANE && space.plane_fast_path && R == Eigen::Matrix3d::Identity()) {
      prim.unturned_plane = true;
    }
    return;
  }
  const int mesh = model.geom_dataid[g];
  if (mesh < 0) throw SceneError(who + ": has no mesh");
  const int vadr = model.mesh_vertadr[mesh], vnum = model.mesh_vertnum[mesh];
  const int fadr = model.mesh_faceadr[mesh], fnum = model.mesh_facenum[mesh];
  const unsigned base = static_cast<unsigned>(space.vertices.size() / 3);
  for (int v = 0; v < vnum; ++v) {
    const float* mv = model.mesh_vert + 3 * (vadr + v);
    const Eigen::Vector3d local(mv[0], mv[1], mv[2]);
    if (!local.allFinite()) {
      throw SceneError(who + ": mesh vertex " + std::to_string(v) + " is not finite");
    }
    const Eigen::Vector3d q = R * local + p;
    for (int i = 0; i < 3; ++i) space.vertices.push_back(static_cast<float>(q[i]));
  }
  int degenerate = 0;
  for (int f = 0; f < fnum; ++f) {
    const int* face = model.mesh_face + 3 * (fadr + f);
    std::array<Eigen::Vector3d, 3> q;
    bool in_range = true;
    for (int i = 0; i < 3; ++i) {
      if (face[i] < 0 || face[i] >= vnum) {
        in_range = false;
        break;
      }
      const float* mv = model.mesh_vert + 3 * (vadr + face[i]);
      q[static_cast<size_t>(i)] = Eigen::Vector3d(mv[0], mv[1], mv[2]);
    }
    if (!in_range) throw SceneError(who + ": mesh face " + std::to_string(f) + " is out of range");
    if (0.5 * (q[1] - q[0]).cross(q[2] - q[0]).norm() < kMinTriangleArea_m2) {
      ++degenerate;
      continue;
    }
    for (int i = 0; i < 3; ++i) space.triangles.push_back(base + static_cast<unsigned>(face[i]));
    space.triangle_geom.push_back(g);
  }
  if (degenerate > 0) {
    warnings.push_back(who + ": " + std::to_string(degenerate) +
                       " degenerate (zero-area) triangle(s) dropped");
  }
}

// Creates and commits the Embree scene of `space`.
void CommitSpace(RTCDevice device, EmbreeScene::Space& space) {
  space.scene.reset(rtcNewScene(device));
  ThrowOnDeviceError(device, "rtcNewScene");
  rtcSetSceneBuildQuality(space.scene.get(), RTC_BUILD_QUALITY_HIGH);
  if (!space.prims.empty()) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned>(space.prims.size()));
    rtcSetGeometryUserData(geom, &space);
    rtcSetGeometryBoundsFunction(geom, BoundsFn, nullptr);
    rtcSetGeometryIntersectFunction(geom, IntersectFn);
    rtcSetGeometryOccludedFunction(geom, OccludedFn);
    rtcSetGeometryMask(geom, EmbreeScene::kObstacleMask);
    rtcCommitGeometry(geom);
    space.prims_geometry = rtcAttachGeometry(space.scene.get(), geom);
    rtcReleaseGeometry(geom);
  }
  if (!space.triangle_geom.empty()) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree may read 16 bytes at the last vertex: pad the buffer by one float.
    space.vertices.push_back(0.f);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               space.vertices.data(), 0, 3 * sizeof(float),
                               (space.vertices.size() - 1) / 3);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               space.triangles.data(), 0, 3 * sizeof(unsigned),
                               space.triangle_geom.size());
    rtcSetGeometryMask(geom, EmbreeScene::kObstacleMask);
    rtcCommitGeometry(geom);
    space.triangles_geometry = rtcAttachGeometry(space.scene.get(), geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(space.scene.get());
  ThrowOnDeviceError(device, "committing a scene");
}

bool InSubtree(const mjModel& model, int body, int root) {
  if (root < 0) return false;
  for (int b = body;; b = model.body_parentid[b]) {
    if (b == root) return true;
    if (b == 0) return false;
  }
}

Eigen::Matrix3d QuatToMatrix(const double* q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

}  // namespace

std::string GeomName(const mjModel& model, int geom_id) {
  const char* name = mj_id2name(&model, mjOBJ_GEOM, geom_id);
  return (name && name[0]) ? std::string(name) : std::string("#").append(std::to_string(geom_id));
}

EmbreeScene::EmbreeScene(const mjModel& model, const SceneConfig& config) {
  config.Validate();
  // One thread: a run uses one core (sweeps fill the others with runs).
  device_.reset(rtcNewDevice("threads=1"));
  if (!device_) throw SceneError("Embree could not create a device");
  top_.reset(rtcNewScene(device_.get()));
  ThrowOnDeviceError(device_.get(), "rtcNewScene");
  // Only instance transforms change between scans: a fast rebuild of the small top level.
  rtcSetSceneFlags(top_.get(), RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(top_.get(), RTC_BUILD_QUALITY_LOW);

  const int excluded = config.excluded_root_body.empty()
                           ? -1
                           : mj_name2id(&model, mjOBJ_BODY, config.excluded_root_body.c_str());
  excluded_body_found_ = excluded >= 0;

  // A body is static when neither it nor any ancestor has a joint or is mocap.
  std::vector<bool> is_static(static_cast<size_t>(model.nbody), true);
  for (int b = 1; b < model.nbody; ++b) {
    is_static[static_cast<size_t>(b)] = is_static[static_cast<size_t>(model.body_parentid[b])] &&
                                        model.body_jntnum[b] == 0 && model.body_mocapid[b] < 0;
  }

  // World poses of static geoms from the reference configuration.
  DataPtr data = MakeData(model);
  mj_kinematics(&model, data.get());

  static_space_ = std::make_unique<Space>();
  static_space_->plane_fast_path = config.plane_fast_path;
  std::vector<int> body_slot(static_cast<size_t>(model.nbody), -1);
  for (int g = 0; g < model.ngeom; ++g) {
    const int body = model.geom_bodyid[g];
    if (InSubtree(model, body, excluded)) continue;
    ++geom_count_;
    if (is_static[static_cast<size_t>(body)]) {
      Eigen::Matrix3d R;
      for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = data->geom_xmat[9 * g + i];
      AddGeom(model, g, R, Eigen::Map<const Eigen::Vector3d>(data->geom_xpos + 3 * g),
              *static_space_, warnings_);
      continue;
    }
    int& slot = body_slot[static_cast<size_t>(body)];
    if (slot < 0) {
      slot = static_cast<int>(bodies_.size());
      bodies_.push_back({body, std::make_unique<Space>(), nullptr, RTC_INVALID_GEOMETRY_ID});
      bodies_.back().space->plane_fast_path = config.plane_fast_path;
    }
    AddGeom(model, g, QuatToMatrix(model.geom_quat + 4 * g),
            Eigen::Map<const Eigen::Vector3d>(model.geom_pos + 3 * g),
            *bodies_[static_cast<size_t>(slot)].space, warnings_);
  }

  auto attach_instance = [&](const Space& space) {
    RTCGeometry inst = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, space.scene.get());
    rtcSetGeometryMask(inst, kObstacleMask);
    const std::array<float, 12> identity = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, identity.data());
    rtcCommitGeometry(inst);
    const unsigned id = rtcAttachGeometry(top_.get(), inst);
    rtcReleaseGeometry(inst);  // the top scene keeps its reference
    if (instances_.size() <= id) instances_.resize(id + 1);
    instances_[id].space = &space;
    return id;
  };

  // Static geometry: one scene, committed once, instanced with the identity.
  if (!static_space_->empty()) {
    CommitSpace(device_.get(), *static_space_);
    attach_instance(*static_space_);
  }
  for (MovingBody& body : bodies_) {
    CommitSpace(device_.get(), *body.space);
    body.instance_id = attach_instance(*body.space);
    body.instance = rtcGetGeometry(top_.get(), body.instance_id);
  }
  body_names_.resize(bodies_.size());
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const char* name = mj_id2name(&model, mjOBJ_BODY, bodies_[i].body_id);
    body_names_[i] =
        (name && name[0]) ? name : std::string("#").append(std::to_string(bodies_[i].body_id));
  }
  Update(*data);
}

EmbreeScene::~EmbreeScene() {
  // Scenes hold references to the device: release them first.
  top_.reset();
  bodies_.clear();
  static_space_.reset();
}

void EmbreeScene::Update(const mjData& data) {
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const int b = bodies_[i].body_id;
    if (!AllFinite(data.xpos + 3 * b, 3) || !AllFinite(data.xquat + 4 * b, 4)) {
      throw SceneError("body '" + OneLine(body_names_[i]) + "': pose is not finite");
    }
  }
  for (const MovingBody& body : bodies_) {
    const int b = body.body_id;
    const Eigen::Matrix3d R = QuatToMatrix(data.xquat + 4 * b);
    std::array<float, 12> xfm{};
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) xfm[static_cast<size_t>(3 * c + r)] = static_cast<float>(R(r, c));
    }
    for (int r = 0; r < 3; ++r)
      xfm[static_cast<size_t>(9 + r)] = static_cast<float>(data.xpos[3 * b + r]);
    rtcSetGeometryTransform(body.instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm.data());
    rtcCommitGeometry(body.instance);
    instances_[body.instance_id].R_W = R;
  }
  rtcCommitScene(top_.get());
  ThrowOnDeviceError(device_.get(), "updating moving bodies");
}

std::optional<SceneHit> EmbreeScene::Cast(const Eigen::Vector3d& origin_W,
                                          const Eigen::Vector3d& dir_W, double tnear_m,
                                          double tfar_m) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin_W.x());
  rh.ray.org_y = static_cast<float>(origin_W.y());
  rh.ray.org_z = static_cast<float>(origin_W.z());
  rh.ray.dir_x = static_cast<float>(dir_W.x());
  rh.ray.dir_y = static_cast<float>(dir_W.y());
  rh.ray.dir_z = static_cast<float>(dir_W.z());
  rh.ray.tnear = static_cast<float>(tnear_m);
  rh.ray.tfar = static_cast<float>(tfar_m);
  rh.ray.mask = kObstacleMask;
  rh.ray.time = 0.f;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(top_.get(), &context, &rh);
  std::optional<SceneHit> hit = ToHit(rh.hit.instID[0], rh.hit.geomID, rh.hit.primID, rh.ray.tfar);
  if (hit) hit->normal_W = NormalW(rh.hit.instID[0], {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z});
  return hit;
}

std::optional<SceneHit> EmbreeScene::ToHit(unsigned inst, unsigned geom, unsigned prim,
                                           float tfar) const {
  if (geom == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  if (inst >= instances_.size() || instances_[inst].space == nullptr) return std::nullopt;
  SceneHit hit;
  hit.range_m = tfar;
  hit.normal_W.setZero();
  hit.geom_id = instances_[inst].space->GeomOf(geom, prim);
  return hit;
}

Eigen::Vector3d EmbreeScene::NormalW(unsigned inst, const Eigen::Vector3d& Ng) const {
  // Every geometry sits in an instance; Embree reports the normal in the instance's frame.
  const Eigen::Vector3d n = instances_[inst].R_W * Ng;
  return n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
}

void EmbreeScene::CastPacket(const Eigen::Vector3d& origin_W, const Eigen::Vector3d* dirs_W,
                             int count, double tnear_m, double tfar_m,
                             std::optional<SceneHit>* hits, bool normals) const {
  static_assert(kPacketSize == 16);
  count = std::clamp(count, 0, kPacketSize);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  // A column's rays share one origin and fan out by a few degrees.
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) int valid[kPacketSize];
  alignas(64) RTCRayHit16 rh;
  for (int i = 0; i < kPacketSize; ++i) {
    const bool on = i < count;
    valid[i] = on ? -1 : 0;
    const Eigen::Vector3d& d = on ? dirs_W[i] : dirs_W[0];
    rh.ray.org_x[i] = static_cast<float>(origin_W.x());
    rh.ray.org_y[i] = static_cast<float>(origin_W.y());
    rh.ray.org_z[i] = static_cast<float>(origin_W.z());
    rh.ray.dir_x[i] = static_cast<float>(on ? d.x() : 1.0);
    rh.ray.dir_y[i] = static_cast<float>(on ? d.y() : 0.0);
    rh.ray.dir_z[i] = static_cast<float>(on ? d.z() : 0.0);
    rh.ray.tnear[i] = static_cast<float>(tnear_m);
    rh.ray.tfar[i] = static_cast<float>(tfar_m);
    rh.ray.mask[i] = kObstacleMask;
    rh.ray.time[i] = 0.f;
    rh.ray.flags[i] = 0;
    rh.ray.id[i] = static_cast<unsigned>(i);
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(valid, top_.get(), &context, &rh);
  for (int i = 0; i < count; ++i) {
    hits[i] = ToHit(rh.hit.instID[0][i], rh.hit.geomID[i], rh.hit.primID[i], rh.ray.tfar[i]);
  }
  if (!normals) return;
  for (int i = 0; i < count; ++i) {
    if (hits[i]) {
      hits[i]->normal_W =
          NormalW(rh.hit.instID[0][i], {rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]});
    }
  }
}

}  // namespace dwa3d::sim::sensors
