// The #1 stages for the image-space methods: see PolygonPipeline.h.
#include "hsr/PolygonPipeline.h"

#include "hsr/ParallelFor.h"

#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sightline {

namespace {
// Whether classifySimd and projectRows are compiled in.
#if defined(__AVX512F__) && defined(__AVX512DQ__)
constexpr bool kSimdStages = true;
#else
constexpr bool kSimdStages = false;
#endif
} // namespace

FilmMapping::FilmMapping(const Camera& camera)
    : eye(camera.eye()), forward(camera.forward()), right(camera.right()), up(camera.up()) {
    // The camera's own ray through the film corner (W, 0) gives tan(fov/2)·aspect and
    // tan(fov/2) as its right and up components per unit of forward.
    // generateRayD adds the film offset; the corner is asked for without it.
    const Vec2d offset = camera.filmOffset();
    const Vec3d d = camera.generateRayD(camera.width() - offset.x, -offset.y).direction;
    const double perForward = 1.0 / glm::dot(d, forward);
    const double tanX = glm::dot(d, right) * perForward;
    const double tanY = glm::dot(d, up) * perForward;
    kx = 2.0 * tanX / camera.width();
    ox = -tanX;
    ky = -2.0 * tanY / camera.height();
    oy = tanY;
    // A film offset shifts raster positions by −offset (Camera::cameraToRaster): the raster
    // position X maps to what X + dx did without it.
    ox += kx * offset.x;
    oy += ky * offset.y;
}

void PolygonPipeline::setScene(const Scene& scene, const TessellationPolicy& policy) {
    m_worldPositions.clear();
    m_triangleIndex.clear();
    m_triangles.clear();
    for (const ObjectPolygons& object : scenePolygons(scene, policy)) {
        const TriangleMesh& mesh = object.mesh;
        const auto base = std::uint32_t(m_worldPositions.size());
        m_worldPositions.insert(m_worldPositions.end(), mesh.positions.begin(),
                                mesh.positions.end());
        for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
            const auto& tri = mesh.triangles[t];
            SceneTriangle s{};
            s.faceNormal = mesh.faceNormal(t);
            for (int k = 0; k < 3; ++k) {
                s.position[k] = mesh.positions[tri[std::size_t(k)]];
                s.normal[k] =
                    mesh.normals.empty() ? s.faceNormal : mesh.normals[tri[std::size_t(k)]];
                m_triangleIndex.push_back(base + tri[std::size_t(k)]);
            }
            s.objectId = object.objectId;
            s.material = object.material;
            m_triangles.push_back(s);
        }
    }
    prepare(scene);
}

void PolygonPipeline::setTriangles(const Scene& scene, std::vector<SceneTriangle> triangles) {
    m_worldPositions.clear();
    m_triangleIndex.clear();
    m_triangles = std::move(triangles);
    for (const SceneTriangle& s : m_triangles) {
        for (const Vec3f& p : s.position) {
            m_triangleIndex.push_back(std::uint32_t(m_worldPositions.size()));
            m_worldPositions.push_back(p);
        }
    }
    prepare(scene);
}

void PolygonPipeline::prepare(const Scene& scene) {
    m_tags.resize(m_triangles.size());
    for (std::size_t t = 0; t < m_triangles.size(); ++t) {
        m_tags[t] = {m_triangles[t].objectId, m_triangles[t].material};
    }
    // A vertex used by two triangles or more on average is cheaper transformed once into an
    // array; a soup's vertex (one triangle each) is cheaper transformed where it is used.
    m_sharedVertices = 2 * m_worldPositions.size() <= m_triangleIndex.size();
    m_inOrder = !m_sharedVertices && m_worldPositions.size() == m_triangleIndex.size();
    for (std::size_t i = 0; m_inOrder && i < m_triangleIndex.size(); ++i) {
        m_inOrder = m_triangleIndex[i] == i;
    }
    // The SIMD stages' corners in triangle order (see PolygonPipeline.h): a mesh's 72,476
    // triangles (the bunny) take 2.6 MB here against 0.4 MB of shared vertices, but eight
    // triangles' corners then load without a gather (slow on this AMD CPU).
    m_cornerPositions.clear();
    m_cornerPositions.shrink_to_fit();
    if (kSimdStages && !m_inOrder) {
        m_cornerPositions.resize(m_triangleIndex.size());
        for (std::size_t i = 0; i < m_triangleIndex.size(); ++i) {
            m_cornerPositions[i] = m_worldPositions[m_triangleIndex[i]];
        }
    }
    // The per-vertex camera array is sized by the first frame that uses it (setSimd(false)).
    m_cameraPositions.clear();
    m_cameraPositions.shrink_to_fit();
    // Room for a frame where every triangle passes unclipped, so the first frame does not grow
    // the arrays step by step (clipping can still need more: up to 8 vertices a triangle);
    // the projected triangles' room is made by the first run that stores them.
    m_projected.clear();
    m_projected.shrink_to_fit();
    m_sources.reserve(m_triangles.size());
    Box3d around = scene.boundedExtent();
    around.expand(scene.camera.eye);
    const double size = glm::length(around.extent());
    m_near = 1e-5 * (size > 0 ? size : 1.0);
}

