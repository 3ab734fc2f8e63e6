// The LiDAR configuration JSON (`dwa3d-sim lidar --config FILE`): sensors::LoadOs0ConfigJson.
// "beam_metadata" may name os0-32.json, a copy of tests/data/sensors/os0-32_metadata.json
// beside it. Bad input: SensorConfigError.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "dwa3d/sim/sensors/lidar_json.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = dwa3d::fuzz;
  namespace sensors = dwa3d::sim::sensors;
  constexpr const char* kHarness = "fuzz_lidar_config";
  static const std::filesystem::path file = [] {
    const std::filesystem::path dir = fuzz::ScratchDir(kHarness);
    fuzz::CopyFile(fuzz::SourceDir() / "tests/fuzz/files/os0-32.json", dir / "os0-32.json");
    return dir / "lidar.json";
  }();
  fuzz::WriteBytes(file, data, size);
  std::optional<sensors::Os0Config> c;
  fuzz::ExpectOnly<sensors::SensorConfigError>(kHarness,
                                               [&] { c = sensors::LoadOs0ConfigJson(file); });
  if (c) fuzz::ExpectValid(kHarness, *c);
  return 0;
}
