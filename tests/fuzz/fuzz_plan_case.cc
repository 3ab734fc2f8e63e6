// `dwa3d-plan CASE.json` cases: dwa3d::io::LoadCase (JSON, planner/tools/case_io.h), parsing only
// (no map, no planning). Bad input: CaseError.
#include <cstddef>
#include <cstdint>

#include "case_io.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = dwa3d::fuzz;
  static const std::filesystem::path file = fuzz::ScratchDir("fuzz_plan_case") / "case.json";
  fuzz::WriteBytes(file, data, size);
  fuzz::ExpectOnly<dwa3d::io::CaseError>("fuzz_plan_case", [&] { dwa3d::io::LoadCase(file); });
  return 0;
}
