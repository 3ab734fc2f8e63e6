#include "dwa3d/sim/report/replay.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/sensors/embree_scene.h"

namespace dwa3d::sim::report {
namespace {

static_assert(std::endian::native == std::endian::little, "replay.bin is written as in memory");

constexpr double kEps = 1e-9;

std::int16_t Centimetres(double m) {
  const double cm = std::round(m * 100.0);
  return static_cast<std::int16_t>(std::clamp(cm, -32767.0, 32767.0));
}

std::int16_t Milli(double x) {
  return static_cast<std::int16_t>(std::clamp(std::round(x * 1000.0), -32767.0, 32767.0));
}

std::uint16_t Unit16(double v) {
  return static_cast<std::uint16_t>(std::round(std::clamp(v, 0.0, 1.0) * 65535.0));
}

// One voxel key packed in 48 bits, so sets sort and diff as integers.
std::uint64_t Pack(const octomap::OcTreeKey& k) {
  return (static_cast<std::uint64_t>(k[0]) << 32) | (static_cast<std::uint64_t>(k[1]) << 16) |
         static_cast<std::uint64_t>(k[2]);
}

void AppendKey(std::uint64_t packed, std::vector<std::uint16_t>* out) {
  out->push_back(static_cast<std::uint16_t>(packed >> 32));
  out->push_back(static_cast<std::uint16_t>(packed >> 16));
  out->push_back(static_cast<std::uint16_t>(packed));
}

}  // namespace

std::vector<std::uint64_t> OccupiedVoxelKeys(const OccupancyMap& map) {
  std::vector<std::uint64_t> keys;
  map.ForEachOccupiedLeaf([&keys](const OccupiedLeaf& leaf) {
    const octomap::OcTreeKey& lo = leaf.key_lo;
    for (int x = 0; x < leaf.cells; ++x) {
      for (int y = 0; y < leaf.cells; ++y) {
        for (int z = 0; z < leaf.cells; ++z) {
          keys.push_back(Pack(octomap::OcTreeKey(static_cast<std::uint16_t>(lo[0] + x),
                                                 static_cast<std::uint16_t>(lo[1] + y),
                                                 static_cast<std::uint16_t>(lo[2] + z))));
        }
      }
    }
  });
  std::sort(keys.begin(), keys.end());
  return keys;
}

namespace {

nlohmann::json Vec(const double* v, int n) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < n; ++i) a.push_back(std::round(v[i] * 1e6) / 1e6);
  return a;
}

bool InSubtree(const mjModel& m, int body, int root) {
  for (int b = body; b > 0; b = m.body_parentid[b]) {
    if (b == root) return true;
  }
  return false;
}

}  // namespace

void ReplayConfig::Validate() const {
  if (lidar_every_cycles < 1) throw std::invalid_argument("replay.lidar_every_cycles must be >= 1");
  if (lidar_max_points < 0) throw std::invalid_argument("replay.lidar_max_points must be >= 0");
  if (map_every_cycles < 1) throw std::invalid_argument("replay.map_every_cycles must be >= 1");
  if (!(map_keyframe_s > 0)) throw std::invalid_argument("replay.map_keyframe_s must be > 0");
}

struct ReplayRecorder::Impl {
  ReplayConfig config;
  double period_s = 0.1;
  std::vector<std::string> mover_names;
  std::vector<int> mover_mocap;  // resolved at the first look
  bool first = true;
  std::string error;  // the first failure (the run goes on; Write reports it)
  double resolution_m = 0.1;
  int key_origin = 32768;