namespace {

// Signed distance of a camera-space point to clip plane `k` (≥ 0 inside): the near plane and
// the four guard-band side planes through the eye. The fused multiply-adds are written out so
// every build (and the SIMD classification below) computes the same bits.
double planeDistance(int k, const Vec3d& p, double near, double sideX, double sideY) {
    switch (k) {
    case 0:
        return p.z - near;
    case 1:
        return std::fma(sideX, p.z, p.x);
    case 2:
        return std::fma(sideX, p.z, -p.x);
    case 3:
        return std::fma(sideY, p.z, p.y);
    default:
        return std::fma(sideY, p.z, -p.y);
    }
}

bool lexicographicLess(const Vec3d& a, const Vec3d& b) {
    if (a.x != b.x) {
        return a.x < b.x;
    }
    if (a.y != b.y) {
        return a.y < b.y;
    }
    return a.z < b.z;
}

// A world vertex in camera space: the coordinates along right, up and forward from the eye,
// each (v·x·a.x + v.y·a.y) + v.z·a.z with two fused multiply-adds. Written out and not inlined,
// so every stage that computes a vertex (and the SIMD classification) gets the same bits.
[[gnu::noinline]] Vec3d toCameraSpace(const Vec3f& world, const Vec3d& eye, const Vec3d& right,
                                      const Vec3d& up, const Vec3d& forward) {
    const Vec3d v = Vec3d(world) - eye;
    const auto along = [&](const Vec3d& a) {
        return std::fma(v.z, a.z, std::fma(v.y, a.y, v.x * a.x));
    };
    return {along(right), along(up), along(forward)};
}

// The plane n·P = d of a camera-space triangle, n = (c1 − c0) × (c2 − c0), each component and
// the dot product with fused multiply-adds as written (not inlined, for the same reason).
[[gnu::noinline]] double planeOf(const Vec3d c[3], Vec3d& n) {
    const Vec3d e1 = c[1] - c[0], e2 = c[2] - c[0];
    n.x = std::fma(e1.y, e2.z, -(e1.z * e2.y));
    n.y = std::fma(e1.z, e2.x, -(e1.x * e2.z));
    n.z = std::fma(e1.x, e2.y, -(e1.y * e2.x));
    return std::fma(n.z, c[0].z, std::fma(n.y, c[0].y, n.x * c[0].x));
}

bool throughEye(double d) {
    return !(std::abs(d) > 0) || !std::isfinite(d);
}

} // namespace

template <class Body>
void PolygonPipeline::parallelFor(std::size_t count, const Body& body) {
    parallelForIn(m_sharedArena != nullptr ? m_sharedArena : m_arena.get(), count, body);
}

void PolygonPipeline::corners(std::uint32_t t, Vec3d c[3]) const {
    if (m_corners == Corners::kCornerArray) {
        const Vec3f* world = cornersInOrder() + 3 * std::size_t(t);
        for (int k = 0; k < 3; ++k) {
            c[k] = toCameraSpace(world[k], m_eye, m_right, m_up, m_forward);
        }
        return;
    }
    const std::uint32_t* index = &m_triangleIndex[3 * std::size_t(t)];
    if (m_corners == Corners::kCameraArray) {
        for (int k = 0; k < 3; ++k) {
            c[k] = m_cameraPositions[index[k]];
        }
        return;
    }
    for (int k = 0; k < 3; ++k) {
        c[k] = toCameraSpace(m_worldPositions[index[k]], m_eye, m_right, m_up, m_forward);
    }
}

void PolygonPipeline::keep(Chunk& chunk, std::uint32_t t, bool inside) {
    if (inside) {
        chunk.kept.push_back({t, kUnclipped, 3});
        chunk.triangles += 1;
    } else {
        chunk.pending.push_back(std::uint32_t(chunk.kept.size()));
        chunk.kept.push_back({t, kPending, 0});
    }
}

#if defined(__AVX512F__) && defined(__AVX512DQ__)
namespace {

// The camera's eye and its right, up and forward axes, each coordinate in all eight lanes.
struct CameraLanes {
    __m512d eye[3];
    __m512d axis[3][3]; // [right, up, forward][x, y, z]

