// Where the tests find the built `sightline` executable and the source tree. The paths are
// compiled into one object only (tests/TestPaths.cpp, from CMake), so the other test objects do
// not embed one build's absolute paths and a compiler cache can share them between checkouts
// and build folders. Every test source sees this header (tests/CMakeLists.txt includes it).
#pragma once

namespace sightline_test_paths {
const char* sightlineExe();
const char* sourceDir();
} // namespace sightline_test_paths

#define SIGHTLINE_EXE (::sightline_test_paths::sightlineExe())
#define SIGHTLINE_SOURCE_DIR (::sightline_test_paths::sourceDir())
