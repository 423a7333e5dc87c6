// The #1 pipeline shared by every image-space hidden-surface method: the scene's polygons
// (hsr/ScenePolygons.h) taken per frame from world space to the screen, so a method only
// decides visibility (#29–#34) and then hands a VisibilityBuffer to the ShadingPass.
//
// Per scene (setScene): the polygons, flattened into SceneTriangles (world positions, vertex
// normals, face normal, objectId, material).
// Per frame (run), each stage timed into FrameStats:
//  1. "transform": every triangle's corners to camera space (Camera::toCamera's x along r,
//     y along u, z along f, the depth the Z channel stores), in double, and its trivial
//     accept/reject against the view volume (below) by outcodes: most triangles are wholly
//     inside (kept as they are) or wholly outside one plane (dropped); a triangle whose plane
//     passes through the eye (seen edge-on: no area on screen) is dropped too. The SIMD stages
//     read every triangle's world corners from one per-scene array in triangle order (a soup
//     whose triangle t owns vertices 3t, 3t + 1, 3t + 2 is that array already; a mesh's corners
//     are copied into it once per scene) and transform them where they are used, here and
//     again in "project": eight triangles' corners are then 288 consecutive bytes, loaded
//     without gathers, and no camera-space array is written and read back. The scalar stages
//     (setSimd(false)) transform a mesh's shared vertices once each into an array first and
//     read a soup's corners through its index. Either way a corner is computed by the same
//     code from the same world vertex: the same bits.
//  2. "clip": the triangles that straddle a plane of the view volume (Sutherland–Hodgman,
//     #18, in 3D): the near plane z = near, and the four side planes widened by a one-pixel
//     guard band (raster x in [−1, W+1], y in [−1, H+1]); no far plane (Z is +inf where nothing
//     is hit). near = 1e-5 × the diagonal of the box around the bounded objects and the eye, so
//     an infinite floor under and behind the eye is cut just in front of it; surfaces nearer
//     than that to the eye are not drawn. A vertex made on an edge is computed from the edge's
//     endpoints in a fixed order, so two triangles sharing the edge get the same vertex (no
//     cracks).
//  3. "project": perspective projection (as Camera::cameraToRaster, with one division per
//     vertex) to continuous raster coordinates (x right, y down, pixel (i, j) = [i, i+1) ×
//     [j, j+1)), the clipped polygons fan-triangulated, written straight into
//     ProjectedTriangles; each carries the plane of 1/z over the screen, 1/z = a·x + b·y + c,
//     exact for a planar polygon, so any method gets the exact depth at a pixel centre
//     (x, y) = (i + 0.5, j + 0.5) as z = 1 / (a·x + b·y + c).
// The methods then cover pixels by the rule of hsr/Coverage.h (pixel centres, top-left rule).
//
// Counters: "polygons in" (scene triangles), "polygons after clip" (projected triangles).
// All arrays are kept between frames: after the first frame, run() allocates only when a
// frame needs more room than any before it.
//
// With setThreads(n > 1) the stages run in parallel over fixed chunks of triangles (and of
// vertices for the per-vertex transform): each chunk lists its kept triangles in order and
// counts its output triangles; a prefix sum of those counts gives each chunk its place in
// triangles(), so the output is the serial one, in the same order, for any thread count.
#pragma once

#include "core/math/Camera.h"
#include "core/render/Renderer.h"
#include "hsr/ScenePolygons.h"

#include <tbb/task_arena.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace sightline {

// One triangle of the scene, world space: what shading needs.
struct SceneTriangle {
    Vec3f position[3];      // counter-clockwise seen from outside
    Vec3f normal[3];        // unit shading normals (the face normal for flat faces)
    Vec3f faceNormal;       // unit geometric normal, outward; zero for a degenerate triangle
    std::uint32_t objectId; // 1-based
    int material;           // index in Scene::materials
};

// 1/z over the screen: 1/z = a·x + b·y + c at raster position (x, y).
struct InverseDepthPlane {
    double a = 0, b = 0, c = 0;
    double at(double x, double y) const { return a * x + b * y + c; }
};

