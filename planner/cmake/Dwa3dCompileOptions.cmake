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
