// Piecewise-constant velocity commands for `dwa3d-sim fly`, read from CSV.
//
// Format: header `t,vx,vz,wz` (s, m/s, m/s, rad/s), then one row per segment; each row holds from
// its t until the next row's t, and the last row's t ends the run (its values are not flown).
// The first t is 0, times strictly increase, every value is finite, and the run is at most
// kMaxCommandDuration_s long. Blank lines are ignored; CRLF line ends are accepted.
#pragma once

#include <filesystem>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dwa3d/sim/vehicle/flight_controller.h"

namespace dwa3d::sim::vehicle {

// Bad input; what() reads "file:line: reason".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr double kMaxCommandDuration_s = 3600.0;

struct CommandSchedule {
  std::vector<double> start_s;            // strictly increasing, start_s[0] == 0
  std::vector<VelocityCommand> commands;  // commands[i] holds on [start_s[i], start_s[i + 1])
  double end_s = 0.0;
  // The command in force at t_s (the last one at and after end_s).
  const VelocityCommand& At(double t_s) const;
};

// Throws InputError naming `file_name` and the line.
CommandSchedule ParseCommandCsv(std::istream& in, const std::string& file_name);
CommandSchedule LoadCommandCsv(const std::filesystem::path& path);

}  // namespace dwa3d::sim::vehicle
