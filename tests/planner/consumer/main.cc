// Uses the installed planner through its public headers only: a map with a wall, one DWA-3D
// planning cycle on it, one ray cast, and the naive global planner (which links OMPL's seed).
// Prints a summary and exits 0 when every check holds.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <memory>

#include "dwa3d/global/global_planner.h"
#include "dwa3d/local/dwa3d.h"
#include "dwa3d/map/occupancy_map.h"
#include "dwa3d/types.h"

namespace {

bool Check(bool ok, const char* what) {
  if (!ok) std::fprintf(stderr, "dwa3d_consumer: FAILED: %s\n", what);
  return ok;
}

}  // namespace

int main() {
  dwa3d::OccupancyMap map;  // default parameters
  const double res = map.resolution();
  // Free space around the start, a wall across x = 2 m (voxel centres, counted in voxels).
  const auto at = [res](int i) { return (i + 0.5) * res; };
  const int n = static_cast<int>(std::lround(1.0 / res));  // voxels per metre
  for (int i = -n; i < 2 * n; ++i) {
    for (int j = -2 * n; j < 2 * n; ++j) {
      for (int k = 0; k < 3 * n; ++k) {
        map.SetFree(Eigen::Vector3d(at(i), at(j), at(k)));
        if (i == 2 * n - 1) map.SetOccupied(Eigen::Vector3d(at(2 * n), at(j), at(k)));
      }
    }
  }

  const dwa3d::Dwa3dPlanner planner(dwa3d::Dwa3dParams::Lateral());
  dwa3d::Pose pose;
  pose.p_W = Eigen::Vector3d(0.0, 0.0, 1.0);
  dwa3d::Evaluation evaluation;
  const dwa3d::Decision d =
      planner.Plan(pose, dwa3d::Twist{}, Eigen::Vector3d(4.0, 0.0, 1.0), map, &evaluation);

  const dwa3d::RayHit hit = map.CastRay(pose.p_W, Eigen::Vector3d::UnitX(), 5.0, true);

  dwa3d::GlobalPlannerParams gp;
  gp.variant = dwa3d::GlobalVariant::kNaive;
  gp.bounds_W = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -3, 0), Eigen::Vector3d(5, 3, 3));
  const std::unique_ptr<dwa3d::GlobalPlanner> global = dwa3d::MakeGlobalPlanner(gp);
  const dwa3d::GlobalPath path = global->Plan(map, pose.p_W, Eigen::Vector3d(4.0, 0.0, 1.0));

  bool ok = true;
  ok &= Check(d.candidates > 0 && d.candidates == evaluation.candidates.size(), "candidates");
  ok &= Check(d.admissible > 0 && !d.emergency_brake, "an admissible command");
  ok &= Check(std::isfinite(d.command.vx_mps) && std::isfinite(d.command.vz_mps) &&
                  std::isfinite(d.command.wz_radps),
              "a finite command");
  ok &=
      Check(hit.kind == dwa3d::RayHit::Kind::kOccupied && std::abs(hit.distance_m - 2.0) < 2 * res,
            "the ray meets the wall at 2 m");
  ok &= Check(path.ok() && path.waypoints_W.size() == 2, "the naive global path");
  std::printf(
      "dwa3d_consumer: %zu candidates, %zu admissible, command (%.3f, %.3f, %.3f), "
      "wall at %.3f m, %zu occupied voxels: %s\n",
      d.candidates, d.admissible, d.command.vx_mps, d.command.vz_mps, d.command.wz_radps,
      hit.distance_m, map.OccupiedVoxelCount(), ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
