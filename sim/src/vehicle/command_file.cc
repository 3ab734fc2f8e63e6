#include "dwa3d/sim/vehicle/command_file.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

#include "dwa3d/sim/input_file.h"

namespace dwa3d::sim::vehicle {
namespace {

std::string Trim(std::string s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

std::vector<std::string> SplitComma(const std::string& line) {
  std::vector<std::string> fields;
  size_t begin = 0;
  while (true) {
    const size_t comma = line.find(',', begin);
    fields.push_back(Trim(line.substr(begin, comma - begin)));
    if (comma == std::string::npos) return fields;
    begin = comma + 1;
  }
}

}  // namespace

const VelocityCommand& CommandSchedule::At(double t_s) const {
  const auto it = std::upper_bound(start_s.begin(), start_s.end(), t_s);
  const size_t index = it == start_s.begin() ? 0 : static_cast<size_t>(it - start_s.begin()) - 1;
  return commands[std::min(index, commands.size() - 1)];
}

CommandSchedule ParseCommandCsv(std::istream& in, const std::string& file_name) {
  CommandSchedule schedule;
  std::vector<double> times;
  std::vector<VelocityCommand> rows;
  std::string line;
  int line_number = 0;
  bool header_seen = false;
  const auto fail = [&](const std::string& reason) {
    throw InputError(file_name + ":" + std::to_string(line_number) + ": " + reason);
  };
  while (std::getline(in, line)) {
    ++line_number;
    line = Trim(line);
    if (line.empty()) continue;
    if (!header_seen) {
      if (line != "t,vx,vz,wz") fail("expected the header 't,vx,vz,wz', got '" + line + "'");
      header_seen = true;
      continue;
    }
    const std::vector<std::string> fields = SplitComma(line);
    if (fields.size() != 4) {
      fail("expected 4 values (t,vx,vz,wz), got " + std::to_string(fields.size()));
    }
    double v[4];
    static constexpr const char* kNames[4] = {"t", "vx", "vz", "wz"};
    for (size_t k = 0; k < 4; ++k) {
      const std::string& f = fields[k];
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v[k]);
      if (f.empty() || ec != std::errc() || end != f.data() + f.size()) {
        fail(std::string(kNames[k]) + " is not a number: '" + f + "'");
      }
      if (!std::isfinite(v[k])) fail(std::string(kNames[k]) + " is not finite: '" + f + "'");
    }
    if (times.empty() && v[0] != 0.0) fail("the first row must start at t=0");
    if (!times.empty() && v[0] <= times.back()) fail("t must strictly increase");
    if (v[0] > kMaxCommandDuration_s) fail("t beyond the 3600 s limit");
    // The command limits (docs/hardening.md, "Limits"): far above what the airframe can fly.
    if (std::abs(v[1]) > 50.0 || std::abs(v[2]) > 50.0) fail("vx and vz must be within +-50 m/s");
    if (std::abs(v[3]) > 20.0) fail("wz must be within +-20 rad/s");
    times.push_back(v[0]);
    rows.push_back(VelocityCommand{v[1], v[2], v[3]});
  }
  if (in.bad()) throw InputError(file_name + ": read error");
  if (!header_seen) {
    line_number = std::max(line_number, 1);
    fail("empty file: expected the header 't,vx,vz,wz'");
  }
  if (times.size() < 2) fail("need at least two rows: the last row's t ends the run");
  schedule.end_s = times.back();
  times.pop_back();
  rows.pop_back();
  schedule.start_s = std::move(times);
  schedule.commands = std::move(rows);
  return schedule;
}

CommandSchedule LoadCommandCsv(const std::filesystem::path& path) {
  std::string text;
  try {
    text = ReadInputFile(path);
  } catch (const InputFileError& e) {
    throw InputError(path.string() + ":0: " + e.what());
  }
  std::istringstream in(text);
  return ParseCommandCsv(in, path.string());
}

}  // namespace dwa3d::sim::vehicle
