// Sweep files, as `dwa3d-sim sweep FILE` reads them: ParseSweepFile (LoadSweepFile reads the
// file and calls it), then BuildManifest (which loads each scenario and applies each point's
// sets). Scenario paths resolve in a scratch folder
// holding tiny.yaml (tests/data/batch/tiny.yaml) at "tiny.yaml" and "../tiny.yaml". Bad input:
// SweepError. Sweeps of more than kMaxRuns runs are only parsed: absurd sizes are the resource
// limits' business (docs/hardening.md), not the parser's.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "dwa3d/sim/batch/manifest.h"
#include "fuzz_support.h"

namespace {

constexpr const char* kHarness = "fuzz_sweep_file";
constexpr double kMaxRuns = 16;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = dwa3d::fuzz;
  namespace batch = dwa3d::sim::batch;
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = fuzz::ScratchDir(kHarness);
    const std::filesystem::path tiny = fuzz::SourceDir() / "tests/data/batch/tiny.yaml";
    fuzz::CopyFile(tiny, d / "tiny.yaml");
    fuzz::CopyFile(tiny, d / "sweeps/tiny.yaml");
    return d / "sweeps";
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);

  std::optional<batch::SweepFile> sweep;
  if (!fuzz::ExpectOnly<batch::SweepError>(
          kHarness, [&] { sweep = batch::ParseSweepFile(text, "sweep.yaml", dir); })) {
    return 0;
  }
  double runs =
      static_cast<double>(sweep->scenarios.size()) * static_cast<double>(sweep->seeds.size());
  for (const batch::SweepAxis& axis : sweep->grid) runs *= static_cast<double>(axis.size());
  if (runs > kMaxRuns) return 0;
  fuzz::ExpectOnly<batch::SweepError>(kHarness, [&] {
    const batch::Manifest m = batch::BuildManifest(*sweep, "fuzz");
    if (static_cast<double>(m.runs.size()) != runs) {
      fuzz::Finding(kHarness, "the manifest has " + std::to_string(m.runs.size()) +
                                  " runs, the sweep " + std::to_string(runs));
    }
  });
  return 0;
}