  std::size_t rows_seen = 0;
  double next_t = 0.0;
  std::vector<float> cycle_t;
  std::vector<std::uint32_t> eval_begin{0};
  std::vector<std::int16_t> cand_v;
  std::vector<std::uint16_t> cand_terms;
  std::vector<std::uint8_t> cand_flags;
  std::vector<std::uint32_t> beam_begin{0};
  std::vector<float> beam_origin;
  std::vector<std::int16_t> beam_end;
  std::vector<std::uint8_t> beam_hit;  // one bit per ray
  std::size_t beam_rays = 0;
  std::vector<std::uint32_t> lidar_cycle, lidar_begin{0};
  std::vector<float> lidar_origin;
  std::vector<std::int16_t> lidar_pts;
  std::vector<std::uint32_t> map_cycle, map_add_begin{0}, map_del_begin{0};
  std::vector<std::uint8_t> map_is_key;
  std::vector<std::uint16_t> map_add, map_del;
  std::vector<std::uint64_t> map_prev;
  std::size_t map_max = 0;  // the largest set: the browser sizes its voxel buffer with it
  double last_keyframe_t = -std::numeric_limits<double>::infinity();
  std::vector<float> mover_pos;

  void Record(const run::RunView& v, const run::TrajectorySample& row, bool latest);
};

ReplayRecorder::ReplayRecorder(const ReplayConfig& config, double navigator_period_s,
                               std::vector<std::string> mover_bodies)
    : impl_(std::make_unique<Impl>()) {
  config.Validate();
  impl_->config = config;
  impl_->period_s = navigator_period_s;
  impl_->mover_names = std::move(mover_bodies);
}

ReplayRecorder::~ReplayRecorder() = default;

double ReplayRecorder::NextTime_s() const { return impl_->next_t; }

void ReplayRecorder::Observe(const run::RunView& view) noexcept {
  Impl& s = *impl_;
  try {
    if (s.first) {
      s.first = false;
      for (const std::string& name : s.mover_names) {
        const int body = mj_name2id(view.model, mjOBJ_BODY, name.c_str());
        s.mover_mocap.push_back(body >= 0 ? view.model->body_mocapid[body] : -1);
      }
      if (view.navigator) {
        s.resolution_m = view.navigator->map().resolution();
        octomap::OcTreeKey origin;
        view.navigator->map().KeyOf(Eigen::Vector3d::Zero(), &origin);  // always in range
        s.key_origin = origin[0];
      }
    }
    if (!view.trajectory || !view.navigator) return;
    const std::size_t n = view.trajectory->size();
    for (std::size_t i = s.rows_seen; i < n; ++i) s.Record(view, (*view.trajectory)[i], i + 1 == n);
    if (n > s.rows_seen) s.next_t = view.trajectory->back().t_s + s.period_s - 1e-6;
    s.rows_seen = n;
  } catch (const std::exception& e) {
    if (s.error.empty()) s.error = e.what();
  }
}

