// `dwa3d-sim fly --commands FILE.csv`: vehicle::ParseCommandCsv (LoadCommandCsv opens the file
// and calls it). Bad input: InputError. Also checked: an accepted schedule keeps the documented
// invariants (command_file.h).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "dwa3d/sim/vehicle/command_file.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = dwa3d::fuzz;
  namespace vehicle = dwa3d::sim::vehicle;
  constexpr const char* kHarness = "fuzz_command_csv";
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  fuzz::ExpectOnly<vehicle::InputError>(kHarness, [&] {
    const vehicle::CommandSchedule s = vehicle::ParseCommandCsv(in, "commands.csv");
    bool ok = !s.start_s.empty() && s.start_s.size() == s.commands.size() && s.start_s[0] == 0.0 &&
              s.end_s > s.start_s.back() && s.end_s <= vehicle::kMaxCommandDuration_s;
    for (std::size_t i = 1; ok && i < s.start_s.size(); ++i) ok = s.start_s[i] > s.start_s[i - 1];
    for (const vehicle::VelocityCommand& c : s.commands) {
      ok = ok && c.AllFinite();
    }
    if (!ok) fuzz::Finding(kHarness, "an accepted schedule breaks command_file.h's invariants");
    s.At(s.end_s);
  });
  return 0;
}