// The film of a camera as a map from raster (x, y) to the camera-space direction with unit
// forward component, (x', y', 1): x' = kx·x + ox, y' = ky·y + oy. A point at depth z seen
// through (x, y) is z·(x', y', 1) in camera space, eye + z·direction(x, y) in world space.
struct FilmMapping {
    double kx = 1, ox = 0, ky = 1, oy = 0;
    Vec3d eye{0}, forward{0, 0, 1}, right{1, 0, 0}, up{0, 1, 0};

    explicit FilmMapping(const Camera& camera);
    FilmMapping() = default;
    Vec3d direction(double x, double y) const {
        return forward + (kx * x + ox) * right + (ky * y + oy) * up;
    }
    Vec3d worldPoint(double x, double y, double z) const { return eye + z * direction(x, y); }
};

// One screen triangle (a piece of one SceneTriangle after clipping), either winding.
struct ProjectedTriangle {
    Vec3d raster[3];        // (x, y) continuous raster coordinates, z the camera depth
    InverseDepthPlane invZ; // the plane of the whole source triangle
    std::uint32_t source;   // index into PolygonPipeline::sceneTriangles()
    std::uint32_t objectId; // = sceneTriangles()[source].objectId
    int material;           // = sceneTriangles()[source].material
};

// Takes the projected triangles chunk by chunk inside "project", while they are still in
// cache, so a method's per-triangle set-up does not read the whole array back from memory (the
// fast Z-buffer snaps and records them there: hsr/TileBins.h). begin() is called once per frame
// with the frame's total before any chunk; chunk() and lanes() run concurrently for disjoint
// ranges [first, first + count) of triangles(), covering them all, each triangle once. The
// triangles passed are valid during the call only (with setStoreTriangles(false) they lie in a
// small scratch window that is reused).
class ProjectedSink {
public:
    virtual ~ProjectedSink() = default;
    virtual void begin(std::size_t total) = 0;
    virtual void chunk(const ProjectedTriangle* triangles, std::size_t first,
                       std::size_t count) = 0;
    // Offered `count` (1..8) triangles just projected eight at a time, [first, first + count),
    // with their raster coordinates also lane by lane (raster[3k][l], raster[3k + 1][l] and
    // raster[3k + 2][l]: x, y and z of corner k of the l-th triangle; raster[9..11][l] its
    // invZ's a, b and c; lanes from count on hold a copy of the last), so a SIMD sink need not
    // gather them. true: taken (not given to chunk() again); the default takes none.
    virtual bool lanes(const ProjectedTriangle* triangles, std::size_t first, int count,
                       const double (*raster)[8]) {
        (void)triangles;
        (void)first;
        (void)count;
        (void)raster;
        return false;
    }
    // Where the triangles are not stored (PolygonPipeline::setStoreTriangles(false)), offered
    // before lanes() and before the batch is written out as ProjectedTriangles: the same
    // `count` triangles as rows only (lanes()' layout), with their sources and materials
    // (count of each). true: taken (neither lanes() nor chunk() gets them, and the pipeline
    // does not write them out: the eight 112-byte triangles a SIMD sink would only read its
    // rows and materials back from); the default takes none.
    virtual bool laneRows(std::size_t first, int count, const double (*rows)[8],
                          const std::uint32_t* sources, const int* materials) {
        (void)first;
        (void)count;
        (void)rows;
        (void)sources;
        (void)materials;
        return false;
    }
};