void ReplayRecorder::Impl::Record(const run::RunView& v, const run::TrajectorySample& row,
                                  bool latest) {
  const std::uint32_t cycle = static_cast<std::uint32_t>(cycle_t.size());
  cycle_t.push_back(static_cast<float>(row.t_s));
  // The navigator holds only the latest cycle's records: an older row (never expected, the
  // recorder looks every cycle) gets none.
  const Evaluation* eval = latest ? v.navigator->LastEvaluation() : nullptr;
  if (eval) {
    const Twist& chosen = row.command;
    const bool brake = row.state == NavigatorState::kEmergencyBrake;
    for (const CandidateEvaluation& c : eval->candidates) {
      cand_v.insert(cand_v.end(), {Milli(c.v.vx_mps), Milli(c.v.vz_mps), Milli(c.v.wz_radps)});
      cand_terms.insert(cand_terms.end(), {Unit16(c.terms.head_psi), Unit16(c.terms.head_z),
                                           Unit16(c.terms.dist), Unit16(c.terms.vel), Unit16(c.g)});
      const bool is_chosen = !brake && c.admissible && c.v.vx_mps == chosen.vx_mps &&
                             c.v.vz_mps == chosen.vz_mps && c.v.wz_radps == chosen.wz_radps;
      cand_flags.push_back(static_cast<std::uint8_t>((c.admissible ? 1 : 0) | (is_chosen ? 2 : 0)));
    }
  }
  eval_begin.push_back(static_cast<std::uint32_t>(cand_flags.size()));

  const std::vector<BeamRay> beam = latest ? v.navigator->ChosenBeam() : std::vector<BeamRay>{};
  const Eigen::Vector3d origin = beam.empty() ? Eigen::Vector3d::Zero() : beam.front().origin_W;
  beam_origin.insert(beam_origin.end(),
                     {static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                      static_cast<float>(origin.z())});
  for (const BeamRay& r : beam) {
    const double reach = r.hit_m >= 0 ? std::min(r.hit_m, r.length_m) : r.length_m;
    const Eigen::Vector3d end = r.origin_W + reach * r.dir_W - origin;
    beam_end.insert(beam_end.end(),
                    {Centimetres(end.x()), Centimetres(end.y()), Centimetres(end.z())});
    if (beam_rays % 8 == 0) beam_hit.push_back(0);
    if (r.hit_m >= 0) beam_hit.back() |= static_cast<std::uint8_t>(1u << (beam_rays % 8));
    ++beam_rays;
  }
  beam_begin.push_back(static_cast<std::uint32_t>(beam_rays));

  if (latest && v.last_cloud &&
      cycle % static_cast<std::uint32_t>(config.lidar_every_cycles) == 0) {
    const PointCloud& cloud = *v.last_cloud;
    const Eigen::Vector3d o = cloud.X_WS.translation();
    const std::size_t count = cloud.points_S.size();
    const std::size_t max_pts = static_cast<std::size_t>(config.lidar_max_points);
    const std::size_t stride =
        max_pts == 0 ? 0 : std::max<std::size_t>(1, (count + max_pts - 1) / max_pts);
    lidar_cycle.push_back(cycle);
    lidar_origin.insert(lidar_origin.end(), {static_cast<float>(o.x()), static_cast<float>(o.y()),
                                             static_cast<float>(o.z())});
    for (std::size_t i = 0; stride > 0 && i < count; i += stride) {
      const Eigen::Vector3d d = cloud.X_WS.linear() * cloud.points_S[i].cast<double>();
      lidar_pts.insert(lidar_pts.end(),
                       {Centimetres(d.x()), Centimetres(d.y()), Centimetres(d.z())});
    }
    lidar_begin.push_back(static_cast<std::uint32_t>(lidar_pts.size() / 3));
  }

  if (latest && cycle % static_cast<std::uint32_t>(config.map_every_cycles) == 0) {
    std::vector<std::uint64_t> keys = OccupiedVoxelKeys(v.navigator->map());
    const bool key = row.t_s - last_keyframe_t >= config.map_keyframe_s - kEps;
    map_cycle.push_back(cycle);
    map_is_key.push_back(key ? 1 : 0);
    if (key) {
      last_keyframe_t = row.t_s;
      for (std::uint64_t k : keys) AppendKey(k, &map_add);
    } else {
      std::vector<std::uint64_t> added, removed;
      std::set_difference(keys.begin(), keys.end(), map_prev.begin(), map_prev.end(),
                          std::back_inserter(added));
      std::set_difference(map_prev.begin(), map_prev.end(), keys.begin(), keys.end(),
                          std::back_inserter(removed));
      for (std::uint64_t k : added) AppendKey(k, &map_add);
      for (std::uint64_t k : removed) AppendKey(k, &map_del);
    }
    map_add_begin.push_back(static_cast<std::uint32_t>(map_add.size() / 3));
    map_del_begin.push_back(static_cast<std::uint32_t>(map_del.size() / 3));
    map_max = std::max(map_max, keys.size());
    map_prev = std::move(keys);
  }

  for (int id : mover_mocap) {
    const mjtNum* p = id >= 0 ? v.data->mocap_pos + 3 * id : nullptr;
    for (int k = 0; k < 3; ++k) mover_pos.push_back(p ? static_cast<float>(p[k]) : 0.0f);
  }
}

