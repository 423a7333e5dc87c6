file(GLOB RASTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(RASTER_SOURCES)
  add_library(sightline_raster STATIC ${RASTER_SOURCES})
  # PkgConfig::STB: stb_easy_font.h (header only), the font of the test card labels.
  # Boost::headers: Boost.Multiprecision's 256-bit integers in Weiler-Atherton's exact
  # predicates (GridPredicates.h).
  target_link_libraries(sightline_raster PUBLIC sightline::core Boost::headers
                        PRIVATE sightline_warnings PkgConfig::STB)
else()
  # No algorithms have landed here yet: an interface target keeps the layout and the links.
  add_library(sightline_raster INTERFACE)
  target_link_libraries(sightline_raster INTERFACE sightline::core)
endif()
add_library(sightline::raster ALIAS sightline_raster)
