# OMPL 1.5.2 (Debian) exports variables, not a target: wrap them in one IMPORTED INTERFACE target.
if(NOT TARGET dwa3d::ompl)
  find_package(ompl 1.5 REQUIRED CONFIG)
  add_library(dwa3d::ompl INTERFACE IMPORTED GLOBAL)
  target_include_directories(dwa3d::ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(dwa3d::ompl INTERFACE ${OMPL_LIBRARIES})
endif()