nlohmann::json ReplayRecorder::Write(const std::filesystem::path& run_dir) const {
  const Impl& s = *impl_;
  nlohmann::json arrays = nlohmann::json::object();
  std::string blob;
  auto add = [&](const char* name, const char* type, const auto& v) {
    while (blob.size() % 8 != 0) blob.push_back('\0');
    arrays[name] = {{"type", type}, {"offset", blob.size()}, {"count", v.size()}};
    const std::size_t bytes = v.size() * sizeof(v[0]);
    if (bytes > 0) blob.append(reinterpret_cast<const char*>(v.data()), bytes);
  };
  add("cycle_t", "f32", s.cycle_t);
  add("eval_begin", "u32", s.eval_begin);
  add("cand_v", "i16", s.cand_v);
  add("cand_terms", "u16", s.cand_terms);
  add("cand_flags", "u8", s.cand_flags);
  add("beam_begin", "u32", s.beam_begin);
  add("beam_origin", "f32", s.beam_origin);
  add("beam_end", "i16", s.beam_end);
  add("beam_hit", "u8", s.beam_hit);
  add("lidar_cycle", "u32", s.lidar_cycle);
  add("lidar_begin", "u32", s.lidar_begin);
  add("lidar_origin", "f32", s.lidar_origin);
  add("lidar_pts", "i16", s.lidar_pts);
  add("map_cycle", "u32", s.map_cycle);
  add("map_is_key", "u8", s.map_is_key);
  add("map_add_begin", "u32", s.map_add_begin);
  add("map_del_begin", "u32", s.map_del_begin);
  add("map_add", "u16", s.map_add);
  add("map_del", "u16", s.map_del);
  add("mover_pos", "f32", s.mover_pos);
  nlohmann::json header = {{"format", "dwa3d-replay"},
                           {"version", 2},
                           {"cycles", s.cycle_t.size()},
                           {"navigator_period_s", s.period_s},
                           {"resolution_m", s.resolution_m},
                           {"key_origin", s.key_origin},
                           {"terms", {"head_psi", "head_z", "dist", "vel", "g"}},
                           {"lidar_every_cycles", s.config.lidar_every_cycles},
                           {"lidar_max_points", s.config.lidar_max_points},
                           {"map_every_cycles", s.config.map_every_cycles},
                           {"map_keyframe_s", s.config.map_keyframe_s},
                           {"map_max_voxels", s.map_max},
                           {"movers", s.mover_names},
                           {"error", s.error},
                           {"arrays", arrays}};
  std::string head = header.dump();
  while ((8 + 4 + head.size()) % 8 != 0) head.push_back(' ');
  std::string file = "DWA3DRP1";
  const std::uint32_t n = static_cast<std::uint32_t>(head.size());
  file.append(reinterpret_cast<const char*>(&n), 4);
  file += head;
  file += blob;
  WriteFileAtomically(run_dir / "replay.bin", file);
  return {{"status", s.error.empty() ? "recorded" : "failed"},
          {"reason", s.error},
          {"cycles", s.cycle_t.size()},
          {"candidates", s.cand_flags.size()},
          {"lidar_frames", s.lidar_cycle.size()},
          {"map_samples", s.map_cycle.size()},
          {"bytes", file.size()}};
}

