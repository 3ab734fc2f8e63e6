// Embree 3 ray-casting scene built from a MuJoCo model's geoms, for the LiDAR and rangefinder.
//
// Geoms are taken in world coordinates (W, z-up, metres). Curved primitives (plane, sphere,
// capsule, cylinder, ellipsoid) are intersected analytically, in double precision, as Embree user
// geometry; boxes and meshes are Embree triangles (exact for flat faces). Plane semantics follow
// MuJoCo's mj_ray: one-sided (seen from +z of the plane's frame) and finite where its half-size is
// positive.
//
// Geoms of bodies that never move (no joint and no mocap on the path to the world) are committed
// once. Every other body is one
// Embree instance whose transform Update() sets from mjData, so a moving obstacle is seen where it
// is at the last Update(). The subtree of the excluded root body (the drone) is left out entirely.
//
// Ownership: the scene copies what it needs from the model; the model may be destroyed afterwards.
// Thread safety: Cast() may be called from several threads at once; Update() must not run
// concurrently with anything else on the same scene.
#pragma once

#include <embree3/rtcore.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dwa3d::sim::sensors {

// Bad or unsupported geometry, an Embree failure, or a non-finite body pose. The message names the
// geom (or body) and the reason.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SceneConfig {
  // Geoms of this body and of all its descendants are excluded. "" excludes nothing; a name that is
  // not in the model also excludes nothing (see EmbreeScene::excluded_body_found()).
  std::string excluded_root_body = "hexarotor";
  // An unturned plane (a floor) is intersected without the general primitive's transforms; false
  // sends it through them (the reference: the same hits, bit for bit,
  // tests/sim/sensors/test_embree_scene.cc).
  bool plane_fast_path = true;
  void Validate() const {}
};

// Result of one ray cast into the scene (the planner's map has its own dwa3d::RayHit: voxels).
struct SceneHit {
  double range_m = 0.0;        // distance from the ray origin along the unit direction
  Eigen::Vector3d normal_W{};  // unit surface normal in W (sign arbitrary)
  int geom_id = -1;            // MuJoCo geom id
};

// RAII owners of Embree handles.
struct DeviceDeleter {
  void operator()(RTCDevice d) const noexcept { rtcReleaseDevice(d); }
};
struct SceneDeleter {
  void operator()(RTCScene s) const noexcept { rtcReleaseScene(s); }
};
using DevicePtr = std::unique_ptr<RTCDeviceTy, DeviceDeleter>;
using ScenePtr = std::unique_ptr<RTCSceneTy, SceneDeleter>;

class EmbreeScene {
 public:
  // Builds the scene from `model`'s geoms; moving bodies start at the model's reference pose
  // (qpos0). Throws SceneError on non-finite or non-positive sizes or poses, non-finite mesh
  // vertices, unsupported geom types (hfield) or an Embree failure. Degenerate mesh triangles are
  // dropped and listed in warnings().
  explicit EmbreeScene(const mjModel& model, const SceneConfig& config = {});
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Moves every moving body's instance to its pose in `data` (xpos/xquat, as left by mj_forward or
  // mj_kinematics). `data` must belong to the model the scene was built from. Throws SceneError
  // naming the body if a pose is not finite (the scene is then left at its previous poses).
  void Update(const mjData& data);

  // Nearest hit with range in [tnear_m, tfar_m] along `dir_W` (unit) from `origin_W`, or nullopt.
  // Inputs must be finite: this is the per-ray hot path, so the sensors check their poses instead.
  std::optional<SceneHit> Cast(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                               double tnear_m, double tfar_m) const;

  // Up to kPacketSize rays from one origin in one Embree packet: hits[i] for dirs_W[i], the same
  // as Cast() gives for that ray (tests/sim/sensors/test_embree_scene.cc compares them). With
  // `normals` false the hits' normal_W is left zero: the normal is a tenth of a LiDAR frame's
  // time, and only the grazing-angle dropout reads it.
  static constexpr int kPacketSize = 16;
  void CastPacket(const Eigen::Vector3d& origin_W, const Eigen::Vector3d* dirs_W, int count,
                  double tnear_m, double tfar_m, std::optional<SceneHit>* hits,
                  bool normals = true) const;

  const std::vector<std::string>& warnings() const { return warnings_; }
  bool excluded_body_found() const { return excluded_body_found_; }
  int geom_count() const { return geom_count_; }  // geoms in the scene (static and moving)
  int moving_body_count() const { return static_cast<int>(bodies_.size()); }

  // Geometry masks: every geometry carries kObstacleMask and rays are cast with it.
  static constexpr unsigned kObstacleMask = 0x1u;

  // One Embree scene of geoms in one frame (world or a body); defined in the .cc.
  struct Space;

 private:
  // A hit's range and geom (normal_W zero); NormalW: its normal from Embree's Ng.
  std::optional<SceneHit> ToHit(unsigned inst, unsigned geom, unsigned prim, float tfar) const;
  Eigen::Vector3d NormalW(unsigned inst, const Eigen::Vector3d& Ng) const;

  struct MovingBody {
    int body_id;
    std::unique_ptr<Space> space;
    RTCGeometry instance;  // owned by top_ (attached), released with it
    unsigned instance_id;
  };

  DevicePtr device_;
  ScenePtr top_;
  std::unique_ptr<Space> static_space_;
  std::vector<MovingBody> bodies_;
  struct Instance {
    const Space* space = nullptr;
    Eigen::Matrix3d R_W = Eigen::Matrix3d::Identity();  // instance rotation, for hit normals
  };
  std::vector<Instance> instances_;  // indexed by top-level geometry id
  std::vector<std::string> body_names_;
  std::vector<std::string> warnings_;
  bool excluded_body_found_ = false;
  int geom_count_ = 0;
};

// "name" of a MuJoCo geom, or "#id" when it has none.
std::string GeomName(const mjModel& model, int geom_id);
// MJCF's name of a geom type ("box", "mesh", ...), "unknown" for a value it does not name.
const char* GeomTypeName(int type);

}  // namespace dwa3d::sim::sensors
