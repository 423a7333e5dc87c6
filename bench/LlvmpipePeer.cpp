#include "bench/LlvmpipePeer.h"

#include "bench/FrameStatistics.h"
#include "core/geometry/SceneTessellation.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <utility>

#include <malloc.h>
#include <time.h>

namespace sightline {

namespace {

// One interleaved vertex: position, then normal (what glVertexPointer/glNormalPointer read).
struct PackedVertex {
    float position[3];
    float normal[3];
};

// One object's draw: a range of the index array and its material.
struct ObjectDraw {
    std::uint32_t firstIndex = 0;
    std::uint32_t indexCount = 0;
    std::uint32_t minVertex = 0;
    std::uint32_t maxVertex = 0;
    int material = 0;
};

struct PackedScene {
    std::vector<PackedVertex> vertices;
    std::vector<std::uint32_t> indices;
    std::vector<ObjectDraw> draws;
};

PackedVertex packVertex(const Vec3f& p, const Vec3f& n) {
    return {{p.x, p.y, p.z}, {n.x, n.y, n.z}};
}

// Smooth meshes keep their shared vertices and normals; flat ones (no normals) get three
// vertices of their own per triangle carrying the face normal, so Gouraud shading with equal
// normals at the corners lights them like faces.
PackedScene packScene(const Scene& scene, const std::vector<TriangleMesh>& meshes) {
    PackedScene packed;
    for (std::size_t i = 0; i < meshes.size(); ++i) {
        const TriangleMesh& mesh = meshes[i];
        if (mesh.triangles.empty()) {
            continue;
        }
        ObjectDraw draw;
        draw.firstIndex = std::uint32_t(packed.indices.size());
        draw.minVertex = std::uint32_t(packed.vertices.size());
        draw.material = scene.objects[i].material;
        const std::uint32_t base = draw.minVertex;
        if (!mesh.normals.empty()) {
            for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
                packed.vertices.push_back(packVertex(mesh.positions[v], mesh.normals[v]));
            }
            for (const auto& tri : mesh.triangles) {
                for (std::uint32_t k : tri) {
                    packed.indices.push_back(base + k);
                }
            }
        } else {
            for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
                const Vec3f n = mesh.faceNormal(t);
                for (std::uint32_t k : mesh.triangles[t]) {
                    packed.indices.push_back(std::uint32_t(packed.vertices.size()));
                    packed.vertices.push_back(packVertex(mesh.positions[k], n));
                }
            }
        }
        draw.indexCount = std::uint32_t(packed.indices.size()) - draw.firstIndex;
        draw.maxVertex = std::uint32_t(packed.vertices.size()) - 1;
        packed.draws.push_back(draw);
    }
    return packed;
}

// llvmpipe names its rasteriser threads "llvmpipe-0", "llvmpipe-1", ...
int countLlvmpipeThreads() {
    int count = 0;
    std::error_code ec;
    for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
        std::ifstream comm(task.path() / "comm");
        std::string name;
        if (std::getline(comm, name) && name.rfind("llvmpipe-", 0) == 0) {
            ++count;
        }
    }
    return count;
}