class PolygonPipeline {
public:
    // Tessellates the scene with `policy` (the same polygons export-mesh writes).
    void setScene(const Scene& scene, const TessellationPolicy& policy);
    // Runs on the given world-space triangles instead of the scene's own (each with its own
    // three vertices, none shared), e.g. the fragments a BSP tree cut the scene's triangles
    // into; `scene` gives only the near distance. Projected triangles keep `source` = index
    // into `triangles`, and come out in that order.
    void setTriangles(const Scene& scene, std::vector<SceneTriangle> triangles);
    // Threads for run()'s stages (≤ 0: every hardware thread); 1 (the default) runs inline.
    void setThreads(int threads);
    // run()'s stages in `arena` (the method's own, which must outlive the runs) instead of an
    // arena of the pipeline's: one arena for the whole frame (core/render/TileScheduler.h says
    // why). Null: back to setThreads' choice.
    void runIn(tbb::task_arena* arena) { m_sharedArena = arena; }
    // false: classify triangles one at a time even where the SIMD loop is compiled in (the
    // same result; for tests and timing).
    void setSimd(bool simd) { m_simd = simd; }
    // false: run() does not write triangles() (it stays empty: 112 bytes a triangle neither
    // written nor held), for a method that reads only sources(), triangleCount() and what its
    // sink took during "project"; the sink gets the same triangles. true (the default) keeps
    // them.
    void setStoreTriangles(bool store) { m_store = store; }

    // The three stages for one frame; the result stays valid until the next run/setScene.
    // `sink`, when given, receives every projected triangle during "project".
    void run(const Camera& camera, FrameStats& stats, ProjectedSink* sink = nullptr);

    const std::vector<SceneTriangle>& sceneTriangles() const { return m_triangles; }
    const FilmMapping& film() const { return m_film; }
    const std::vector<ProjectedTriangle>& triangles() const { return m_projected; }
    // triangles()[i].source for every i, packed: what a per-pixel look-up needs.
    const std::vector<std::uint32_t>& sources() const { return m_sources; }
    // The frame's projected triangles (triangles().size() where they are stored).
    std::size_t triangleCount() const { return m_sources.size(); }
    double nearDistance() const { return m_near; }
    // Whether the scene is a soup whose triangle t has vertices 3t, 3t + 1, 3t + 2 (its vertex
    // array is then also the SIMD stages' corner array: no copy).
    bool soupInOrder() const { return m_inOrder; }
    // The bytes of the per-scene corner array in triangle order (0 for a soup in order).
    std::uint64_t cornerBytes() const { return m_cornerPositions.capacity() * sizeof(Vec3f); }
    // The bytes the per-frame arrays hold (for FrameStats::peakBytes).
    std::uint64_t frameBytes() const;

private:
    void prepare(const Scene& scene); // array reservations and the near distance

    // One kept triangle of a chunk, in scene order: `first` into the chunk's clipped vertices
    // (`count` of them), kUnclipped when the triangle is wholly inside and its own three
    // corners are projected, kPending between "transform" and "clip".
    struct KeptTriangle {
        // Not zeroed by a resize: classifySimd appends a batch's entries with one resize and
        // writes them itself.
        KeptTriangle() {}
        KeptTriangle(std::uint32_t s, std::uint32_t f, std::uint32_t c)
            : source(s), first(f), count(c) {}
        std::uint32_t source, first, count;
    };
    static constexpr std::uint32_t kUnclipped = ~std::uint32_t(0);
    static constexpr std::uint32_t kPending = ~std::uint32_t(0) - 1;
    struct Chunk {
        std::vector<KeptTriangle> kept;
        std::vector<std::uint32_t> pending; // indices into kept of the straddling triangles
        // The straddling triangles' camera-space corners (3 each, in the order of `pending`),
        // then the clipped polygons.
        std::vector<Vec3d> vertices;
        std::size_t triangles = 0; // projected triangles this chunk emits
        std::size_t offset = 0;    // where they start in m_projected
    };
    // Chunks of this many triangles: the unit of parallel work (the output does not depend on
    // it).
    static constexpr std::uint32_t kChunkTriangles = 4096;