nlohmann::json WorldJson(const mjModel& m, const mjData& d, const std::string& vehicle_body,
                         const std::vector<std::string>& mover_bodies) {
  const int vehicle = mj_name2id(&m, mjOBJ_BODY, vehicle_body.c_str());
  std::vector<int> movers;
  for (const std::string& b : mover_bodies) movers.push_back(mj_name2id(&m, mjOBJ_BODY, b.c_str()));
  nlohmann::json geoms = nlohmann::json::array();
  nlohmann::json meshes = nlohmann::json::array();
  std::vector<int> mesh_index(static_cast<std::size_t>(m.nmesh), -1);
  for (int g = 0; g < m.ngeom; ++g) {
    // Height fields and unnamed types are not drawn.
    const int geom_type = m.geom_type[g];
    const char* type = geom_type == mjGEOM_HFIELD ? nullptr : sensors::GeomTypeName(geom_type);
    if (type && std::strcmp(type, "unknown") == 0) type = nullptr;
    const int mat = m.geom_matid[g];
    const float* rgba = mat >= 0 ? m.mat_rgba + 4 * mat : m.geom_rgba + 4 * g;
    if (!type || rgba[3] <= 0.0f || m.geom_group[g] >= 3) continue;
    const int body = m.geom_bodyid[g];
    // The geom's pose in the frame the replay moves it with.
    std::string frame = "world";
    int frame_body = 0;
    if (vehicle > 0 && InSubtree(m, body, vehicle)) {
      frame = "vehicle";
      frame_body = vehicle;
    }
    for (std::size_t k = 0; k < movers.size(); ++k) {
      if (movers[k] > 0 && InSubtree(m, body, movers[k])) {
        frame = "mover:" + mover_bodies[k];
        frame_body = movers[k];
      }
    }
    mjtNum q_WG[4], pos[3], quat[4];
    mju_mat2Quat(q_WG, d.geom_xmat + 9 * g);
    if (frame_body == 0) {
      mju_copy3(pos, d.geom_xpos + 3 * g);
      mju_copy(quat, q_WG, 4);
    } else {  // X_FG = X_WF^-1 X_WG
      mjtNum q_FW[4], dp[3];
      mju_negQuat(q_FW, d.xquat + 4 * frame_body);
      mju_sub3(dp, d.geom_xpos + 3 * g, d.xpos + 3 * frame_body);
      mju_rotVecQuat(pos, dp, q_FW);
      mju_mulQuat(quat, q_FW, q_WG);
    }
    const char* name = mj_id2name(&m, mjOBJ_GEOM, g);
    const char* body_name = mj_id2name(&m, mjOBJ_BODY, body);
    const double rgba_d[4] = {rgba[0], rgba[1], rgba[2], rgba[3]};
    nlohmann::json j = {{"name", name ? name : ""},
                        {"body", body_name ? body_name : ""},
                        {"type", type},
                        {"size", Vec(m.geom_size + 3 * g, 3)},
                        {"pos", Vec(pos, 3)},
                        {"quat", Vec(quat, 4)},
                        {"rgba", Vec(rgba_d, 4)},
                        {"frame", frame}};
    if (m.geom_type[g] == mjGEOM_MESH) {
      const int id = m.geom_dataid[g];
      if (id < 0) continue;
      if (mesh_index[static_cast<std::size_t>(id)] < 0) {
        mesh_index[static_cast<std::size_t>(id)] = static_cast<int>(meshes.size());
        const int v0 = m.mesh_vertadr[id], nv = m.mesh_vertnum[id];
        const int f0 = m.mesh_faceadr[id], nf = m.mesh_facenum[id];
        nlohmann::json verts = nlohmann::json::array(), faces = nlohmann::json::array();
        for (int i = 0; i < 3 * nv; ++i) {
          verts.push_back(std::round(static_cast<double>(m.mesh_vert[3 * v0 + i]) * 1e5) / 1e5);
        }
        for (int i = 0; i < 3 * nf; ++i) faces.push_back(m.mesh_face[3 * f0 + i]);
        meshes.push_back({{"vertices", verts}, {"faces", faces}});
      }
      j["mesh"] = mesh_index[static_cast<std::size_t>(id)];
    }
    geoms.push_back(std::move(j));
  }
  // Where each frame other than W is now (the replay and figures.py move "mover:" frames).
  nlohmann::json frames = nlohmann::json::object();
  auto add_frame = [&](const std::string& frame, int body) {
    if (body <= 0) return;
    frames[frame] = {{"pos", Vec(d.xpos + 3 * body, 3)}, {"quat", Vec(d.xquat + 4 * body, 4)}};
  };
  add_frame("vehicle", vehicle);
  for (std::size_t k = 0; k < movers.size(); ++k) add_frame("mover:" + mover_bodies[k], movers[k]);
  return {{"geoms", geoms}, {"meshes", meshes}, {"frames", frames}};
}

ObserverList::ObserverList(std::vector<run::RunObserver*> observers)
    : observers_(std::move(observers)) {}

double ObserverList::NextTime_s() const {
  double t = std::numeric_limits<double>::infinity();
  for (const run::RunObserver* o : observers_) t = std::min(t, o->NextTime_s());
  return t;
}

void ObserverList::Observe(const run::RunView& view) {
  for (run::RunObserver* o : observers_) o->Observe(view);
}

}  // namespace dwa3d::sim::report