    CameraLanes(const Vec3d& eyePoint, const Vec3d& right, const Vec3d& up, const Vec3d& forward) {
        const Vec3d* axes[3] = {&right, &up, &forward};
        for (int a = 0; a < 3; ++a) {
            eye[a] = _mm512_set1_pd(eyePoint[a]);
            for (int k = 0; k < 3; ++k) {
                axis[a][k] = _mm512_set1_pd((*axes[a])[k]);
            }
        }
    }
};

// toCameraSpace in each lane (the same fused multiply-adds, so the same bits): c[axis] of the
// world points w[axis].
void toCameraEight(const CameraLanes& lanes, const __m256 w[3], __m512d c[3]) {
    __m512d v[3];
    for (int a = 0; a < 3; ++a) {
        v[a] = _mm512_sub_pd(_mm512_maskz_cvtps_pd(0xFF, w[a]), lanes.eye[a]);
    }
    for (int a = 0; a < 3; ++a) {
        const auto& axis = lanes.axis[a];
        c[a] = _mm512_fmadd_pd(v[2], axis[2],
                               _mm512_fmadd_pd(v[1], axis[1], _mm512_mul_pd(v[0], axis[0])));
    }
}

// The permutations that take the 72 floats of eight in-order triangles (9 each: corner k's
// axis a at 9·lane + 3·k + a) apart: for coordinate j = 3·k + a, lanes 0–3 from the 32 floats
// starting at lowStart(j) and lanes 4–7 from those starting at highStart(j), each window two
// unaligned loads (so no gather: the eight triangles are 288 consecutive bytes).
constexpr int lowStart(int j) {
    return j < 5 ? 0 : 4;
}
constexpr int highStart(int j) {
    return j < 5 ? 36 : 40;
}
struct InOrderPermutes {
    alignas(64) int low[9][16];
    alignas(64) int high[9][16];
    constexpr InOrderPermutes() : low{}, high{} {
        for (int j = 0; j < 9; ++j) {
            for (int lane = 0; lane < 8; ++lane) {
                low[j][lane] = lane < 4 ? 9 * lane + j - lowStart(j) : 0;
                high[j][lane] = lane < 4 ? 0 : 9 * lane + j - highStart(j);
            }
        }
    }
};
constexpr InOrderPermutes kInOrderPermutes{};

// The camera-space corners c[corner][axis] of triangles t .. t + 7 of the corner array in
// triangle order (corner k's axis a at 9·t + 3·k + a), transformed as toCameraSpace does (the
// same fused multiply-adds, so the same bits), from plain loads and permutations. Inlined, so the
// corners stay in registers for the outcodes (called once per eight triangles in "transform").
[[gnu::always_inline]] inline void loadCornersInOrder(const float* world, std::uint32_t t,
                                                      const CameraLanes& lanes, __m512d c[3][3]) {
    const float* p = world + 9 * std::size_t(t);
    const __m512 w0a = _mm512_loadu_ps(p), w0b = _mm512_loadu_ps(p + 16);
    const __m512 w4a = _mm512_loadu_ps(p + 4), w4b = _mm512_loadu_ps(p + 20);
    const __m512 w36a = _mm512_loadu_ps(p + 36), w36b = _mm512_loadu_ps(p + 52);
    const __m512 w40a = _mm512_loadu_ps(p + 40), w40b = _mm512_loadu_ps(p + 56);
    for (int k = 0; k < 3; ++k) {
        __m256 w[3];
        for (int a = 0; a < 3; ++a) {
            const int j = 3 * k + a;
            const __m512i low = _mm512_load_si512(kInOrderPermutes.low[j]);
            const __m512i high = _mm512_load_si512(kInOrderPermutes.high[j]);
            const __m512 lo = lowStart(j) == 0 ? _mm512_permutex2var_ps(w0a, low, w0b)
                                               : _mm512_permutex2var_ps(w4a, low, w4b);
            const __m512 hi = highStart(j) == 36 ? _mm512_permutex2var_ps(w36a, high, w36b)
                                                 : _mm512_permutex2var_ps(w40a, high, w40b);
            // The masked extract: GCC 12's cast warns (an undefined upper half).
            w[a] = _mm512_maskz_extractf32x8_ps(0xFF, _mm512_mask_blend_ps(0xF0, lo, hi), 0);
        }
        toCameraEight(lanes, w, c[k]);
    }
}

// loadCornersInOrder for the triangles source[0..count) of the corner array, in any order,
// repeats allowed: the same floats, so the same bits, without the nine gathers (one per coordinate)
// that took them before. Each triangle's first eight floats (corners 0 and 1, corner 2's x and y)
// are one unaligned 256-bit load; two triangles share a 512-bit register, and eight permutations
// transpose the 8 × 8 floats into the eight coordinates' lanes; corner 2's z is inserted one
// float at a time. (No vector load of `source`: its words were just stored one by one, and a
// wide load of narrower stores waits for them to leave the store buffer.)
void loadCornersOf(const float* world, const std::uint32_t* source, int count,
                   const CameraLanes& lanes, __m512d c[3][3]) {
    const float* p[8]; // lanes beyond `count` repeat the last triangle (computed, not written)
    for (int l = 0; l < 8; ++l) {
        std::size_t s = source[std::min(l, count - 1)];
        asm("" : "+r"(s)); // one word at a time: GCC would gather them (see above)
        p[l] = world + 9 * s;
    }
    __m512 pairs[4]; // triangles 2m (floats 0..7) and 2m + 1 (floats 8..15)
    for (int m = 0; m < 4; ++m) {
        const __m256 low = _mm256_loadu_ps(p[2 * m]);
        const __m256 high = _mm256_loadu_ps(p[2 * m + 1]);
        // Masked broadcasts: GCC 12's insert and zero-extension warn (an undefined operand).
        pairs[m] =
            _mm512_mask_broadcast_f32x8(_mm512_maskz_broadcast_f32x8(0x00FF, low), 0xFF00, high);
    }
    // Stage 1: quad[q] holds coordinates 4·(q % 2) .. 4·(q % 2) + 3 of triangles
    // 4·(q / 2) .. 4·(q / 2) + 3, word 4·j + i for coordinate j and triangle i of the four.
    // Stage 2: columns[p] holds coordinate 2p (words 0..7) and 2p + 1 (words 8..15) of all
    // eight triangles.
    alignas(64) static constexpr std::int32_t kQuad[2][16] = {
        {0, 8, 16, 24, 1, 9, 17, 25, 2, 10, 18, 26, 3, 11, 19, 27},
        {4, 12, 20, 28, 5, 13, 21, 29, 6, 14, 22, 30, 7, 15, 23, 31}};
    alignas(64) static constexpr std::int32_t kColumns[2][16] = {
        {0, 1, 2, 3, 16, 17, 18, 19, 4, 5, 6, 7, 20, 21, 22, 23},
        {8, 9, 10, 11, 24, 25, 26, 27, 12, 13, 14, 15, 28, 29, 30, 31}};
    __m512 quad[4];
    for (int q = 0; q < 4; ++q) {
        const __m512i index = _mm512_load_si512(kQuad[q % 2]);
        quad[q] = _mm512_permutex2var_ps(pairs[2 * (q / 2)], index, pairs[2 * (q / 2) + 1]);
    }
    __m256 w[9];
    for (int p = 0; p < 4; ++p) {
        const __m512i index = _mm512_load_si512(kColumns[p % 2]);
        const __m512 both = _mm512_permutex2var_ps(quad[p / 2], index, quad[p / 2 + 2]);
        // The masked extracts: GCC 12's cast warns (an undefined upper half).
        w[2 * p] = _mm512_maskz_extractf32x8_ps(0xFF, both, 0);
        w[2 * p + 1] = _mm512_maskz_extractf32x8_ps(0xFF, both, 1);
    }
    w[8] = _mm256_setr_ps(p[0][8], p[1][8], p[2][8], p[3][8], p[4][8], p[5][8], p[6][8], p[7][8]);
    for (int k = 0; k < 3; ++k) {
        toCameraEight(lanes, &w[3 * k], c[k]);
    }
}

// planeOf in each lane: n = (c1 − c0) × (c2 − c0), returns d = n·c0.
__m512d planeOfEight(const __m512d c[3][3], __m512d n[3]) {
    __m512d e1[3], e2[3];
    for (int a = 0; a < 3; ++a) {
        e1[a] = _mm512_sub_pd(c[1][a], c[0][a]);
        e2[a] = _mm512_sub_pd(c[2][a], c[0][a]);
    }
    n[0] = _mm512_fmsub_pd(e1[1], e2[2], _mm512_mul_pd(e1[2], e2[1]));
    n[1] = _mm512_fmsub_pd(e1[2], e2[0], _mm512_mul_pd(e1[0], e2[2]));
    n[2] = _mm512_fmsub_pd(e1[0], e2[1], _mm512_mul_pd(e1[1], e2[0]));
    return _mm512_fmadd_pd(n[2], c[0][2],
                           _mm512_fmadd_pd(n[1], c[0][1], _mm512_mul_pd(n[0], c[0][0])));
}

} // namespace
#endif

