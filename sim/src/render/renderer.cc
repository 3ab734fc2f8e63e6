#include "dwa3d/sim/render/renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "dwa3d/sim/mujoco_handle.h"

namespace dwa3d::sim::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A perceptually ordered colour scale (viridis stops), t in [0, 1].
std::array<float, 4> ScaleColor(double t) {
  static constexpr float kStops[5][3] = {{0.267f, 0.005f, 0.329f},
                                         {0.229f, 0.322f, 0.546f},
                                         {0.128f, 0.567f, 0.551f},
                                         {0.369f, 0.789f, 0.383f},
                                         {0.993f, 0.906f, 0.144f}};
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) * 4.0 : 0.0;
  const int i = std::min(3, static_cast<int>(t));
  const float f = static_cast<float>(t - i);
  std::array<float, 4> c{};
  for (int k = 0; k < 3; ++k) c[k] = kStops[i][k] * (1 - f) + kStops[i + 1][k] * f;
  c[3] = 1.0f;
  return c;
}

constexpr const char* kForwardCamera = "fpv";

}  // namespace

std::vector<Voxel> OccupiedVoxels(const OccupancyMap& map, std::size_t max_voxels) {
  std::vector<Voxel> voxels;
  map.ForEachOccupiedLeaf([&](const OccupiedLeaf& leaf) {
    voxels.push_back({leaf.center_W, leaf.size_m});
  });
  if (voxels.size() > max_voxels) {
    std::nth_element(
        voxels.begin(), voxels.begin() + static_cast<std::ptrdiff_t>(max_voxels), voxels.end(),
        [](const Voxel& a, const Voxel& b) { return a.center_W.z() < b.center_W.z(); });
    voxels.resize(max_voxels);
  }
  return voxels;
}

std::size_t Overlays::geom_count() const {
  return trajectory_W.size() + 2 * global_path_W.size() + 1 + goals_W.size() + voxels.size() +
         std::min(lidar_points_W.size(), kMaxLidarPoints) + beam.size();
}

struct Renderer::Impl {
  const mjModel& m;
  DataPtr d;
  mjvScene scn;
  mjrContext con;
  mjvOption opt;
  int vehicle_body = -1;
  std::string vehicle_name;
  std::optional<mjvGLCamera> last_camera;
  int last_w = 0, last_h = 0;

  explicit Impl(const mjModel& model) : m(model), d(MakeData(model)) {
    mjv_defaultScene(&scn);
    mjr_defaultContext(&con);
    mjv_defaultOption(&opt);
  }
  ~Impl() {
    mjr_freeContext(&con);
    mjv_freeScene(&scn);
  }

  bool IsVehicleGeom(int g) const {
    return vehicle_body >= 0 && m.body_rootid[m.geom_bodyid[g]] == vehicle_body;
  }

