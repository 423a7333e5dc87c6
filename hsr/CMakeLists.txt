file(GLOB HSR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(HSR_SOURCES)
  add_library(sightline_hsr STATIC ${HSR_SOURCES})
  target_link_libraries(sightline_hsr PUBLIC sightline::core sightline::raster PRIVATE sightline_warnings)
else()
  # No algorithms have landed here yet: an interface target keeps the layout and the links.
  add_library(sightline_hsr INTERFACE)
  target_link_libraries(sightline_hsr INTERFACE sightline::core)
endif()
add_library(sightline::hsr ALIAS sightline_hsr)
if(SIGHTLINE_HSR_AVX2)
  # The fast Z-buffer draws with its AVX2 kernel even where AVX-512 is available (to test it):
  # public, so every file that sees hsr/ZBufferFastKernel.h makes the same choice.
  target_compile_definitions(sightline_hsr PUBLIC SIGHTLINE_HSR_AVX2)
endif()
# The AVX2 row kernel as an AVX2-only machine runs it, no AVX-512 instruction in that file, in
# every build: where AVX-512 draws the frames, the tests still hold the AVX2 kernel to the
# scalar one.
set_source_files_properties(ZBufferFastKernel256.cpp PROPERTIES COMPILE_OPTIONS -mno-avx512f)