std::uint32_t PolygonPipeline::classifySimd(Chunk& chunk, std::uint32_t begin,
                                            std::uint32_t end) const {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
    // Eight triangles at a time, the very operations of the scalar loop below in each lane
    // (toCameraSpace, planeDistance and planeOf: the same fused multiply-adds, so the same
    // bits and the same decisions); the kept ones are then listed in order.
    const __m512d zero = _mm512_setzero_pd();
    const __m512d near = _mm512_set1_pd(m_near);
    const __m512d sideX = _mm512_set1_pd(m_sideX), sideY = _mm512_set1_pd(m_sideY);
    const __m512d largest = _mm512_set1_pd(std::numeric_limits<double>::max());
    const CameraLanes lanes(m_eye, m_right, m_up, m_forward);
    const auto* world = reinterpret_cast<const float*>(cornersInOrder());
    static_assert(sizeof(Vec3f) == 3 * sizeof(float));
    // The kept entries are written through `entry` into room made once for the whole range
    // (KeptTriangle does not zero itself), eight at a time, and the list cut to what was
    // written at the end: no capacity check per batch, no loop whose length (the kept lanes)
    // the branch predictor must guess for a soup.
    static_assert(sizeof(KeptTriangle) == 3 * sizeof(std::uint32_t));
    const std::size_t listed = chunk.kept.size();
    chunk.kept.resize(listed + (end - begin) + 8);
    KeptTriangle* entry = chunk.kept.data() + listed;
    // Eight entries {source, kUnclipped, 3} as 24 words: word 3i the i-th compressed source,
    // 3i + 1 and 3i + 2 the constants (from the second operand's words 0 and 1).
    alignas(64) static constexpr std::int32_t kEntryWords[24] = {
        0, 16, 17, 1, 16, 17, 2, 16, 17, 3, 16, 17, 4, 16, 17, 5, 16, 17, 6, 16, 17, 7, 16, 17};
    const __m512i entryLow = _mm512_load_si512(kEntryWords);
    const __m512i entryHigh = _mm512_loadu_si512(kEntryWords + 8); // words 8..23 (upper 8 used)
    const __m512i entryConstants =
        _mm512_setr_epi32(int(kUnclipped), 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
    const __m512i laneIndex = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 0, 0, 0, 0, 0, 0, 0);
    std::size_t wholly = 0; // wholly inside triangles listed (each emits one)
    std::uint32_t t = begin;
    for (; t + 8 <= end; t += 8) {
        __m512d c[3][3]; // [corner][x, y, z]
        loadCornersInOrder(world, t, lanes, c);
        // Outcodes: inside every plane (the least of the fifteen distances ≥ 0), or outside
        // one (the least over the planes of the greatest of its three distances < 0). Minima
        // and maxima in the vector registers in place of fifteen compares whose masks GCC
        // combined through general registers and the stack. The same decisions where a lane
        // is kept: there every distance is finite (a NaN or infinite camera coordinate makes
        // planeOf's d NaN or infinite, which drops the lane below whatever its outcodes), and
        // for finite values d ≥ 0 for all three corners exactly when their least is ≥ 0, and
        // d < 0 for all three exactly when their greatest is < 0 (±0 compare equal either way).
        __m512d least = zero, leastGreatest = zero;
        for (int plane = 0; plane < 5; ++plane) {
            __m512d distance[3];
            for (int k = 0; k < 3; ++k) {
                const __m512d x = c[k][0], y = c[k][1], z = c[k][2];
                __m512d d;
                switch (plane) {
                case 0:
                    d = _mm512_sub_pd(z, near);
                    break;
                case 1:
                    d = _mm512_fmadd_pd(sideX, z, x);
                    break;
                case 2:
                    d = _mm512_fmsub_pd(sideX, z, x);
                    break;
                case 3:
                    d = _mm512_fmadd_pd(sideY, z, y);
                    break;
                default:
                    d = _mm512_fmsub_pd(sideY, z, y);
                    break;
                }
                distance[k] = d;
            }
            const __m512d low = _mm512_maskz_min_pd(
                0xFF, _mm512_maskz_min_pd(0xFF, distance[0], distance[1]), distance[2]);
            const __m512d high = _mm512_maskz_max_pd(
                0xFF, _mm512_maskz_max_pd(0xFF, distance[0], distance[1]), distance[2]);
            least = plane == 0 ? low : _mm512_maskz_min_pd(0xFF, least, low);
            leastGreatest = plane == 0 ? high : _mm512_maskz_min_pd(0xFF, leastGreatest, high);
        }
        const __mmask8 inside = _mm512_cmp_pd_mask(least, zero, _CMP_GE_OQ);
        const __mmask8 outside = _mm512_cmp_pd_mask(leastGreatest, zero, _CMP_LT_OQ);
        // planeOf and throughEye.
        __m512d n[3];
        const __m512d d = planeOfEight(c, n);
        const __m512d size = _mm512_abs_pd(d);
        const __mmask8 facing = _mm512_cmp_pd_mask(size, zero, _CMP_GT_OQ) &
                                _mm512_cmp_pd_mask(size, largest, _CMP_LE_OQ);
        unsigned kept = unsigned(facing & __mmask8(~outside));
        // The straddling triangles' corners, kept for "clip" and "project" (see classifyChunk).
        alignas(64) double straddling[3][3][8];
        if ((kept & ~unsigned(inside)) != 0) {
            for (int k = 0; k < 3; ++k) {
                for (int a = 0; a < 3; ++a) {
                    _mm512_store_pd(straddling[k][a], c[k][a]);
                }
            }
        }
        if ((kept & ~unsigned(inside)) == 0) {
            // Every kept lane wholly inside (nearly every batch of a mesh in view, most of a
            // soup's): the kept sources compressed to the front, spread into eight entries and
            // stored whole; the entry pointer moves by the kept count (the rest is overwritten
            // or cut off), as keep() would one by one.
            const __m512i sources = _mm512_maskz_compress_epi32(
                __mmask16(kept), _mm512_add_epi32(_mm512_set1_epi32(int(t)), laneIndex));
            auto* words = reinterpret_cast<std::int32_t*>(entry);
            _mm512_storeu_si512(words,
                                _mm512_permutex2var_epi32(sources, entryLow, entryConstants));
            _mm512_mask_storeu_epi32(words + 8, __mmask16(0xFF00),
                                     _mm512_permutex2var_epi32(sources, entryHigh, entryConstants));
            const auto n = std::size_t(std::popcount(kept));
            entry += n;
            wholly += n;
            continue;
        }
        while (kept != 0) {
            const int lane = std::countr_zero(kept);
            kept &= kept - 1;
            const auto at = std::uint32_t(entry - chunk.kept.data());
            if (((inside >> lane) & 1) != 0) {
                *entry++ = {t + std::uint32_t(lane), kUnclipped, 3};
                ++wholly;
                continue;
            }
            chunk.pending.push_back(at); // as keep(chunk, t + lane, false)
            *entry++ = {t + std::uint32_t(lane), kPending, 0};
            for (int k = 0; k < 3; ++k) {
                chunk.vertices.emplace_back(straddling[k][0][lane], straddling[k][1][lane],
                                            straddling[k][2][lane]);
            }
        }
    }
    chunk.kept.resize(std::size_t(entry - chunk.kept.data()));
    chunk.triangles += wholly;
    return t;
#else
    (void)chunk;
    (void)end;
    return begin;
#endif
}