  // The axis-aligned box around every geom that is neither the drone nor a plane.
  Eigen::AlignedBox3d WorldBox() const {
    Eigen::AlignedBox3d box;  // empty
    for (int g = 0; g < m.ngeom; ++g) {
      if (IsVehicleGeom(g) || m.geom_type[g] == mjGEOM_PLANE) continue;
      const mjtNum* s = m.geom_size + 3 * g;
      Eigen::Vector3d half;
      switch (m.geom_type[g]) {
        case mjGEOM_BOX:
        case mjGEOM_ELLIPSOID:
          half = Eigen::Vector3d(s[0], s[1], s[2]);
          break;
        case mjGEOM_CYLINDER:
          half = Eigen::Vector3d(s[0], s[0], s[1]);
          break;
        case mjGEOM_CAPSULE:
          half = Eigen::Vector3d(s[0], s[0], s[1] + s[0]);
          break;
        case mjGEOM_SPHERE:
          half = Eigen::Vector3d::Constant(s[0]);
          break;
        default:
          half = Eigen::Vector3d::Constant(m.geom_rbound[g]);
      }
      Eigen::Matrix3d R;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) R(r, c) = d->geom_xmat[9 * g + 3 * r + c];
      const Eigen::Vector3d extent = R.cwiseAbs() * half;
      const Eigen::Vector3d p(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1],
                              d->geom_xpos[3 * g + 2]);
      box.extend(p - extent);
      box.extend(p + extent);
    }
    if (box.isEmpty()) {  // nothing but the drone and the ground
      box = Eigen::AlignedBox3d(Eigen::Vector3d(-3, -3, 0), Eigen::Vector3d(3, 3, 3));
    }
    return box;
  }

  // The distance at which a box of half extents (ha horizontally, hb vertically in the image)
  // fills the view.
  double FitDistance(double ha, double hb, double aspect) const {
    const double t = std::tan(0.5 * m.vis.global.fovy * kPi / 180.0);
    return 1.08 * std::max(hb / t, ha / (t * aspect));
  }

  mjvCamera Camera(const std::string& name, double aspect, const Eigen::AlignedBox3d& world) const {
    mjvCamera cam;
    mjv_defaultCamera(&cam);
    if (name == "chase" || name == "top" || name == "side") {
      cam.type = mjCAMERA_FREE;
      if (name == "chase") {
        const mjtNum* p = d->xpos + 3 * vehicle_body;
        const mjtNum* R = d->xmat + 9 * vehicle_body;
        for (int k = 0; k < 3; ++k) cam.lookat[k] = p[k];
        cam.azimuth = std::atan2(R[3], R[0]) * 180.0 / kPi;  // the heading
        cam.elevation = -22.0;
        // 2.5 m back, or short of the first wall behind the drone (in tunnels and rooms).
        const Eigen::Vector3d back = -Forward(cam);
        const Eigen::Vector3d from = Eigen::Vector3d(p[0], p[1], p[2]) + 0.5 * back;
        int geom = -1;
        const mjtNum hit =
            mj_ray(&m, d.get(), from.data(), back.data(), nullptr, 1, vehicle_body, &geom);
        cam.distance = hit >= 0 ? std::clamp(0.5 + hit - 0.2, 0.8, 2.5) : 2.5;
        return cam;
      }
      const Eigen::Vector3d c = world.center(), h = 0.5 * world.sizes();
      cam.azimuth = 90.0;  // image right = +x
      if (name == "top") {
        for (int k = 0; k < 2; ++k) cam.lookat[k] = c[k];
        cam.lookat[2] = world.min().z();
        cam.elevation = -90.0;  // image up = +y
        cam.distance = 2.0 * h.z() + FitDistance(h.x(), h.y(), aspect);
      } else {
        for (int k = 0; k < 3; ++k) cam.lookat[k] = c[k];
        cam.elevation = 0.0;  // from -y, looking along +y
        cam.distance = h.y() + FitDistance(h.x(), h.z(), aspect);
      }
      return cam;
    }
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid =
        mj_name2id(&m, mjOBJ_CAMERA, name == "forward" ? kForwardCamera : name.c_str());
    return cam;
  }

  static Eigen::Vector3d Forward(const mjvCamera& cam) {
    const double az = cam.azimuth * kPi / 180.0, el = cam.elevation * kPi / 180.0;
    return Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  }

  // Voxels that would hide the view: for top, the ceiling (the world's top 0.5 m); for side,
  // the near wall (the world's -y 0.5 m); otherwise those within 0.5 m of the camera.
  std::function<bool(const Eigen::Vector3d&)> VoxelCull(const std::string& camera,
                                                        const mjvCamera& cam,
                                                        const Eigen::AlignedBox3d& world) const {
    if (camera == "top") {
      return [z = world.max().z() - 0.5](const Eigen::Vector3d& p) { return p.z() > z; };
    }
    if (camera == "side") {
      return [y = world.min().y() + 0.5](const Eigen::Vector3d& p) { return p.y() < y; };
    }
    Eigen::Vector3d eye;
    if (cam.type == mjCAMERA_FREE) {
      eye = Eigen::Vector3d(cam.lookat[0], cam.lookat[1], cam.lookat[2]) -
            cam.distance * Forward(cam);
    } else {
      const mjtNum* c = d->cam_xpos + 3 * cam.fixedcamid;
      eye = Eigen::Vector3d(c[0], c[1], c[2]);
    }
    return [eye](const Eigen::Vector3d& p) { return (p - eye).norm() < 0.5; };
  }

  mjvGeom* NewGeom(int type, const mjtNum size[3], const mjtNum pos[3], const float rgba[4]) {
    mjvGeom* g = scn.geoms + scn.ngeom++;
    mjv_initGeom(g, type, size, pos, nullptr, rgba);
    g->emission = 0.35f;
    return g;
  }
  void Connector(int type, double width, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 const float rgba[4]) {
    const mjtNum zero[3] = {0, 0, 0};
    mjvGeom* g = NewGeom(type, zero, zero, rgba);
    mjv_makeConnector(g, type, width, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
  }
  void Sphere(const Eigen::Vector3d& p, double r, const float rgba[4]) {
    const mjtNum size[3] = {r, r, r}, pos[3] = {p.x(), p.y(), p.z()};
    NewGeom(mjGEOM_SPHERE, size, pos, rgba);
  }
  void Box(const Eigen::Vector3d& p, double half, const float rgba[4]) {
    const mjtNum size[3] = {half, half, half}, pos[3] = {p.x(), p.y(), p.z()};
    NewGeom(mjGEOM_BOX, size, pos, rgba)->emission = 0.2f;
  }

  void AddOverlays(const Overlays& o, const std::function<bool(const Eigen::Vector3d&)>& cull) {
    double zlo = std::numeric_limits<double>::infinity(), zhi = -zlo;
    for (const Voxel& v : o.voxels) {
      zlo = std::min(zlo, v.center_W.z());
      zhi = std::max(zhi, v.center_W.z());
    }
    for (const Voxel& v : o.voxels) {
      if (cull(v.center_W)) continue;
      const auto c = ScaleColor(zhi > zlo ? (v.center_W.z() - zlo) / (zhi - zlo) : 0.0);
      Box(v.center_W, 0.45 * v.size_m, c.data());
    }
    const std::size_t n_points = o.lidar_points_W.size();
    const std::size_t stride =
        (n_points + Overlays::kMaxLidarPoints - 1) / Overlays::kMaxLidarPoints;
    for (std::size_t i = 0; i < n_points; i += std::max<std::size_t>(1, stride)) {
      Box(o.lidar_points_W[i].cast<double>(), 0.012, OverlayColors::kLidar);
    }
    for (std::size_t i = 1; i < o.trajectory_W.size(); ++i) {
      const double v = i < o.speed_mps.size() ? o.speed_mps[i] : 0.0;
      const auto c = ScaleColor(o.speed_max_mps > 0 ? v / o.speed_max_mps : 0.0);
      if ((o.trajectory_W[i] - o.trajectory_W[i - 1]).norm() > 1e-6) {
        Connector(mjGEOM_CAPSULE, 0.02, o.trajectory_W[i - 1], o.trajectory_W[i], c.data());
      }
    }
    for (std::size_t i = 0; i < o.global_path_W.size(); ++i) {
      Sphere(o.global_path_W[i], 0.035, OverlayColors::kPath);
      if (i > 0) {
        Connector(mjGEOM_CAPSULE, 0.012, o.global_path_W[i - 1], o.global_path_W[i],
                  OverlayColors::kPath);
      }
    }
    for (const BeamRay& r : o.beam) {
      const bool hit = r.hit_m >= 0.0;
      const Eigen::Vector3d end = r.origin_W + r.dir_W * (hit ? r.hit_m : r.length_m);
      Connector(mjGEOM_LINE, hit ? 2.0 : 1.0, r.origin_W, end,
                hit ? OverlayColors::kRayHit : OverlayColors::kRayFree);
    }
    for (const Eigen::Vector3d& g : o.goals_W) Sphere(g, 0.12, OverlayColors::kGoal);
    if (o.subgoal_W) Sphere(*o.subgoal_W, 0.08, OverlayColors::kSubgoal);
  }
};