double processCpuMs() {
    timespec t{};
    ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

// LP_NUM_THREADS of this process: set once, before the first context.
std::mutex g_processMutex;
int g_processThreads = 0;

void fixThreadCount(int threads) {
    if (g_processThreads == 0) {
        ::setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
        g_processThreads = threads;
    } else if (g_processThreads != threads) {
        throw std::runtime_error(
            "llvmpipe reads LP_NUM_THREADS once per process: this process runs it with " +
            std::to_string(g_processThreads) + " threads, not " + std::to_string(threads) +
            " (run each thread count in its own process)");
    }
}

// Fixes glibc's malloc thresholds for the rest of the process, before llvmpipe's first frame.
// llvmpipe allocates and frees megabytes per frame; with glibc's dynamic thresholds whether
// those come back from the heap or from fresh pages (a page fault each, every frame) depends
// on what this process allocated and freed before: after some histories of sightline's frames
// llvmpipe's bunny frame took 58-64 ms instead of 20-21 ms, with 2,700 more page faults a
// frame. Fixed thresholds (a block of up to 32 MiB from the heap, the heap trimmed only beyond
// 256 MiB free) give llvmpipe its steady state, that of a process of its own, whatever ran
// before it.
void fixMallocThresholds() {
#if defined(__GLIBC__)
    ::mallopt(M_MMAP_THRESHOLD, 32 << 20);
    ::mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

struct ContextGuard {
    OSMesaContext context = nullptr;
    ~ContextGuard() {
        if (context) {
            OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
            OSMesaDestroyContext(context);
        }
    }
};

std::array<GLfloat, 4> rgba(const Vec3d& c, double scale = 1.0) {
    return {GLfloat(c.x * scale), GLfloat(c.y * scale), GLfloat(c.z * scale), 1.0f};
}

// The pinhole of core/math/Camera.h → GL's eye space: x along r, y along u,
// looking down −z; and the symmetric frustum of the vertical field of view and aspect W/H.
void loadCamera(const Camera& camera, const CameraDesc& desc, const ClipRange& clip) {
    const Vec3d& r = camera.right();
    const Vec3d& u = camera.up();
    const Vec3d& f = camera.forward();
    const Vec3d& e = camera.eye();
    const GLdouble view[16] = {r.x,
                               u.x,
                               -f.x,
                               0,
                               r.y,
                               u.y,
                               -f.y,
                               0,
                               r.z,
                               u.z,
                               -f.z,
                               0,
                               -glm::dot(r, e),
                               -glm::dot(u, e),
                               glm::dot(f, e),
                               1};
    const double top = clip.nearPlane * std::tan(radians(desc.fovY) * 0.5);
    const double right = top * double(camera.width()) / double(camera.height());
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glFrustum(-right, right, -top, top, clip.nearPlane, clip.farPlane);
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(view);
}

// Point lights with the scene's colour as diffuse and specular, no light ambient (the scene
// ambient is the light model's), no attenuation; positions given in world space under the view
// matrix. Returns how many were used.
int loadLights(const Scene& scene) {
    GLint maxLights = 8;
    glGetIntegerv(GL_MAX_LIGHTS, &maxLights);
    const int count = std::min(int(scene.lights.size()), int(maxLights));
    const auto ambient = rgba(scene.ambient);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient.data());
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
    // Back faces (planes seen from below, open quadrics) are lit with the flipped normal, as a
    // ray tracer faces its normals towards the ray.
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    const GLfloat black[4] = {0, 0, 0, 1};
    for (int i = 0; i < count; ++i) {
        const PointLight& light = scene.lights[std::size_t(i)];
        const GLenum id = GLenum(GL_LIGHT0 + i);
        const GLfloat position[4] = {GLfloat(light.position.x), GLfloat(light.position.y),
                                     GLfloat(light.position.z), 1.0f};
        const auto color = rgba(light.color);
        glLightfv(id, GL_POSITION, position);
        glLightfv(id, GL_AMBIENT, black);
        glLightfv(id, GL_DIFFUSE, color.data());
        glLightfv(id, GL_SPECULAR, color.data());
        glEnable(id);
    }
    glEnable(GL_LIGHTING);
    glShadeModel(GL_SMOOTH); // Gouraud (#38): lit at the vertices, colours interpolated
    return count;
}

// ambient ka·C, diffuse kd·C, specular ks (white), shininess clamped to GL's [0, 128].
void applyMaterial(const Material& m) {
    const Vec3d c = m.pattern ? 0.5 * (m.pattern->colors[0] + m.pattern->colors[1]) : m.color;
    const auto ambient = rgba(c, m.ka);
    const auto diffuse = rgba(c, m.kd);
    const auto specular = rgba(Vec3d(1), m.ks);
    glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, ambient.data());
    glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, diffuse.data());
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, specular.data());
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, GLfloat(std::clamp(m.shininess, 0.0, 128.0)));
}

// The draws of one frame; `indices` is a client pointer or, with a bound element buffer, 0.
void drawObjects(const Scene& scene, const PackedScene& packed, const std::uint32_t* indices) {
    for (const ObjectDraw& d : packed.draws) {
        applyMaterial(scene.materials[std::size_t(d.material)]);
        glDrawRangeElements(GL_TRIANGLES, d.minVertex, d.maxVertex, GLsizei(d.indexCount),
                            GL_UNSIGNED_INT, indices + d.firstIndex);
    }
}

// The GL objects holding the triangles, deleted before the context goes.
struct UploadedScene {
    GLuint buffers[2] = {0, 0};
    GLuint list = 0;
    ~UploadedScene() {
        if (buffers[0] != 0) {
            glDeleteBuffers(2, buffers);
        }
        if (list != 0) {
            glDeleteLists(list, 1);
        }
    }
};

