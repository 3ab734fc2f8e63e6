# Shared compile settings for every dwa3d target (used by the planner's standalone build too).
option(DWA3D_WERROR "Treat warnings as errors (CI turns this on)" OFF)

function(dwa3d_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(DWA3D_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # OctoMap and the DWA-3D ray casts are ~12x slower unoptimised.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Sanitizers: a list such as "address,undefined" (empty = off), applied to every target below,
# libraries, programs and tests alike (tools/sanitize.sh builds build-asan/ with it). Findings abort
# (-fno-sanitize-recover=all) so a test fails on the first one. GCC's "undefined" leaves out
# float-cast-overflow (a double too large for an int), so it is named.
set(DWA3D_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined (empty = off)")
if(DWA3D_SANITIZE)
  set(_dwa3d_sanitize ${DWA3D_SANITIZE})
  if(DWA3D_SANITIZE MATCHES "(^|,)undefined(,|$)")
    string(APPEND _dwa3d_sanitize ",float-cast-overflow")
  endif()
  add_compile_options(-fsanitize=${_dwa3d_sanitize} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_dwa3d_sanitize})
endif()
