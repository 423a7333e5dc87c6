file(GLOB RAYTRACE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sightline_raytrace STATIC ${RAYTRACE_SOURCES})
add_library(sightline::raytrace ALIAS sightline_raytrace)
find_package(embree 3.13 CONFIG REQUIRED)
target_link_libraries(sightline_raytrace PUBLIC sightline::core TBB::tbb embree PRIVATE sightline_warnings)
# The hit records of spheres, planes, boxes and quadrics, scalar and in blocks, from the same
# operations each rounded on its own: bit for bit the same in both (SceneGeometryLanes.cpp).
# -fno-trapping-math changes no result (no FP traps are enabled anywhere); it lets GCC evaluate
# the selects' compares unconditionally, which the placed shapes' loop needs to be vectorised.
# The secondary rays' directions and origins likewise (SecondaryLanes.cpp).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/SceneGeometryLanes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/SecondaryLanes.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-fno-trapping-math")
