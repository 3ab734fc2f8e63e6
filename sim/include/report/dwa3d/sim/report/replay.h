// What the browser replay of a run needs, recorded while it flies (`dwa3d-sim run --record
// replay`), and the run's world geometry as plain JSON (WorldJson: every run writes it as
// world.json, for the browser and tools/figures.py, so neither parses MJCF).
//
//   <run>/replay.bin   per navigator cycle: DWA-3D's evaluation record (every candidate's command,
//                      admissible or not, Head_psi, Head_z, Dist, Vel, G, the chosen one), the
//                      chosen command's beam, the moving obstacles' positions; the LiDAR frame
//                      every lidar_every_cycles (at most lidar_max_points, every k-th point);
//                      the planner's occupied voxels every map_every_cycles as changes since the
//                      last sample, with the whole set every map_keyframe_s (a keyframe).
//   <run>/world.json   WorldJson below (written by every run, not by the recorder).
//
// replay.bin (little-endian): "DWA3DRP1", a u32 n, n bytes of a JSON header (spaces pad it so
// the blob starts 8-aligned), then the blob. The header names each array: {"arrays": {name:
// {"type": "f32"|"u32"|"i16"|"u16"|"u8", "offset": bytes into the blob (8-aligned), "count"}},
// ...}. docs/report.md lists the arrays. Positions: f32 metres in W; LiDAR points and beam ray
// ends: i16 centimetres from their origin (the sensor, the beam's origin); candidates' commands:
// i16 mm/s and mrad/s; their terms and G: u16, value * 65535 (all lie in [0, 1]); the beam's
// hits: one bit per ray; voxels: three u16 OctoMap keys (centre = (key - key_origin + 0.5) *
// resolution).
//
// The recorder only reads the run (RunObserver); the navigator must keep its evaluation record
// (SimulationConfig::record_evaluations) for the candidates to be there. Not thread-safe.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dwa3d/map/occupancy_map.h"
#include "dwa3d/sim/run/simulation.h"

namespace dwa3d::sim::report {

struct ReplayConfig {
  // Defaults sized so that the 150 s tunnel run stays under 20 MB (docs/report.md).
  int lidar_every_cycles = 4;    // one LiDAR frame kept every this many navigator cycles
  int lidar_max_points = 1536;   // of each kept frame (every k-th point)
  int map_every_cycles = 10;     // the occupied voxels are sampled every this many cycles
  double map_keyframe_s = 30.0;  // a sample holding the whole set, at least this often
  void Validate() const;         // throws std::invalid_argument naming the field
};

class ReplayRecorder : public run::RunObserver {
 public:
  // `navigator_period_s`: the run's T (it looks once per cycle). `mover_bodies`: mocap bodies
  // whose positions are kept. Writes nothing until Write().
  ReplayRecorder(const ReplayConfig& config, double navigator_period_s,
                 std::vector<std::string> mover_bodies);
  ~ReplayRecorder() override;

  double NextTime_s() const override;
  void Observe(const run::RunView& view) noexcept override;

  // After the run: writes replay.bin into `run_dir`,
  // atomically. Returns {"cycles", "bytes", ...} for summary.json's "replay" entry.
  nlohmann::json Write(const std::filesystem::path& run_dir) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Every visible geom (alpha > 0, group < 3) of `model` posed as in `data`: {"geoms": [{"name",
// "body", "type": "plane"|"sphere"|"capsule"|"ellipsoid"|"cylinder"|"box"|"mesh", "size" (MuJoCo's
// half sizes), "pos", "quat" (w, x, y, z), "rgba", "mesh" (index), "frame"}], "meshes":
// [{"vertices": [x, y, z, ...], "faces": [i, j, k, ...]}]}. "frame" is "world" (pose in W),
// "vehicle" (pose in the vehicle body's frame: the replay moves it along the trajectory) or
// "mover:<body>" (in that mocap body's frame); "frames": {"vehicle": {"pos", "quat"},
// "mover:<body>": {...}} gives where those frames are in W in `data`.
nlohmann::json WorldJson(const mjModel& model, const mjData& data,
                         const std::string& vehicle_body = "hexarotor",
                         const std::vector<std::string>& mover_bodies = {});

// Every occupied voxel of `map` at full depth (pruned leaves expanded into their voxels), each
// key packed as k0 << 32 | k1 << 16 | k2, sorted: what replay.bin's map samples hold.
std::vector<std::uint64_t> OccupiedVoxelKeys(const OccupancyMap& map);

// Calls each observer in turn (none owned); NextTime_s is the earliest of theirs.
class ObserverList : public run::RunObserver {
 public:
  explicit ObserverList(std::vector<run::RunObserver*> observers);
  double NextTime_s() const override;
  void Observe(const run::RunView& view) override;

 private:
  std::vector<run::RunObserver*> observers_;
};

}  // namespace dwa3d::sim::report