void PolygonPipeline::classifyChunk(Chunk& chunk, std::uint32_t begin, std::uint32_t end) const {
    chunk.kept.clear();
    chunk.pending.clear();
    chunk.vertices.clear();
    chunk.triangles = 0;
    for (std::uint32_t t = m_simd ? classifySimd(chunk, begin, end) : begin; t < end; ++t) {
        Vec3d c[3];
        corners(t, c);
        // Outcodes: most triangles are wholly inside or wholly outside one plane.
        bool inside = true, outside = false;
        for (int k = 0; k < 5 && !outside; ++k) {
            int in = 0;
            for (const Vec3d& p : c) {
                in += planeDistance(k, p, m_near, m_sideX, m_sideY) >= 0 ? 1 : 0;
            }
            outside = in == 0;
            inside = inside && in == 3;
        }
        if (outside) {
            continue;
        }
        Vec3d n;
        if (throughEye(planeOf(c, n))) {
            continue; // the plane passes through the eye: edge-on, no area on screen
        }
        keep(chunk, t, inside);
        if (!inside) {
            // A straddling triangle's camera-space corners, while they are at hand: "clip" and
            // "project" read them here (3 per pending triangle, in order, before the clipped
            // polygons) instead of loading and transforming its world corners twice more.
            chunk.vertices.insert(chunk.vertices.end(), c, c + 3);
        }
    }
}