// `base`: the address of the packed vertices, or 0 when the pointers are byte offsets into the
// bound vertex buffer (no member access through a null pointer: that is undefined).
void setVertexPointers(std::uintptr_t base) {
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glVertexPointer(3, GL_FLOAT, sizeof(PackedVertex),
                    reinterpret_cast<const void*>(base + offsetof(PackedVertex, position)));
    glNormalPointer(GL_FLOAT, sizeof(PackedVertex),
                    reinterpret_cast<const void*>(base + offsetof(PackedVertex, normal)));
}

} // namespace

const char* llvmpipeUploadName(LlvmpipeUpload upload) {
    switch (upload) {
    case LlvmpipeUpload::ClientArrays:
        return "arrays";
    case LlvmpipeUpload::VertexBuffer:
        return "vbo";
    case LlvmpipeUpload::DisplayList:
        return "list";
    }
    return "?";
}

std::vector<TriangleMesh> llvmpipeTriangles(const Scene& scene, const TessellationPolicy& policy) {
    // The polygon methods' own tessellation, so both sides draw the same triangles.
    std::vector<TessellatedObject> objects = tessellateScene(scene, policy);
    std::vector<TriangleMesh> meshes;
    meshes.reserve(objects.size());
    for (TessellatedObject& o : objects) {
        meshes.push_back(std::move(o.mesh));
    }
    return meshes;
}

ClipRange llvmpipeClipRange(const Scene& scene, const Camera& camera,
                            const std::vector<TriangleMesh>& meshes) {
    double deepest = 0;
    double nearest = std::numeric_limits<double>::infinity();
    bool eyeInside = false;
    const double t = std::tan(radians(scene.camera.fovY) * 0.5);
    const double a = double(camera.width()) / double(camera.height());
    for (std::size_t i = 0; i < meshes.size(); ++i) {
        const TriangleMesh& mesh = meshes[i];
        if (mesh.triangles.empty()) {
            continue;
        }
        double lo = std::numeric_limits<double>::infinity();
        double hi = -lo;
        for (const Vec3f& p : mesh.positions) {
            const double z = camera.depth(Vec3d(p));
            lo = std::min(lo, z);
            hi = std::max(hi, z);
        }
        deepest = std::max(deepest, hi);
        if (scene.objects[i].bounded()) {
            if (hi <= 0) {
                continue; // wholly behind the eye
            }
            eyeInside = eyeInside || lo <= 0;
            nearest = std::min(nearest, lo);
            continue;
        }
        // A plane: its nearest visible point is where a frustum edge ray meets it.
        const Vec3d n(mesh.faceNormal(0));
        const double height = glm::dot(n, camera.eye() - Vec3d(mesh.positions[0]));
        if (std::abs(height) <= 1e-9 * std::max(1.0, deepest)) {
            eyeInside = true;
            continue;
        }
        for (int corner = 0; corner < 4; ++corner) {
            const double sx = (corner & 1) ? t * a : -t * a;
            const double sy = (corner & 2) ? t : -t;
            // d has unit component along f, so the ray parameter is the depth.
            const Vec3d d = camera.forward() + sx * camera.right() + sy * camera.up();
            const double along = glm::dot(n, d);
            if (along != 0 && -height / along > 0) {
                nearest = std::min(nearest, -height / along);
            }
        }
    }
    ClipRange clip;
    clip.farPlane = deepest > 0 ? 1.01 * deepest : 1.0;
    const double floor = 1e-6 * clip.farPlane;
    clip.nearPlane =
        (eyeInside || !std::isfinite(nearest)) ? floor : std::max(floor, 0.5 * nearest);
    return clip;
}

