// `dwa3d-global CASE.json` cases: dwa3d::io::LoadGlobalCase (JSON, planner/tools/case_io.h),
// parsing only (no map, no planning). Bad input: CaseError.
#include <cstddef>
#include <cstdint>

#include "case_io.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = dwa3d::fuzz;
  static const std::filesystem::path file = fuzz::ScratchDir("fuzz_global_case") / "case.json";
  fuzz::WriteBytes(file, data, size);
  fuzz::ExpectOnly<dwa3d::io::CaseError>("fuzz_global_case",
                                         [&] { dwa3d::io::LoadGlobalCase(file); });
  return 0;
}