void PolygonPipeline::clipChunk(Chunk& chunk) const {
    for (std::size_t j = 0; j < chunk.pending.size(); ++j) {
        KeptTriangle& kept = chunk.kept[chunk.pending[j]];
        // Its corners from "transform" (copied: the polygons below are appended to the array).
        Vec3d c[3];
        std::copy_n(&chunk.vertices[3 * j], 3, c);
        // Sutherland–Hodgman (#18) against each plane in turn; each plane adds at most one
        // vertex, so 3 + 5 is room enough (no heap).
        std::array<Vec3d, 8> bufferA, bufferB;
        Vec3d* polygon = bufferA.data();
        Vec3d* next = bufferB.data();
        std::size_t size = 3;
        std::copy(c, c + 3, polygon);
        for (int plane = 0; plane < 5 && size > 0; ++plane) {
            // Each vertex's distance once (the edge loop below reads it twice); a plane the
            // whole polygon is inside leaves it as it is (the loop would copy it unchanged, in
            // order): a straddling triangle crosses one or two of the five planes, mostly.
            std::array<double, 8> distance;
            bool allInside = true;
            for (std::size_t i = 0; i < size; ++i) {
                distance[i] = planeDistance(plane, polygon[i], m_near, m_sideX, m_sideY);
                allInside = allInside && distance[i] >= 0;
            }
            if (allInside) {
                continue;
            }
            std::size_t out = 0;
            for (std::size_t i = 0; i < size; ++i) {
                const std::size_t n = i + 1 == size ? 0 : i + 1;
                const Vec3d& p = polygon[i];
                const Vec3d& q = polygon[n];
                const double dp = distance[i], dq = distance[n];
                if (dp >= 0) {
                    next[out++] = p;
                }
                if ((dp >= 0) != (dq >= 0)) {
                    // From the endpoints in a fixed order, so the neighbour sharing this edge
                    // computes the very same point.
                    const bool pFirst = lexicographicLess(p, q);
                    const Vec3d& a = pFirst ? p : q;
                    const Vec3d& b = pFirst ? q : p;
                    const double da = pFirst ? dp : dq, db = pFirst ? dq : dp;
                    next[out++] = a + (da / (da - db)) * (b - a);
                }
            }
            std::swap(polygon, next);
            size = out;
        }
        if (size < 3) {
            kept.count = 0; // nothing left: emits no triangle
            continue;
        }
        kept.first = std::uint32_t(chunk.vertices.size());
        kept.count = std::uint32_t(size);
        chunk.vertices.insert(chunk.vertices.end(), polygon, polygon + size);
        chunk.triangles += size - 2;
    }
}

void PolygonPipeline::projectChunk(const Chunk& chunk, ProjectedSink* sink) {
    // Where the triangles are not stored (setStoreTriangles), they are made in a window on the
    // stack, which the sink empties whenever fewer than 8 places (one batch, or the fan of one
    // clipped triangle: at most 6) are left: triangle `windowStart` of the chunk is base[0].
    constexpr std::ptrdiff_t kWindow = 64;
    ProjectedTriangle window[kWindow + 8];
    ProjectedTriangle* const base = m_store ? m_projected.data() + chunk.offset : window;
    std::size_t windowStart = 0;
    ProjectedTriangle* out = base;
    std::uint32_t* source = m_sources.data() + chunk.offset;
    // The sink gets a batch's lanes where it takes them, the triangles before it (from `given`
    // on) first, so each triangle goes to it once.
    std::size_t given = 0;
    const auto giveUpTo = [&](std::size_t end) {
        if (sink && end > given) {
            sink->chunk(base + (given - windowStart), chunk.offset + given, end - given);
        }
        given = end;
    };
    const auto makeRoom = [&] {
        if (!m_store && out - base > kWindow) {
            const std::size_t at = windowStart + std::size_t(out - base);
            giveUpTo(at);
            windowStart = at;
            out = base;
        }
    };
    // The film offset (Camera::setFilmOffset) moves the raster origin by −offset.
    const double halfW = 0.5 * m_width - m_filmShift.x, halfH = 0.5 * m_height - m_filmShift.y;
    // Camera::cameraToRaster with one division: X = x·(W/2)/(z·tan·aspect) + W/2,
    // Y = H/2 − y·(H/2)/(z·tan), each with one fused multiply-add (as projectRows).
    const auto toRaster = [&](const Vec3d& p) {
        const double inverse = 1.0 / p.z;
        return Vec3d(std::fma(p.x * inverse, m_toRasterX, halfW),
                     std::fma(-(p.y * inverse), m_toRasterY, halfH), p.z);
    };
    // `straddling`: a clipped triangle's corners kept by "transform"; null for a wholly inside
    // one, whose corners are computed here.
    const auto project = [&](const KeptTriangle& kept, const Vec3d* straddling) {
        makeRoom();
        const std::uint32_t t = kept.source;
        const TriangleTag tag = m_tags[t];
        Vec3d c[3];
        if (straddling != nullptr) {
            std::copy_n(straddling, 3, c);
        } else {
            corners(t, c);
        }
        // The plane n·P = d of the whole source triangle, in camera space; with
        // P = z·(x', y', 1) it gives 1/z = (n.x·x' + n.y·y' + n.z) / d, affine in (x, y).
        Vec3d n;
        const double inverseD = 1.0 / planeOf(c, n); // finite: "transform" dropped d = 0
        InverseDepthPlane plane;
        plane.a = n.x * m_film.kx * inverseD;
        plane.b = n.y * m_film.ky * inverseD;
        plane.c = (std::fma(n.x, m_film.ox, n.y * m_film.oy) + n.z) * inverseD;
        const auto emit = [&](const Vec3d& r0, const Vec3d& r1, const Vec3d& r2) {
            out->raster[0] = r0;
            out->raster[1] = r1;
            out->raster[2] = r2;
            out->invZ = plane;
            out->source = t;
            out->objectId = tag.objectId;
            out->material = tag.material;
            ++out;
            *source++ = t;
        };
        if (kept.first == kUnclipped) {
            emit(toRaster(c[0]), toRaster(c[1]), toRaster(c[2]));
            return;
        }
        // Fan-triangulated from the first vertex.
        const Vec3d* v = &chunk.vertices[kept.first];
        const Vec3d r0 = toRaster(v[0]);
        Vec3d previous = toRaster(v[1]);
        for (std::uint32_t k = 2; k < kept.count; ++k) {
            const Vec3d current = toRaster(v[k]);
            emit(r0, previous, current);
            previous = current;
        }
    };
    // Runs of wholly inside triangles go through projectRows, eight at a time, and what is
    // left of a run before a clipped triangle (so the order stays) too where it is three or
    // more (the lanes beyond it not written); the rest one at a time.
    // A batch's sources are collected where they go, at `source` in sources() (each of its
    // triangles emits one, in order): no copy after, and no wide load (memmove) of words just
    // stored one by one, which waits for them to leave the store buffer. The one-at-a-time
    // path writes the same words there again.
    const KeptTriangle* batchKept[8];
    int pending = 0;
    alignas(64) double lanes[12][8];
    const auto eight = [&](int count) {
        makeRoom();
        const std::uint32_t* const batch = source;
        if (!projectRows(batch, count, lanes)) {
            return false;
        }
        const std::size_t at = windowStart + std::size_t(out - base);
        if (!m_store && sink) {
            // Offered as rows before they are written out: where the sink takes them, the
            // window's triangles before the batch go to it first and the window starts anew
            // after the batch.
            int materials[8];
            for (int l = 0; l < count; ++l) {
                materials[l] = m_tags[batch[l]].material;
            }
            if (sink->laneRows(chunk.offset + at, count, lanes, batch, materials)) {
                giveUpTo(at);
                given = at + std::size_t(count);
                windowStart = given;
                out = base;
                source += count;
                pending = 0;
                return true;
            }
        }
        writeLanes(batch, count, lanes, out);
        if (sink && sink->lanes(out, chunk.offset + at, count, lanes)) {
            giveUpTo(at);
            given = at + std::size_t(count);
        }
        out += count;
        source += count;
        pending = 0;
        return true;
    };
    const auto flush = [&] {
        if (pending >= kFewestInBatch && eight(pending)) {
            return;
        }
        for (int i = 0; i < pending; ++i) {
            project(*batchKept[i], nullptr);
        }
        pending = 0;
    };
    // The world corners are read again here, long after "transform" read them (every chunk
    // was classified since): out of cache for a large scene, and the gathers wait on them. The
    // kept triangles a few ahead are known, so their corners are asked for early: the 36 bytes
    // of the corner array (two cache lines at most), or the three vertices through the index.
    const bool prefetch = m_corners != Corners::kCameraArray;
    const float* world = reinterpret_cast<const float*>(m_worldPositions.data());
    const float* inOrder = reinterpret_cast<const float*>(cornersInOrder());
    const std::uint32_t* index = m_triangleIndex.data();
    const std::size_t keptCount = chunk.kept.size();
    std::size_t straddlers = 0; // pending triangles seen: their corners lead chunk.vertices
    for (std::size_t i = 0; i < keptCount; ++i) {
        const KeptTriangle& kept = chunk.kept[i];
        if (prefetch && i + kPrefetchAhead < keptCount) {
            const std::size_t ahead = chunk.kept[i + kPrefetchAhead].source;
            if (m_corners == Corners::kCornerArray) {
                __builtin_prefetch(inOrder + 9 * ahead);
                __builtin_prefetch(inOrder + 9 * ahead + 8);
            } else {
                for (int k = 0; k < 3; ++k) {
                    __builtin_prefetch(world + 3 * std::size_t(index[3 * ahead + std::size_t(k)]));
                }
            }
        }
        if (kept.first != kUnclipped) {
            const Vec3d* straddling = &chunk.vertices[3 * straddlers++];
            if (kept.count == 0) {
                continue; // clipped away
            }
            flush();
            project(kept, straddling);
            continue;
        }
        if (!m_simd) {
            flush();
            project(kept, nullptr);
            continue;
        }
        source[pending] = kept.source;
        batchKept[pending++] = &kept;
        if (pending == 8 && !eight(8)) {
            flush();
        }
    }
    flush();
    giveUpTo(chunk.triangles);
}

