find_package(GTest CONFIG REQUIRED)
include(GoogleTest)
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sightline_tests ${TEST_SOURCES})
target_link_libraries(sightline_tests PRIVATE sightline::core sightline::raytrace sightline::raster sightline::bench
                      sightline::hsr OpenEXR::OpenEXR PkgConfig::STB nlohmann_json::nlohmann_json
                      Boost::headers GTest::gtest_main sightline_warnings)
# Boost 1.74's Geometry includes Boost's own deprecated headers, whose #pragma message is noise.
target_compile_definitions(sightline_tests PRIVATE BOOST_ALLOW_DEPRECATED_HEADERS)
# The executable's and the source tree's paths only in TestPaths.cpp (tests/TestPaths.h says
# why); every test source sees the header's SIGHTLINE_EXE and SIGHTLINE_SOURCE_DIR.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/TestPaths.cpp PROPERTIES COMPILE_DEFINITIONS
  "SIGHTLINE_TEST_EXE=\"$<TARGET_FILE:sightline>\";SIGHTLINE_TEST_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
target_compile_options(sightline_tests PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/TestPaths.h)
add_dependencies(sightline_tests sightline)
if(SIGHTLINE_SANITIZE)
  # Mesa (the llvmpipe peer) keeps allocations for the life of the process: not our leaks.
  gtest_discover_tests(sightline_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
else()
  gtest_discover_tests(sightline_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endif()
# docs/hsr-characterization.md's generator (bench/char_page.py): its arithmetic on synthetic
# timings, in Debian's python (the page's generator runs there too).
add_test(NAME char_page_arithmetic COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_char_page.py)
# bench/llvmpipe_series.py's summary (docs/performance.md's run-distribution figures).
add_test(NAME llvmpipe_series_summary COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_llvmpipe_series.py)
