// The rasteriser peer of the hidden-surface benchmarks: Mesa's llvmpipe, driven through OSMesa
// (off-screen, no display), renders the very triangles the polygon methods see, through the
// same pinhole camera, with fixed-function Gouraud lighting (GL_LIGHTING, GL_SMOOTH) of the
// scene's point lights and materials. It is the rasteriser counterpart of bench/PovRayPeer.h:
// the same workload, not identical pixels (no shadows, reflections, checker patterns or
// per-pixel Phong; a checker material gets the mean of its two colours).
//
// Thread count: llvmpipe reads LP_NUM_THREADS once per process, when the first OSMesa context
// creates its screen, and starts that many rasteriser threads ("llvmpipe-N") per context; the
// calling thread runs the vertex stage and binning itself. runLlvmpipe sets LP_NUM_THREADS
// before its first context and counts the "llvmpipe-" threads of the process to check that it
// was honoured. A later call with another thread count throws: run each thread count in its own
// process (bench/tools/LlvmpipeTool.cpp does).
#pragma once

#include "core/geometry/SceneTessellation.h"
#include "core/geometry/TriangleMesh.h"
#include "core/math/Camera.h"
#include "core/scene/Scene.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sightline {

// How the triangles reach llvmpipe, once, before the first frame.
enum class LlvmpipeUpload {
    ClientArrays, // vertex arrays in our memory, glDrawRangeElements per object
    VertexBuffer, // one GL_STATIC_DRAW vertex buffer and one index buffer
    DisplayList,  // the client-array draws and material changes compiled into one list
};
const char* llvmpipeUploadName(LlvmpipeUpload upload); // "arrays", "vbo", "list"

struct LlvmpipeOptions {
    int warmupFrames = 2; // untimed frames first (llvmpipe compiles its shaders on first use)
    // The three cost the same per frame on the bunny (docs/bench-harness.md, "llvmpipe peer").
    LlvmpipeUpload upload = LlvmpipeUpload::VertexBuffer;
    bool readBack = false;           // fill LlvmpipeResult::rgba from the last frame (glReadPixels)
    TessellationPolicy tessellation; // the polygon methods' policy (llvmpipeTriangles)
};

struct LlvmpipeResult {
    std::vector<double> frameMs; // one per timed frame: glClear, the draws and glFinish
    double medianMs = 0;
    // The process's CPU time (every thread, llvmpipe's included) per timed frame: on a machine
    // shared with other work the wall time above also counts the waits for a core.
    std::vector<double> frameCpuMs;
    double medianCpuMs = 0;
    double uploadMs = 0;       // context creation excluded: packing and uploading the triangles
    std::string renderer;      // glGetString(GL_RENDERER), e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string version;       // glGetString(GL_VERSION)
    int workerThreads = 0;     // the process's "llvmpipe-" threads while the context lived
    std::size_t triangles = 0; // triangles drawn per frame
    int lights = 0;            // point lights used (GL has at most GL_MAX_LIGHTS)
    double nearPlane = 0;
    double farPlane = 0;
    // With LlvmpipeOptions::readBack: width × height RGBA8, row 0 at the top (our pixel (0, 0)
    // is top-left, OpenGL's is bottom-left). Alpha is 0 where nothing was drawn.
    std::vector<std::uint8_t> rgba;
};

// The world-space triangles of every object, in scene order: the meshes of
// tessellateScene(scene, policy) (core/geometry/SceneTessellation.h), the very polygons the
// polygon methods draw under the same policy (`--chord-error`).
std::vector<TriangleMesh> llvmpipeTriangles(const Scene& scene,
                                            const TessellationPolicy& policy = {});

// The depth range of the frustum. far: the deepest tessellated vertex (plane polygons
// included, so nothing the polygon methods draw is cut off), × 1.01. near: half the nearest
// depth at which anything can be seen — each bounded object's nearest vertex and, for each
// plane, the nearest point where a frustum edge ray meets it — but at least far × 1e-6, which
// is also the choice when a bounded object straddles the eye's plane or the eye is on a plane.
// With a 24-bit depth buffer the resolution at depth z is about z² / (near · 2²⁴).
struct ClipRange {
    double nearPlane = 0;
    double farPlane = 0;
};
ClipRange llvmpipeClipRange(const Scene& scene, const Camera& camera,
                            const std::vector<TriangleMesh>& meshes);

// Renders `scene` with llvmpipe at width × height with `threads` rasteriser threads:
// options.warmupFrames untimed frames, then `frames` timed ones, each glClear + draws +
// glFinish of the same static view (the scene's camera). The triangles are uploaded once.
// Throws std::invalid_argument for sizes, frames or threads < 1, and std::runtime_error when
// OSMesa fails, the renderer is not llvmpipe, or the process already runs llvmpipe with
// another thread count (or it did not start `threads` threads).
LlvmpipeResult runLlvmpipe(const Scene& scene, int width, int height, int threads, int frames,
                           const LlvmpipeOptions& options = {});

} // namespace sightline
