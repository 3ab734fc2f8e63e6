// Planning cases: one DWA-3D planning problem as JSON (the schema: docs/planner.md, "dwa3d-plan"),
// parsed strictly into validated structs, and the planner's decision back as JSON.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dwa3d/global/global_planner.h"
#include "dwa3d/local/dwa3d.h"
#include "dwa3d/map/occupancy_map.h"

namespace dwa3d::io {

// The message names the key path (e.g. "params.alpha") or the file and line, and the reason.
class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The "map" object shared by dwa3d-plan and dwa3d-global.
struct CaseMap {
  double resolution_m = 0.1;
  std::vector<Eigen::Vector3d> occupied_W;
  std::optional<Eigen::AlignedBox3d> free_box_W;
};

struct PlanningCase {
  Dwa3dParams params;
  Pose pose;
  Twist velocity;
  Eigen::Vector3d subgoal_W = Eigen::Vector3d::Zero();
  CaseMap map;
};

struct GlobalCase {
  GlobalPlannerParams planner;
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  CaseMap map;
};

// dwa3d-global's time limit when a case gives max_iterations but no time_limit_s: a wall-clock
// safety net only (as the scenarios' 30 s), so that the iteration budget ends the search.
inline constexpr double kSafetyNetTimeLimit_s = 30.0;

// Limits the free box so that a typo cannot ask for billions of voxels.
inline constexpr double kMaxFreeBoxVoxels = 2.0e7;

// Reads a JSON file; malformed JSON and overflowing numbers name "file:line:col".
nlohmann::json LoadJson(const std::filesystem::path& path);

PlanningCase ParseCase(const nlohmann::json& j);
PlanningCase LoadCase(const std::filesystem::path& path);  // errors prefixed with the file name
GlobalCase ParseGlobalCase(const nlohmann::json& j);
GlobalCase LoadGlobalCase(const std::filesystem::path& path);

// Voxels of occupied points are occupied; voxel centres inside free_box not occupied are free.
OccupancyMap BuildCaseMap(const CaseMap& m);

// docs/parameters.md's tables (each struct's Serialize with its defaults): Dwa3dParams (a
// case's "params", a scenario's `dwa`), NavigatorParams (`planner`), OccupancyMapParams
// (`planner.map`).
std::string ParameterReference();

nlohmann::json GlobalPathToJson(const GlobalPath& path, bool with_timing);

nlohmann::json DecisionToJson(const Decision& d, const ValidationReport& report,
                              const Evaluation* evaluation);

}  // namespace dwa3d::io
