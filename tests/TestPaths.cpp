// The two paths of tests/TestPaths.h, from CMake (tests/CMakeLists.txt sets them on this file
// only).
#include "TestPaths.h"

namespace sightline_test_paths {

const char* sightlineExe() {
    return SIGHTLINE_TEST_EXE;
}

const char* sourceDir() {
    return SIGHTLINE_TEST_SOURCE_DIR;
}

} // namespace sightline_test_paths
