# OMPL 1.5.2 (Debian) exports variables, not a target: wrap them in one IMPORTED INTERFACE target.
# Needs find_package(ompl) first; used by planner/CMakeLists.txt and by the installed
# dwa3dConfig.cmake alike.
if(NOT TARGET dwa3d::ompl)
  add_library(dwa3d::ompl INTERFACE IMPORTED GLOBAL)
  target_include_directories(dwa3d::ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(dwa3d::ompl INTERFACE ${OMPL_LIBRARIES})
endif()
