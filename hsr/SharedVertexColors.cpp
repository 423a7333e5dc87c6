// Gouraud's vertex colours lit once per vertex: see SharedVertexColors.h.
#include "hsr/SharedVertexColors.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <new>
#include <unordered_map>

namespace sightline {

namespace {

// A corner's identity: the bits of its position and normal, and its material.
struct CornerKey {
    std::uint32_t bits[7];
    bool operator==(const CornerKey& o) const {
        return std::memcmp(bits, o.bits, sizeof bits) == 0;
    }
};

struct CornerHash {
    std::size_t operator()(const CornerKey& k) const {
        std::uint64_t h = 0x9E3779B97F4A7C15ull;
        for (std::uint32_t b : k.bits) {
            h = (h ^ b) * 0xFF51AFD7ED558CCDull;
            h ^= h >> 32;
        }
        return std::size_t(h);
    }
};

CornerKey cornerKey(const SceneTriangle& t, int k) {
    CornerKey key;
    std::memcpy(key.bits, &t.position[k], 12);
    std::memcpy(key.bits + 3, &t.normal[k], 12);
    std::memcpy(key.bits + 6, &t.material, 4);
    return key;
}

// The corners seen before sharing is judged: a scene whose first corners are mostly distinct
// (a soup) is not mapped at all.
constexpr std::size_t kProbeCorners = 12288;

} // namespace

void SharedVertexColors::prepare(const std::vector<SceneTriangle>& triangles,
                                 const SceneShading& shading, bool enabled) {
    m_lights = shading.lights().size();
    m_corner.clear();
    m_position.clear();
    m_records.clear();
    if (!enabled || m_lights > kMaxLights || triangles.empty()) {
        return;
    }
    std::unordered_map<CornerKey, std::uint32_t, CornerHash> vertices;
    std::vector<std::uint32_t> corner(3 * triangles.size(), kNoVertex);
    std::vector<Vec3f> normals;
    std::vector<int> materials;
    std::size_t seen = 0;
    bool probed = false;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const SceneTriangle& tri = triangles[t];
        const ShadingMaterial& m = shading.materials()[std::size_t(tri.material)];
        // No face normal: the geometric normal falls back to the view direction, per corner.
        if (m.checker || normalizedOr(tri.faceNormal, Vec3f(0)) == Vec3f(0)) {
            continue;
        }
        for (int k = 0; k < 3; ++k) {
            // The checker takes the geometric normal, a zero normal the geometric one: per
            // corner.
            const Vec3f unit = normalizedOr(tri.normal[k], Vec3f(0));
            if (unit == Vec3f(0)) {
                continue;
            }
            ++seen;
            const auto [at, added] =
                vertices.try_emplace(cornerKey(tri, k), std::uint32_t(m_position.size()));
            if (added) {
                m_position.push_back(tri.position[k]);
                normals.push_back(unit);
                materials.push_back(tri.material);
            }
            corner[3 * t + std::size_t(k)] = at->second;
        }
        if (!probed && seen >= kProbeCorners) {
            probed = true;
            if (2 * m_position.size() > seen) {
                break; // mostly distinct: nothing to share
            }
        }
    }
    // Sharing pays where a vertex has two corners or more on average.
    if (2 * m_position.size() > seen) {
        m_position.clear();
        return;
    }
    m_corner = std::move(corner);
    const std::size_t count = m_position.size();
    static_assert(sizeof(VertexFrame) % sizeof(float) == 0 && alignof(VertexFrame) == 4);
    static_assert(std::atomic<std::uint32_t>::is_always_lock_free);
    m_stride = sizeof(VertexFrame) / sizeof(float) + 9 * m_lights;
    m_records.assign(count * m_stride, 0.0f);
    for (std::uint32_t v = 0; v < count; ++v) {
        VertexFrame& f = *new (m_records.data() + std::size_t(v) * m_stride) VertexFrame;
        f.normal = normals[v];
        f.material = materials[v];
        f.position = m_position[v];
    }
    m_marked.assign(count, 0);
    m_lazyFrame = 0;
}

std::uint64_t SharedVertexColors::bytes() const {
    return m_corner.capacity() * sizeof(std::uint32_t) + m_position.capacity() * sizeof(Vec3f) +
           m_marked.capacity() + m_records.capacity() * sizeof(float);
}

void SharedVertexColors::beginFrame() {
    std::fill(m_marked.begin(), m_marked.end(), 0);
}

void SharedVertexColors::mark(std::uint32_t triangle) {
    for (std::size_t k = 0; k < 3; ++k) {
        const std::uint32_t v = m_corner[3 * std::size_t(triangle) + k];
        if (v != kNoVertex) {
            // Several triangles may mark one vertex: the same value, atomically.
            std::atomic_ref<std::uint8_t>(m_marked[v]).store(1, std::memory_order_relaxed);
        }
    }
}

std::size_t SharedVertexColors::light(std::uint32_t begin, std::uint32_t end, const Vec3d& eye,
                                      const SceneShading& shading) {
    std::size_t lit = 0;
    for (std::uint32_t v = begin; v < end; ++v) {
        if (m_marked[v] == 0) {
            continue;
        }
        ++lit;
        lightVertex(frame(v), eye, shading);
    }
    return lit;
}

