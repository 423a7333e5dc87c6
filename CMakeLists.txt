cmake_minimum_required(VERSION 3.25)
project(sightline VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release is what every figure in docs/performance.md is measured on.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# No errno from sqrt/pow: lets them compile to single instructions; results are unchanged.
add_compile_options(-fno-math-errno)

option(SIGHTLINE_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
option(SIGHTLINE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SIGHTLINE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(SIGHTLINE_TESTS "Build the test suite" ON)
option(SIGHTLINE_PACKET_AVX2 "Trace packets of 8 rays (AVX2) even where AVX-512 allows 16" OFF)
option(SIGHTLINE_HSR_AVX2 "Fast Z-buffer kernels in AVX2 even where AVX-512 is available" OFF)

# Warning flags for our code only: targets link sightline_warnings privately.
add_library(sightline_warnings INTERFACE)
target_compile_options(sightline_warnings INTERFACE -Wall -Wextra -Wpedantic)

# Options every target of ours shares (CPU, sanitizers).
add_library(sightline_options INTERFACE)
if(SIGHTLINE_NATIVE)
  target_compile_options(sightline_options INTERFACE -march=native)
endif()
if(SIGHTLINE_PACKET_AVX2)
  target_compile_definitions(sightline_options INTERFACE SIGHTLINE_PACKET_AVX2)
endif()
if(SIGHTLINE_SANITIZE)
  target_compile_options(sightline_options INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(sightline_options INTERFACE -fsanitize=address,undefined)
endif()
if(SIGHTLINE_FUZZ)
  target_compile_options(sightline_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined)
  target_link_options(sightline_options INTERFACE -fsanitize=address,undefined)
endif()

# Dependencies: Debian packages only (see the Makefile's `deps`).
find_package(PkgConfig REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# Boost.Geometry (header-only) is the polygon-clipping oracle of the raster tests.
find_package(Boost 1.74 REQUIRED)
# muparser evaluates the expressions of `sightline raster curve`.
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
# libmurmurhash: MurmurHash3_x86_32, the hash of Cryptomatte's object IDs (core/image).
pkg_check_modules(MURMURHASH REQUIRED IMPORTED_TARGET libmurmurhash)

add_subdirectory(core)
add_subdirectory(raster)
add_subdirectory(hsr)
add_subdirectory(raytrace)
add_subdirectory(cli)
add_subdirectory(bench)

if(SIGHTLINE_TESTS AND NOT SIGHTLINE_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SIGHTLINE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
