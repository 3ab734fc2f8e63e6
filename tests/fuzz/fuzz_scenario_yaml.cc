// Scenario files and `--set` overrides, as `dwa3d-sim run SCENARIO --set K=V...` reads them:
// ParseScenario (LoadScenario reads the file and calls it), then ApplyOverride per line. Input: the
// YAML document, optionally followed by a line "#--set" and one override per line. Parsing only (no
// world, no MuJoCo). Bad input: ScenarioError. Also checked: the effective YAML of an accepted
// scenario reads back equal.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dwa3d/sim/world/scenario.h"
#include "fuzz_support.h"

namespace {

using dwa3d::sim::world::Scenario;
using dwa3d::sim::world::ScenarioError;
constexpr const char* kHarness = "fuzz_scenario_yaml";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = dwa3d::fuzz;
  namespace world = dwa3d::sim::world;
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = fuzz::ScratchDir(kHarness);
    // Files that a scenario may name (the dictionary has their names).
    for (const char* f : {"cube.stl", "extra.xml", "os0-32.json"}) {
      fuzz::CopyFile(fuzz::SourceDir() / "tests/fuzz/files" / f, d / f);
    }
    return d;
  }();

  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string separator = "\n#--set\n";
  const std::size_t at = input.find(separator);
  std::vector<std::string> sets;
  if (at != std::string::npos) {
    std::size_t begin = at + separator.size();
    while (begin <= input.size()) {
      std::size_t end = input.find('\n', begin);
      if (end == std::string::npos) end = input.size();
      if (end > begin) sets.push_back(input.substr(begin, end - begin));
      begin = end + 1;
    }
  }
  const std::string yaml = input.substr(0, at);

  std::optional<Scenario> s;
  fuzz::ExpectOnly<ScenarioError>(kHarness, [&] {
    s = world::ParseScenario(yaml, "scenario.yaml", dir);
    for (const std::string& kv : sets) world::ApplyOverride(&*s, kv);
  });
  if (!s) return 0;
  // scenario.h: ParseScenario of the effective YAML gives an equal Scenario.
  const std::string effective = world::EffectiveScenarioYaml(*s);
  try {
    const Scenario again = world::ParseScenario(effective, "effective.yaml", dir);
    if (!(again == *s))
      fuzz::Finding(kHarness, "effective YAML reads back different:\n" + effective);
  } catch (const std::exception& e) {
    fuzz::Finding(kHarness, std::string("effective YAML refused: ") + e.what() + "\n" + effective);
  }
  return 0;
}
