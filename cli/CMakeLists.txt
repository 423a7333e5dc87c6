file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The default scene is built into the binary, so `sightline render` works from any directory.
set(DEFAULT_SCENE ${PROJECT_SOURCE_DIR}/scenes/whitted.json)
set(DEFAULT_SCENE_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/DefaultScene.h)
add_custom_command(
  OUTPUT ${DEFAULT_SCENE_HEADER}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${DEFAULT_SCENE} -DOUTPUT=${DEFAULT_SCENE_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/EmbedScene.cmake
  DEPENDS ${DEFAULT_SCENE} ${CMAKE_CURRENT_SOURCE_DIR}/EmbedScene.cmake
  COMMENT "Embedding scenes/whitted.json")
add_executable(sightline ${CLI_SOURCES} ${DEFAULT_SCENE_HEADER})
target_include_directories(sightline PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sightline PRIVATE sightline::core sightline::raytrace sightline::raster
                      sightline::hsr sightline::bench CLI11::CLI11 nlohmann_json::nlohmann_json
                      TBB::tbb PkgConfig::STB PkgConfig::MUPARSER sightline_warnings)
target_compile_definitions(sightline PRIVATE SIGHTLINE_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
