// Ouster beam metadata JSON (`dwa3d-sim lidar --beams FILE`, a scenario's
// sensors.lidar.beam_metadata): sensors::LoadOusterBeamIntrinsics. Bad input: SensorConfigError.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "dwa3d/sim/sensors/lidar.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = dwa3d::fuzz;
  namespace sensors = dwa3d::sim::sensors;
  constexpr const char* kHarness = "fuzz_beam_metadata";
  static const std::filesystem::path file = fuzz::ScratchDir(kHarness) / "metadata.json";
  fuzz::WriteBytes(file, data, size);
  std::optional<sensors::BeamIntrinsics> b;
  fuzz::ExpectOnly<sensors::SensorConfigError>(
      kHarness, [&] { b = sensors::LoadOusterBeamIntrinsics(file); });
  if (b) fuzz::ExpectValid(kHarness, *b);
  return 0;
}
