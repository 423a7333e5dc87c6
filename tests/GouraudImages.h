// Whole Gouraud frames of the fast Z-buffer and their bit-for-bit comparison, for the tests that
// hold one way of lighting the vertices to another (tests/test_hsr_shading_shared.cpp,
// tests/test_hsr_corner_lighting.cpp).
#pragma once

#include "HsrOracle.h"

#include "core/image/Framebuffer.h"
#include "hsr/ShadingOptions.h"
#include "hsr/ZBufferFast.h"

#include <cstring>
#include <sstream>
#include <string>

namespace sightline::test {

// A JSON array of three numbers, printed exactly (for the tests' random scene texts).
inline std::string jsonVec(double x, double y, double z) {
    std::ostringstream s;
    s.precision(17);
    s << "[" << x << ", " << y << ", " << z << "]";
    return s.str();
}

// One frame of `scene` through its camera by the fast Z-buffer with Gouraud shading; `shading`
// gives the vertex-colour options (its mode is set to Gouraud here).
inline MethodRun renderGouraudImage(const Scene& scene, ShadingOptions shading, int threads,
                                    int tileSize, const FramebufferPlanes& planes) {
    ZBufferFastOptions options;
    shading.mode = ShadingMode::Gouraud;
    options.shading = shading;
    ZBufferFastRenderer renderer(options);
    RenderSettings settings;
    settings.threads = threads;
    settings.tileSize = tileSize;
    renderer.setScene(scene, settings);
    const Camera camera(scene.camera, scene.width, scene.height);
    MethodRun run{Framebuffer(), {}};
    run.image.setPlanes(planes);
    run.image.resize(scene.width, scene.height);
    renderer.renderFrame(camera, run.image, run.stats);
    return run;
}

// Whether two framebuffer planes hold the same bits.
template <class Plane>
bool samePlaneBits(const Plane& a, const Plane& b) {
    // (An absent plane is empty, its data() null: memcmp must not see it.)
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

} // namespace sightline::test
