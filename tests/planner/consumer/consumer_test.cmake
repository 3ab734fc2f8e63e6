# ctest's planner.consumer (label integration): installs the planner from a build into a fresh
# prefix, then configures, builds and runs the consumer project in this folder against that
# prefix alone, as a project outside the tree would. Run as
#   cmake -DBUILD_DIR=<build> -DPLANNER_BUILD_DIR=<build>/planner -DWORK_DIR=<scratch>
#         -DCXX=<compiler> [-DLAUNCHER=ccache] [-DBUILD_TYPE=Release] [-DGENERATOR=...] -P this
# BUILD_DIR's dwa3d_planner target is brought up to date first (a no-op after a full build).
foreach(var BUILD_DIR PLANNER_BUILD_DIR WORK_DIR CXX)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "consumer_test.cmake: -D${var}=... is required")
  endif()
endforeach()
set(source_dir ${CMAKE_CURRENT_LIST_DIR})
get_filename_component(project_dir ${source_dir}/../../.. ABSOLUTE)
set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/build)

function(step what)
  string(TIMESTAMP t0 "%s")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  string(TIMESTAMP t1 "%s")
  math(EXPR dt "${t1} - ${t0}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer_test: ${what} failed (${rc})")
  endif()
  message(STATUS "consumer_test: ${what}: ${dt} s")
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
step("build dwa3d_planner" ${CMAKE_COMMAND} --build ${BUILD_DIR} --target dwa3d_planner)
step("install into ${prefix}" ${CMAKE_COMMAND} --install ${PLANNER_BUILD_DIR} --prefix ${prefix})
foreach(f include/dwa3d/navigator.h include/dwa3d/map/occupancy_map.h)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "consumer_test: ${f} not installed")
  endif()
endforeach()

set(args -S ${source_dir} -B ${consumer_build} -DCMAKE_PREFIX_PATH=${prefix}
  -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
  -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON)
if(LAUNCHER)
  list(APPEND args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
if(BUILD_TYPE)
  list(APPEND args -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
endif()
if(GENERATOR)
  list(APPEND args -G ${GENERATOR})
endif()
step("configure the consumer" ${CMAKE_COMMAND} ${args})

# The package came from the prefix, and nothing of the source tree reached the compiler.
file(STRINGS ${consumer_build}/CMakeCache.txt dwa3d_dir REGEX "^dwa3d_DIR:")
if(NOT dwa3d_dir MATCHES "=${prefix}/")
  message(FATAL_ERROR "consumer_test: dwa3d found outside the prefix: ${dwa3d_dir}")
endif()
file(READ ${consumer_build}/compile_commands.json commands)
string(FIND "${commands}" "${project_dir}/planner/include" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "consumer_test: the consumer compiles with the planner's source tree")
endif()

step("build the consumer" ${CMAKE_COMMAND} --build ${consumer_build})
step("run the consumer" ${consumer_build}/dwa3d_consumer)
