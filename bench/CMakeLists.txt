# The frame-time harness: statistics and the bench runner used by `sightline bench`.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sightline_bench STATIC ${BENCH_SOURCES})
add_library(sightline::bench ALIAS sightline_bench)
target_link_libraries(sightline_bench PUBLIC sightline::core PRIVATE sightline_warnings)