LlvmpipeResult runLlvmpipe(const Scene& scene, int width, int height, int threads, int frames,
                           const LlvmpipeOptions& options) {
    if (width < 1 || height < 1 || threads < 1 || frames < 1 || options.warmupFrames < 0) {
        throw std::invalid_argument("runLlvmpipe: width, height, threads and frames must be >= 1");
    }
    std::lock_guard<std::mutex> lock(g_processMutex);
    fixThreadCount(threads);
    fixMallocThresholds();

    // The colour buffer outlives the context: OSMesaDestroyContext may still write to it.
    std::vector<std::uint8_t> colour(std::size_t(width) * std::size_t(height) * 4);
    ContextGuard guard;
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_ACCUM_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_COMPAT_PROFILE,
                              0};
    guard.context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!guard.context) {
        throw std::runtime_error("llvmpipe: OSMesaCreateContextAttribs failed");
    }
    if (!OSMesaMakeCurrent(guard.context, colour.data(), GL_UNSIGNED_BYTE, width, height)) {
        throw std::runtime_error("llvmpipe: OSMesaMakeCurrent failed at " + std::to_string(width) +
                                 "x" + std::to_string(height));
    }
    LlvmpipeResult result;
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    result.renderer = renderer ? renderer : "";
    result.version = version ? version : "";
    if (result.renderer.rfind("llvmpipe", 0) != 0) {
        throw std::runtime_error("OSMesa renders with '" + result.renderer +
                                 "', not llvmpipe (is GALLIUM_DRIVER set?)");
    }
    result.workerThreads = countLlvmpipeThreads();
    if (result.workerThreads != threads) {
        throw std::runtime_error("llvmpipe started " + std::to_string(result.workerThreads) +
                                 " rasteriser threads, not the " + std::to_string(threads) +
                                 " asked for in LP_NUM_THREADS");
    }

    const auto uploadStart = std::chrono::steady_clock::now();
    const Camera camera(scene.camera, width, height);
    const std::vector<TriangleMesh> meshes = llvmpipeTriangles(scene, options.tessellation);
    const ClipRange clip = llvmpipeClipRange(scene, camera, meshes);
    const PackedScene packed = packScene(scene, meshes);
    result.triangles = packed.indices.size() / 3;
    result.nearPlane = clip.nearPlane;
    result.farPlane = clip.farPlane;

    glViewport(0, 0, width, height);
    glClearColor(GLfloat(scene.background.x), GLfloat(scene.background.y),
                 GLfloat(scene.background.z), 0.0f);
    glEnable(GL_DEPTH_TEST); // llvmpipe's Z-buffer (#32) is the method we are measured against
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE); // the polygon methods see both sides too
    loadCamera(camera, scene.camera, clip);
    result.lights = loadLights(scene);

    UploadedScene uploaded;
    const std::uint32_t* indices = packed.indices.data();
    switch (options.upload) {
    case LlvmpipeUpload::ClientArrays:
        setVertexPointers(reinterpret_cast<std::uintptr_t>(packed.vertices.data()));
        break;
    case LlvmpipeUpload::VertexBuffer:
        glGenBuffers(2, uploaded.buffers);
        glBindBuffer(GL_ARRAY_BUFFER, uploaded.buffers[0]);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(packed.vertices.size() * sizeof(PackedVertex)),
                     packed.vertices.data(), GL_STATIC_DRAW);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, uploaded.buffers[1]);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                     GLsizeiptr(packed.indices.size() * sizeof(std::uint32_t)),
                     packed.indices.data(), GL_STATIC_DRAW);
        setVertexPointers(0); // offsets into the bound buffer
        indices = nullptr;
        break;
    case LlvmpipeUpload::DisplayList:
        setVertexPointers(reinterpret_cast<std::uintptr_t>(packed.vertices.data()));
        uploaded.list = glGenLists(1);
        glNewList(uploaded.list, GL_COMPILE);
        drawObjects(scene, packed, indices);
        glEndList();
        break;
    }
    glFinish();
    result.uploadMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - uploadStart)
            .count();

    result.frameMs.reserve(std::size_t(frames));
    result.frameCpuMs.reserve(std::size_t(frames));
    for (int frame = 0; frame < options.warmupFrames + frames; ++frame) {
        const double cpuStart = processCpuMs();
        const auto start = std::chrono::steady_clock::now();
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        if (uploaded.list != 0) {
            glCallList(uploaded.list);
        } else {
            drawObjects(scene, packed, indices);
        }
        glFinish();
        const auto end = std::chrono::steady_clock::now();
        const double cpuEnd = processCpuMs();
        if (frame >= options.warmupFrames) {
            result.frameMs.push_back(
                std::chrono::duration<double, std::milli>(end - start).count());
            result.frameCpuMs.push_back(cpuEnd - cpuStart);
        }
    }
    if (const GLenum error = glGetError(); error != GL_NO_ERROR) {
        throw std::runtime_error("llvmpipe: OpenGL error " + std::to_string(error));
    }
    result.medianMs = percentile(result.frameMs, 50);
    result.medianCpuMs = percentile(result.frameCpuMs, 50);

    if (options.readBack) {
        // GL's row 0 is the bottom one; ours is the top one.
        std::vector<std::uint8_t> rows(colour.size());
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
        const std::size_t stride = std::size_t(width) * 4;
        result.rgba.resize(rows.size());
        for (int y = 0; y < height; ++y) {
            std::copy_n(rows.data() + std::size_t(height - 1 - y) * stride, stride,
                        result.rgba.data() + std::size_t(y) * stride);
        }
    }
    return result;
}

} // namespace sightline
