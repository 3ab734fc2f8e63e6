// Dwa3dPlanner: the DWA-3D reactive planner of the paper (section "DWA-3D (Reactive Planner)").
//
// Each control period it picks the command v = (v_x, v_z, w_z) that maximises
// G = alpha (k_psi Head_psi + k_z Head_z) + beta Dist + gamma Vel over V_s, V_d and V_a, from the
// pose estimate, the current velocity, the tracked subgoal and the occupancy map.
//
// Frames: W (world, z up); yaw about W's z. Units: metres, seconds, radians.
// Thread safety: Plan() is const and touches no shared state; one planner may serve several
// threads as long as the map is not being modified meanwhile. Non-copyable (it owns its params).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "dwa3d/local/dwa3d_params.h"
#include "dwa3d/local/terms.h"
#include "dwa3d/map/occupancy_map.h"
#include "dwa3d/types.h"

namespace dwa3d {

// The objective's terms for one candidate, each normalised to [0, 1].
struct Terms {
  double head_psi = 0.0;
  double head_z = 0.0;
  double dist = 0.0;
  double vel = 0.0;
};

// One evaluated candidate (for the optional evaluation record).
struct CandidateEvaluation {
  Twist v;
  bool admissible = false;  // in V_a and, with swept_check, its sweep clear (CastSweep)
  Terms terms;
  double dist_min_m = 0.0;
  double g = 0.0;
};

// Filled by Plan() when asked for: every candidate in V_s and V_d, in CandidateVelocities order.
struct Evaluation {
  std::vector<CandidateEvaluation> candidates;
};

struct Decision {
  Twist command;  // always finite
  // No admissible candidate (or a non-finite input): the command is a stop, (0, 0, 0), and the
  // vehicle's own controller sets how hard it brakes (docs/decisions.md, "Emergency brake").
  bool emergency_brake = false;
  double score = 0.0;          // G of the chosen command (0 on emergency brake)
  Terms terms;                 // of the chosen command
  double dist_min_m = 0.0;     // of the chosen command's beam
  Pose predicted;              // the chosen command's predicted pose (its beam's origin)
  std::size_t candidates = 0;  // |V_s and V_d|
  std::size_t admissible = 0;  // |V_r|
  std::size_t rays_cast = 0;   // over all candidates
  // Dwa3dParams::predict_motion: the chosen command's least clearance from the moving obstacles
  // (+inf with none), and whether no command kept clear of them, so that the one keeping
  // farthest from them was chosen (then score and terms are 0).
  double moving_clearance_m = std::numeric_limits<double>::infinity();
  bool evading = false;
};

// A limit on every ray's length (beam and sweep): a ray from origin o of length L is cast for
// min(L, |goal_W - o| + margin_m). The navigator's final approach (NavigatorParams::goal_horizon).
struct RayHorizon {
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  double margin_m = 0.0;
};

class Dwa3dPlanner {
 public:
  // Throws std::invalid_argument listing the errors when Validate(params) fails.
  explicit Dwa3dPlanner(const Dwa3dParams& params);
  Dwa3dPlanner(const Dwa3dPlanner&) = delete;
  Dwa3dPlanner& operator=(const Dwa3dPlanner&) = delete;

  // One planning cycle. `current` is the measured (v_x, v_z, w_z); `subgoal_W` the tracked
  // waypoint. `evaluation`, when not null, receives every candidate (costs nothing otherwise).
  // `horizon`, when not null, limits every ray (see RayHorizon). Rays are cast as
  // params().cast_backend says; both backends give the same Decision and Evaluation, except
  // that with kDense the beam's rays may stop early at the running minimum (rays_cast still
  // counts every ray of every beam and sweep). Non-finite inputs yield an emergency brake.
  // `movers`, when not null, are the moving obstacles at the pose's time (predict_motion).
  Decision Plan(const Pose& pose, const Twist& current, const Eigen::Vector3d& subgoal_W,
                const OccupancyMap& map, Evaluation* evaluation = nullptr,
                const RayHorizon* horizon = nullptr,
                const std::vector<MovingObstacle>* movers = nullptr) const;

  // BeamRays of (predicted, v) on the map, with params().cast_backend and the horizon: every
  // ray cast in full (for display).
  std::vector<BeamRay> BeamRays(const Pose& predicted, const Twist& v, const OccupancyMap& map,
                                const RayHorizon* horizon = nullptr) const;

  // The same with any obstacle query (tests use analytic geometry); see RayCastFn. `nearest`
  // answers V_a's closest obstacle (Dwa3dParams::d_col_nearest); empty, d_col is the beam's
  // closest hit. The map overload asks the map's occupied voxels.
  Decision Plan(const Pose& pose, const Twist& current, const Eigen::Vector3d& subgoal_W,
                const RayCastFn& cast, Evaluation* evaluation = nullptr,
                const std::vector<MovingObstacle>* movers = nullptr,
                const NearestFn& nearest = {}) const;

  const Dwa3dParams& params() const { return params_; }

 private:
  Decision PlanDense(const Pose& pose, const Twist& current, const Eigen::Vector3d& subgoal_W,
                     const OccupancyMap& map, Evaluation* evaluation, const RayHorizon* horizon,
                     const std::vector<MovingObstacle>* movers) const;

  Dwa3dParams params_;
};

// The world box the kDense backend mirrors for one Plan() (BlockedGrid::Refresh): it holds every
// ray of every candidate's beam and sweep. Only speed depends on it (reads outside it fall back
// to the map). Exposed for benchmarks and tests.
void DenseCastBox(const Pose& pose, const Twist& current, const Dwa3dParams& p, double resolution_m,
                  Eigen::Vector3d* lo_W, Eigen::Vector3d* hi_W);

// Ties within this tolerance on G are broken by smallest |w_z|, then smallest |v_z|, then largest
// v_x, then positive w_z (turn left), then positive v_z (climb).
inline constexpr double kScoreTieTolerance = 1e-9;

// True when candidate a should win over b at (near) equal G.
bool PreferOnTie(const Twist& a, const Twist& b);

}  // namespace dwa3d