Renderer::Renderer(const mjModel& model, const EglContext& gl, const std::string& vehicle_body)
    : gl_(gl), impl_(std::make_unique<Impl>(model)) {
  gl_.MakeCurrent();
  impl_->vehicle_body = mj_name2id(&model, mjOBJ_BODY, vehicle_body.c_str());
  impl_->vehicle_name = vehicle_body;
  try {
    mjr_makeContext(&model, &impl_->con, mjFONTSCALE_100);
  } catch (const MujocoError& e) {
    throw RenderUnavailable(std::string("MuJoCo could not make its render context: ") + e.what());
  }
  if (impl_->con.offFBO == 0) {
    throw RenderUnavailable("MuJoCo made no offscreen framebuffer in this GL context");
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->con);
  mjv_makeScene(&model, &impl_->scn, model.ngeom + model.nsite + 2000);
}

Renderer::~Renderer() = default;

int Renderer::buffer_width() const { return impl_->con.offWidth; }
int Renderer::buffer_height() const { return impl_->con.offHeight; }

void CheckCameraName(const mjModel& m, const std::string& camera, const std::string& vehicle_body) {
  if (camera == "chase" && mj_name2id(&m, mjOBJ_BODY, vehicle_body.c_str()) < 0) {
    throw std::invalid_argument("camera 'chase': the world has no body '" + vehicle_body +
                                "' to follow");
  }
  if (camera == "chase" || camera == "top" || camera == "side") return;
  if (camera == "forward") {
    if (mj_name2id(&m, mjOBJ_CAMERA, kForwardCamera) < 0) {
      throw std::invalid_argument("camera 'forward': the vehicle has no 'fpv' camera");
    }
    return;
  }
  if (mj_name2id(&m, mjOBJ_CAMERA, camera.c_str()) < 0) {
    std::string known;
    for (int i = 0; i < m.ncam; ++i) {
      const char* n = mj_id2name(&m, mjOBJ_CAMERA, i);
      if (n != nullptr && std::string(n) != kForwardCamera) known.append(", ").append(n);
    }
    throw std::invalid_argument("camera '" + camera +
                                "': no such camera (expected chase, top, side, forward" + known +
                                ")");
  }
}

