// Planning cases: one DWA-3D planning problem as JSON (the schema is in README.md, "dwa3d-plan"),
// parsed strictly into validated structs, and the planner's decision back as JSON.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dwa3d/local/dwa3d.h"
#include "dwa3d/map/occupancy_map.h"

namespace dwa3d::io {

// The message names the key path (e.g. "params.alpha") or the file and line, and the reason.
class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PlanningCase {
  Dwa3dParams params;
  Pose pose;
  Twist velocity;
  Eigen::Vector3d subgoal_W = Eigen::Vector3d::Zero();
  double resolution_m = 0.1;
  std::vector<Eigen::Vector3d> occupied_W;
  std::optional<Eigen::AlignedBox3d> free_box_W;
};

// Limits the free box so that a typo cannot ask for billions of voxels.
inline constexpr double kMaxFreeBoxVoxels = 2.0e7;

PlanningCase ParseCase(const nlohmann::json& j);
PlanningCase LoadCase(const std::filesystem::path& path);  // adds "file:line:col" to parse errors

// Voxels of occupied points are occupied; voxel centres inside free_box not occupied are free.
OccupancyMap BuildCaseMap(const PlanningCase& c);

nlohmann::json DecisionToJson(const Decision& d, const ValidationReport& report,
                              const Evaluation* evaluation);

}  // namespace dwa3d::io
