# install() rules and the exported CMake package of libdwa3d_planner (component "planner"):
#   <prefix>/lib/libdwa3d_planner.a, <prefix>/include/dwa3d/**.h,
#   <prefix>/lib/cmake/dwa3d/{dwa3dConfig,dwa3dConfigVersion,dwa3dTargets*,OmplTarget}.cmake
# A consumer: find_package(dwa3d 0.1 REQUIRED) + target_link_libraries(app PRIVATE dwa3d::planner).
# Installs the same from the standalone build (cmake --install build-planner) and from the whole
# project's build (cmake --install build --component planner, or cmake --install build/planner).
# The JSON tools (dwa3d_planner_io, dwa3d-plan, dwa3d-global) are not part of the package.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_dwa3d_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/dwa3d)

install(TARGETS dwa3d_planner EXPORT dwa3dTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT planner
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT planner
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT planner
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  COMPONENT planner FILES_MATCHING PATTERN "*.h")
install(EXPORT dwa3dTargets NAMESPACE dwa3d:: DESTINATION ${_dwa3d_cmake_dir} COMPONENT planner)

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/dwa3dConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dwa3dConfig.cmake INSTALL_DESTINATION ${_dwa3d_cmake_dir})
# 0.x: a minor release may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dwa3dConfigVersion.cmake
  VERSION ${DWA3D_PLANNER_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dwa3dConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/dwa3dConfigVersion.cmake ${CMAKE_CURRENT_LIST_DIR}/OmplTarget.cmake
  DESTINATION ${_dwa3d_cmake_dir} COMPONENT planner)