bool PolygonPipeline::projectRows(const std::uint32_t* source, int count, double (*rows)[8]) const {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
    const CameraLanes lanes(m_eye, m_right, m_up, m_forward);
    __m512d c[3][3];
    const auto* world = reinterpret_cast<const float*>(cornersInOrder());
    if (count == 8 && source[7] == source[0] + 7) {
        // Eight consecutive triangles (a mesh in view, a run of a soup): 288 consecutive bytes.
        loadCornersInOrder(world, source[0], lanes, c);
    } else {
        loadCornersOf(world, source, count, lanes, c);
    }
    __m512d n[3];
    const __m512d one = _mm512_set1_pd(1.0);
    const __m512d inverseD = _mm512_div_pd(one, planeOfEight(c, n));
    // The lanes' values (into the caller's 64-byte aligned rows), then written triangle by
    // triangle: [corner][x, y, z], then a, b, c.
    double(*const v)[8] = rows;
    _mm512_store_pd(v[9], _mm512_mul_pd(_mm512_mul_pd(n[0], _mm512_set1_pd(m_film.kx)), inverseD));
    _mm512_store_pd(v[10], _mm512_mul_pd(_mm512_mul_pd(n[1], _mm512_set1_pd(m_film.ky)), inverseD));
    _mm512_store_pd(
        v[11],
        _mm512_mul_pd(_mm512_add_pd(_mm512_fmadd_pd(n[0], _mm512_set1_pd(m_film.ox),
                                                    _mm512_mul_pd(n[1], _mm512_set1_pd(m_film.oy))),
                                    n[2]),
                      inverseD));
    const __m512d halfW = _mm512_set1_pd(0.5 * m_width - m_filmShift.x);
    const __m512d halfH = _mm512_set1_pd(0.5 * m_height - m_filmShift.y);
    const __m512d toX = _mm512_set1_pd(m_toRasterX), toY = _mm512_set1_pd(m_toRasterY);
    for (int k = 0; k < 3; ++k) {
        const __m512d inverse = _mm512_div_pd(one, c[k][2]);
        _mm512_store_pd(v[3 * k], _mm512_fmadd_pd(_mm512_mul_pd(c[k][0], inverse), toX, halfW));
        _mm512_store_pd(v[3 * k + 1],
                        _mm512_fnmadd_pd(_mm512_mul_pd(c[k][1], inverse), toY, halfH));
        _mm512_store_pd(v[3 * k + 2], c[k][2]);
    }
    return true;
#else
    (void)source;
    (void)count;
    (void)rows;
    return false;
#endif
}