void SharedVertexColors::lightVertex(VertexFrame& f, const Vec3d& eye,
                                     const SceneShading& shading) {
    const std::vector<ShadingLight>& lights = shading.lights();
    Vec3f* toLight = reinterpret_cast<Vec3f*>(&f + 1);
    Vec3f* local = toLight + m_lights;
    // The per-corner path's operations: ShadingPass::shadeVertices and illuminate.
    const Vec3d p(f.position);
    const Vec3f pf(p);
    Vec3f dir = normalizedOr(Vec3f(p - eye), Vec3f(0)); // zero: the fallback, per corner
    for (std::size_t l = 0; l < m_lights && dir != Vec3f(0); ++l) {
        toLight[l] = normalizedOr(lights[l].position - pf, Vec3f(0));
        if (toLight[l] == Vec3f(0)) {
            dir = Vec3f(0); // p at the light: the fallback takes the geometric normal
        }
    }
    f.dir = dir;
    if (dir == Vec3f(0)) {
        return;
    }
    const ShadingMaterial& m = shading.materials()[std::size_t(f.material)];
    const Vec3f view = -dir;
    std::uint32_t kept = 0;
    for (std::size_t side = 0; side < 2; ++side) {
        const Vec3f normal = side == 0 ? f.normal : -f.normal;
        for (std::size_t l = 0; l < m_lights; ++l) {
            // The geometric normal's test is the corner's: here n·L > 0 twice.
            const std::optional<Vec3f> term =
                localTerm(m, m.color, normal, normal, toLight[l], view);
            if (term) {
                kept |= std::uint32_t(1) << (16 * side + l);
                local[side * m_lights + l] = *term;
            }
        }
    }
    f.kept = kept;
}

void SharedVertexColors::beginLazyFrame() {
    // Stamps 2f + 1 (being lit) and 2f + 2 (lit) for frame f ≥ 1; 0 never matches. Before they
    // would wrap, every stamp is cleared (once in 2^31 frames).
    if (m_lazyFrame >= 0x7FFFFFFEu) {
        for (std::uint32_t v = 0; v < m_position.size(); ++v) {
            frame(v).stamp.store(0, std::memory_order_relaxed);
        }
        m_lazyFrame = 0;
    }
    ++m_lazyFrame;
}

void SharedVertexColors::ensureLit(VertexFrame& f, const Vec3d& eye, const SceneShading& shading,
                                   std::uint64_t& lit) {
    // The first corner of the frame to reach the vertex claims it (busy), lights it and
    // publishes it (done, release); a corner that finds it busy waits for done, which follows
    // without any other wait of the claimer's, so the spin cannot deadlock.
    const std::uint32_t busy = 2 * m_lazyFrame + 1, done = busy + 1;
    std::uint32_t seen = f.stamp.load(std::memory_order_acquire);
    if (seen == done) {
        return;
    }
    if (seen != busy && f.stamp.compare_exchange_strong(seen, busy, std::memory_order_acquire)) {
        lightVertex(f, eye, shading);
        f.stamp.store(done, std::memory_order_release);
        ++lit;
        return;
    }
    while (f.stamp.load(std::memory_order_acquire) != done) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
    }
}

void SharedVertexColors::lightCorners(std::uint32_t t, const Vec3d& eye,
                                      const SceneShading& shading, std::uint64_t& lit) {
    for (std::size_t k = 0; k < 3; ++k) {
        const std::uint32_t v = m_corner[3 * std::size_t(t) + k];
        if (v != kNoVertex) {
            ensureLit(frame(v), eye, shading, lit);
        }
    }
}

bool SharedVertexColors::cornerColor(std::uint32_t t, int k, const Vec3f& faceNormal,
                                     const SceneShading& shading, Vec3f& color) const {
    const std::uint32_t v = m_corner[3 * std::size_t(t) + std::size_t(k)];
    if (v == kNoVertex) {
        return false;
    }
    const VertexFrame& f = frame(v);
    if (f.dir == Vec3f(0)) {
        return false;
    }
    colorOf(f, faceNormal, shading, color);
    return true;
}

inline void SharedVertexColors::colorOf(const VertexFrame& f, const Vec3f& faceNormal,
                                        const SceneShading& shading, Vec3f& color) const {
    // faceNormals(faceNormal, vertex normal, dir) as the per-corner path has it: the geometric
    // normal turned to the eye, the (already normalised) shading normal turned to its side.
    const Vec3f geometric = faceNormals(faceNormal, f.dir).geometricNormal;
    const std::size_t side = glm::dot(f.normal, geometric) < 0.0f ? 1 : 0;
    const ShadingMaterial& m = shading.materials()[std::size_t(f.material)];
    const std::vector<ShadingLight>& lights = shading.lights();
    const Vec3f* toLight = reinterpret_cast<const Vec3f*>(&f + 1);
    const Vec3f* local = toLight + m_lights + side * m_lights;
    Vec3f rgb = ambientTerm(shading.ambient(), m, m.color);
    const std::uint32_t kept = f.kept >> (16 * side);
    for (std::size_t l = 0; l < m_lights; ++l) {
        // localTerm's second test, in its form (a build contracts both alike).
        if ((kept >> l & 1) == 0 || glm::dot(geometric, toLight[l]) <= 0.0f) {
            continue;
        }
        // Written as illuminate's sum is, so that a build contracts (fuses) both alike.
        rgb += lights[l].color * local[l];
    }
    color = rgb;
}

} // namespace sightline
