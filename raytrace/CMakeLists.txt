file(GLOB RAYTRACE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sightline_raytrace STATIC ${RAYTRACE_SOURCES})
add_library(sightline::raytrace ALIAS sightline_raytrace)
target_link_libraries(sightline_raytrace PUBLIC sightline::core TBB::tbb PRIVATE sightline_warnings)