void PolygonPipeline::writeLanes(const std::uint32_t* source, int count, const double (*rows)[8],
                                 ProjectedTriangle* out) const {
    const double(*const v)[8] = rows;
    for (int lane = 0; lane < count; ++lane) {
        ProjectedTriangle& p = out[lane];
        for (int k = 0; k < 3; ++k) {
            p.raster[k] = Vec3d(v[3 * k][lane], v[3 * k + 1][lane], v[3 * k + 2][lane]);
        }
        p.invZ = {v[9][lane], v[10][lane], v[11][lane]};
        const TriangleTag tag = m_tags[source[lane]];
        p.source = source[lane];
        p.objectId = tag.objectId;
        p.material = tag.material;
    }
}

void PolygonPipeline::setThreads(int threads) {
    const int n = threads > 0 ? threads : tbb::info::default_concurrency();
    m_arena = n > 1 ? std::make_unique<tbb::task_arena>(n) : nullptr;
}

void PolygonPipeline::run(const Camera& camera, FrameStats& stats, ProjectedSink* sink) {
    m_film = FilmMapping(camera);
    m_width = camera.width();
    m_height = camera.height();
    m_filmShift = camera.filmOffset();
    // tan(fov/2)·aspect and tan(fov/2): the film mapping without its offset terms.
    const double tanX = -(m_film.ox - m_film.kx * m_filmShift.x);
    const double tanY = m_film.oy - m_film.ky * m_filmShift.y;
    m_sideX = tanX * (1.0 + 2.0 / m_width);  // raster x in [−1, W + 1] (less the film offset)
    m_sideY = tanY * (1.0 + 2.0 / m_height); // raster y in [−1, H + 1]
    m_eye = camera.eye();
    m_right = camera.right();
    m_up = camera.up();
    m_forward = camera.forward();
    m_toRasterX = 0.5 * m_width / tanX;
    m_toRasterY = 0.5 * m_height / tanY;
    const auto triangleCount = std::uint32_t(m_triangles.size());
    stats.addCount("polygons in", triangleCount);
    const std::size_t chunks = (triangleCount + kChunkTriangles - 1) / kChunkTriangles;
    {
        StageTimer timer(stats, "transform");
        // The scalar stages of a mesh read its vertices transformed once each; the SIMD stages
        // (and their scalar tails) the corner array, transformed where used.
        m_corners = m_simd && kSimdStages ? Corners::kCornerArray
                    : m_sharedVertices    ? Corners::kCameraArray
                                          : Corners::kIndexed;
        if (m_corners == Corners::kCameraArray) {
            const std::size_t vertices = m_worldPositions.size();
            m_cameraPositions.resize(vertices);
            constexpr std::size_t kChunkVertices = 8192;
            parallelFor((vertices + kChunkVertices - 1) / kChunkVertices, [&](std::size_t c) {
                const std::size_t end = std::min(vertices, (c + 1) * kChunkVertices);
                for (std::size_t i = c * kChunkVertices; i < end; ++i) {
                    m_cameraPositions[i] =
                        toCameraSpace(m_worldPositions[i], m_eye, m_right, m_up, m_forward);
                }
            });
        }
        m_chunks.resize(chunks);
        parallelFor(chunks, [&](std::size_t c) {
            const auto begin = std::uint32_t(c * kChunkTriangles);
            classifyChunk(m_chunks[c], begin, std::min(triangleCount, begin + kChunkTriangles));
        });
    }
    {
        StageTimer timer(stats, "clip");
        // Nothing straddles (a mesh in view): no parallel loop to start.
        const bool straddling = std::any_of(m_chunks.begin(), m_chunks.end(),
                                            [](const Chunk& c) { return !c.pending.empty(); });
        if (straddling) {
            parallelFor(chunks, [&](std::size_t c) {
                if (!m_chunks[c].pending.empty()) {
                    clipChunk(m_chunks[c]);
                }
            });
        }
    }
    {
        StageTimer timer(stats, "project");
        // Each chunk's place in the output: a prefix sum of the counts, so the order is the
        // serial one whatever the threads.
        std::size_t total = 0;
        for (Chunk& chunk : m_chunks) {
            chunk.offset = total;
            total += chunk.triangles;
        }
        if (m_store) {
            // Room for a frame where every triangle passes unclipped, made once, so later
            // frames do not grow the array step by step.
            if (m_projected.capacity() < total) {
                m_projected.reserve(std::max(total, m_triangles.size()));
            }
            m_projected.resize(total);
        } else {
            m_projected.clear();
        }
        m_sources.resize(total);
        if (sink) {
            sink->begin(total);
        }
        parallelFor(chunks, [&](std::size_t c) { projectChunk(m_chunks[c], sink); });
    }
    stats.addCount("polygons after clip", m_sources.size());
}

std::uint64_t PolygonPipeline::frameBytes() const {
    std::uint64_t chunks = m_chunks.capacity() * sizeof(Chunk);
    for (const Chunk& chunk : m_chunks) {
        chunks += chunk.vertices.capacity() * sizeof(Vec3d) +
                  chunk.kept.capacity() * sizeof(KeptTriangle) +
                  chunk.pending.capacity() * sizeof(std::uint32_t);
    }
    return m_cameraPositions.capacity() * sizeof(Vec3d) + chunks +
           m_projected.capacity() * sizeof(ProjectedTriangle);
}

} // namespace sightline