    // Triangle t's corners in camera space: the same bits in every stage.
    void corners(std::uint32_t t, Vec3d c[3]) const;
    void classifyChunk(Chunk& chunk, std::uint32_t begin, std::uint32_t end) const;
    // classifyChunk's decisions for triangles [begin, b) eight at a time with AVX-512, the
    // same bits; returns b (begin where the build has no AVX-512).
    std::uint32_t classifySimd(Chunk& chunk, std::uint32_t begin, std::uint32_t end) const;
    static void keep(Chunk& chunk, std::uint32_t t, bool inside);
    void clipChunk(Chunk& chunk) const;
    // Projects the chunk's triangles into its place in triangles() and hands them to `sink`.
    void projectChunk(const Chunk& chunk, ProjectedSink* sink);
    // projectChunk for `count` (1..8) wholly inside triangles `source[0..count)` with AVX-512,
    // the same bits as one at a time, in two halves: the lanes' values into `rows` (rows 3k,
    // 3k + 1, 3k + 2: x, y, z of corner k; 9, 10, 11: a, b, c of the plane; false where the
    // build has no AVX-512: nothing written), and the first `count` lanes of `rows` written out
    // as triangles (not where the sink takes the rows: ProjectedSink::laneRows).
    bool projectRows(const std::uint32_t* source, int count, double (*rows)[8]) const;
    void writeLanes(const std::uint32_t* source, int count, const double (*rows)[8],
                    ProjectedTriangle* out) const;
    // The shortest run of wholly inside triangles projectRows takes (shorter ones go one at a
    // time).
    static constexpr int kFewestInBatch = 3;
    // How many kept triangles ahead "project" prefetches a soup's world vertices.
    static constexpr std::size_t kPrefetchAhead = 16;
    // body(i) for i in [0, count), in parallel on the arena when there is one.
    template <class Body>
    void parallelFor(std::size_t count, const Body& body);

    std::vector<Vec3f> m_worldPositions;        // all vertices of all objects
    std::vector<std::uint32_t> m_triangleIndex; // 3 per triangle, into m_worldPositions
    // m_worldPositions[m_triangleIndex[i]] for every i, where the two differ (not a soup in
    // order): the SIMD stages' corners, triangle after triangle.
    std::vector<Vec3f> m_cornerPositions;
    // The corners in triangle order: m_worldPositions for a soup in order, else the copy.
    const Vec3f* cornersInOrder() const {
        return m_inOrder ? m_worldPositions.data() : m_cornerPositions.data();
    }
    std::vector<SceneTriangle> m_triangles;
    // Per scene triangle, packed: what "project" copies (a SceneTriangle is 92 bytes).
    struct TriangleTag {
        std::uint32_t objectId;
        int material;
    };
    std::vector<TriangleTag> m_tags;
    // Vertices shared (a mesh): the scalar stages transform per vertex into m_cameraPositions
    // first.
    bool m_sharedVertices = false;
    // Triangle t's vertices are 3t, 3t + 1, 3t + 2 (a soup in order): the SIMD stages load the
    // corners of eight consecutive triangles without gathers.
    bool m_inOrder = false;
    bool m_simd = true;
    bool m_store = true; // setStoreTriangles
    double m_near = 1e-5;

    // Per frame, reused.
    std::vector<Vec3d> m_cameraPositions; // only where this frame's corners come from it
    // Where this frame's corners() come from: the SIMD stages (and their scalar tails) read
    // the corner array in triangle order; the scalar stages (setSimd(false), or a build without
    // AVX-512) a mesh's per-vertex camera array, a soup's vertices through its index.
    enum class Corners { kCornerArray, kCameraArray, kIndexed };
    Corners m_corners = Corners::kCornerArray;
    std::vector<Chunk> m_chunks;
    std::vector<ProjectedTriangle> m_projected;
    std::vector<std::uint32_t> m_sources;
    std::unique_ptr<tbb::task_arena> m_arena; // null: run inline
    tbb::task_arena* m_sharedArena = nullptr; // runIn's, in place of m_arena
    FilmMapping m_film;
    int m_width = 1, m_height = 1;
    double m_sideX = 1, m_sideY = 1; // guard-band planes |x| <= sideX·z, |y| <= sideY·z
    // The camera for this frame: x' = x·m_toRasterX / z + m_width / 2, likewise y.
    Vec3d m_eye{0}, m_right{1, 0, 0}, m_up{0, 1, 0}, m_forward{0, 0, 1};
    double m_toRasterX = 1, m_toRasterY = 1;
    Vec2d m_filmShift{0, 0}; // the camera's film offset (raster positions move by −it)
};

} // namespace sightline