void Renderer::CheckCamera(const std::string& camera) const {
  CheckCameraName(impl_->m, camera, impl_->vehicle_name);
}

RgbImage Renderer::Render(const mjData& data, const std::string& camera, int width, int height,
                          const Overlays& overlays, const std::string& label) {
  Impl& s = *impl_;
  CheckCamera(camera);
  if (width < 1 || height < 1 || width > s.con.offWidth || height > s.con.offHeight) {
    throw std::invalid_argument(
        "image size " + std::to_string(width) + "x" + std::to_string(height) +
        " does not fit the model's offscreen buffer " + std::to_string(s.con.offWidth) + "x" +
        std::to_string(s.con.offHeight) + " (<visual><global offwidth offheight/>)");
  }
  gl_.MakeCurrent();
  mj_copyData(s.d.get(), &s.m, &data);
  const int needed = s.m.ngeom + s.m.nsite + 2000 + static_cast<int>(overlays.geom_count());
  if (s.scn.maxgeom < needed) {
    mjv_freeScene(&s.scn);
    mjv_makeScene(&s.m, &s.scn, needed + needed / 4);
  }
  // No shadows: they double the cost of every overlay geom (40k voxels: 1.43 s -> 0.88 s per
  // 1280 x 720 frame on llvmpipe), and the overlays' emission keeps them readable without.
  s.scn.flags[mjRND_SHADOW] = 0;
  const Eigen::AlignedBox3d world = s.WorldBox();
  mjvCamera cam = s.Camera(camera, static_cast<double>(width) / height, world);
  mjv_updateScene(&s.m, s.d.get(), &s.opt, nullptr, &cam, mjCAT_ALL, &s.scn);
  s.AddOverlays(overlays, s.VoxelCull(camera, cam, world));
  const mjrRect viewport = {0, 0, width, height};
  mjr_setBuffer(mjFB_OFFSCREEN, &s.con);
  mjr_render(viewport, &s.scn, &s.con);
  if (!label.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label.c_str(), nullptr, &s.con);
  }
  RgbImage bottom_up(width, height);
  mjr_readPixels(bottom_up.rgb.data(), nullptr, viewport, &s.con);
  RgbImage image(width, height);
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y)
    std::copy_n(bottom_up.at(0, height - 1 - y), row, image.at(0, y));
  s.last_camera = mjv_averageCamera(s.scn.camera, s.scn.camera + 1);
  s.last_w = width;
  s.last_h = height;
  return image;
}

std::optional<Eigen::Vector2d> Renderer::Project(const Eigen::Vector3d& p_W) const {
  const Impl& s = *impl_;
  if (!s.last_camera) return std::nullopt;
  const mjvGLCamera& c = *s.last_camera;
  const Eigen::Vector3d pos(c.pos[0], c.pos[1], c.pos[2]);
  const Eigen::Vector3d fwd =
      Eigen::Vector3d(c.forward[0], c.forward[1], c.forward[2]).normalized();
  const Eigen::Vector3d up = Eigen::Vector3d(c.up[0], c.up[1], c.up[2]).normalized();
  const Eigen::Vector3d right = fwd.cross(up);
  const Eigen::Vector3d q = p_W - pos;
  const double depth = q.dot(fwd);
  if (depth <= c.frustum_near) return std::nullopt;
  // mjr_render's frustum: left/right = center -+ aspect * (top - bottom) / 2 at the near plane.
  const double aspect = static_cast<double>(s.last_w) / s.last_h;
  const double half_w = 0.5 * aspect * (c.frustum_top - c.frustum_bottom);
  const double xn = c.frustum_near * q.dot(right) / depth;
  const double yn = c.frustum_near * q.dot(up) / depth;
  const double u = (xn - (c.frustum_center - half_w)) / (2 * half_w) * s.last_w;
  const double v = (c.frustum_top - yn) / (c.frustum_top - c.frustum_bottom) * s.last_h;
  return Eigen::Vector2d(u, v);
}

}  // namespace dwa3d::sim::render
