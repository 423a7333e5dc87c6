// Gouraud's vertex colours lit once per vertex: see SharedVertexColors.h.
#include "hsr/SharedVertexColors.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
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
    m_material.clear();
    m_position.clear();
    m_normal.clear();
    m_records.clear();
    m_backSum.clear();
    m_local.clear();
    m_end.clear();
    if (!enabled || m_lights > kMaxLights || triangles.empty()) {
        return;
    }
    std::unordered_map<CornerKey, std::uint32_t, CornerHash> vertices;
    std::vector<std::uint32_t> corner(3 * triangles.size(), kNoVertex);
    std::vector<Vec3f> positions, normals;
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
                vertices.try_emplace(cornerKey(tri, k), std::uint32_t(positions.size()));
            if (added) {
                positions.push_back(tri.position[k]);
                normals.push_back(unit);
                materials.push_back(tri.material);
            }
            corner[3 * t + std::size_t(k)] = at->second;
        }
        if (!probed && seen >= kProbeCorners) {
            probed = true;
            if (2 * positions.size() > seen) {
                break; // mostly distinct: nothing to share
            }
        }
    }
    // Sharing pays where a vertex has two corners or more on average.
    if (2 * positions.size() > seen || positions.empty()) {
        return;
    }
    // Numbered by material (the lanes light one material at a time), each material's in the
    // order of their first corners (the order of `triangles`: the shading pass passes them in
    // its spatial storage order, hsr/SpatialOrder.h, so a tile's vertices lie close together
    // in memory). A
    // vertex's colour does not depend on its number. (A Morton order over the positions was
    // measured slower: docs/performance.md.)
    const std::size_t count = positions.size();
    std::vector<std::uint32_t> order(count), rank(count);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return materials[a] < materials[b]; });
    for (std::uint32_t v = 0; v < count; ++v) {
        rank[order[v]] = v;
    }
    for (std::uint32_t& v : corner) {
        if (v != kNoVertex) {
            v = rank[v];
        }
    }
    m_corner = std::move(corner);
    // One line per record where it fits in one (chunkColors' gathers and the prefetches then
    // touch one line per vertex, not two).
    m_stride = kToLight + 3 * m_lights;
    if (m_stride <= kLineFloats) {
        m_stride = kLineFloats;
    }
    // chunkColors' gathers take 32-bit float indices: 23·t + 20 into the scene triangles,
    // v·stride + stride − 1 into the records, 3·v + 2 into the back sums.
    constexpr std::size_t kIndexLimit = std::size_t(1) << 31;
    m_gathers = (sizeof(SceneTriangle) / sizeof(float)) * triangles.size() < kIndexLimit &&
                count * m_stride < kIndexLimit;
    m_padded = (count + 15) / 16 * 16 + 16;
    m_position.assign(3 * m_padded, 0.0f);
    m_normal.assign(3 * m_padded, 0.0f);
    m_material.resize(count);
    m_records.assign(count * m_stride + kLineFloats - 1, 0.0f);
    const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(m_records.data());
    m_recordOffset = (kLineFloats * sizeof(float) - at % (kLineFloats * sizeof(float))) %
                     (kLineFloats * sizeof(float)) / sizeof(float);
    m_backSum.assign(count, Vec3f(0));
    m_local.assign(count * m_lights, Vec3f(0));
    m_end.assign(shading.materials().size(), 0);
    for (std::uint32_t v = 0; v < count; ++v) {
        const std::uint32_t from = order[v];
        m_material[v] = materials[from];
        float* r = record(v);
        for (int c = 0; c < 3; ++c) {
            m_position[std::size_t(c) * m_padded + v] = positions[from][c];
            m_normal[std::size_t(c) * m_padded + v] = normals[from][c];
            r[kNormal + std::size_t(c)] = normals[from][c];
        }
        m_end[std::size_t(materials[from])] = v + 1;
    }
}

std::uint64_t SharedVertexColors::bytes() const {
    return m_corner.capacity() * sizeof(std::uint32_t) + m_material.capacity() * sizeof(int) +
           (m_position.capacity() + m_normal.capacity() + m_records.capacity()) * sizeof(float) +
           (m_local.capacity() + m_backSum.capacity()) * sizeof(Vec3f) +
           m_end.capacity() * sizeof(std::uint32_t);
}

std::size_t SharedVertexColors::light(std::uint32_t begin, std::uint32_t end, const Vec3d& eye,
                                      const SceneShading& shading, bool lanes) {
    // One material at a time (the vertices are numbered by material).
    for (std::uint32_t v = begin; v < end;) {
        const std::uint32_t stop = std::min(end, m_end[std::size_t(m_material[v])]);
        if (!lanes || !lightLanes(v, stop, eye, shading)) {
            for (; v < stop; ++v) {
                lightVertex(v, eye, shading);
            }
        }
        v = stop;
    }
    return end - begin;
}

void SharedVertexColors::lightVertex(std::uint32_t v, const Vec3d& eye,
                                     const SceneShading& shading) {
    const std::vector<ShadingLight>& lights = shading.lights();
    float* r = record(v);
    // The per-corner path's operations: ShadingPass::shadeVertices and illuminate.
    const Vec3f pf(m_position[v], m_position[m_padded + v], m_position[2 * m_padded + v]);
    const Vec3d p(pf);
    Vec3f dir = normalizedOr(Vec3f(p - eye), Vec3f(0)); // zero: the fallback, per corner
    Vec3f toLight[kMaxLights];
    for (std::size_t l = 0; l < m_lights && dir != Vec3f(0); ++l) {
        toLight[l] = normalizedOr(lights[l].position - pf, Vec3f(0));
        if (toLight[l] == Vec3f(0)) {
            dir = Vec3f(0); // p at the light: the fallback takes the geometric normal
        }
    }
    std::memcpy(r + kDir, &dir, sizeof dir);
    if (dir == Vec3f(0)) {
        return;
    }
    const ShadingMaterial& m = shading.materials()[std::size_t(m_material[v])];
    const Vec3f view = -dir;
    const Vec3f unit(r[kNormal], r[kNormal + 1], r[kNormal + 2]);
    Vec3f* terms = local(v);
    std::uint32_t kept = 0;
    for (std::size_t side = 0; side < 2; ++side) {
        const Vec3f normal = side == 0 ? unit : -unit;
        Vec3f sum = ambientTerm(shading.ambient(), m, m.color);
        for (std::size_t l = 0; l < m_lights; ++l) {
            // The geometric normal's test is the corner's: here n·L > 0 twice.
            const std::optional<Vec3f> term =
                localTerm(m, m.color, normal, normal, toLight[l], view);
            if (term) {
                if ((kept >> l & 1) != 0) {
                    // Both sides keep it (their dots are negatives: never): per corner.
                    r[kDir] = r[kDir + 1] = r[kDir + 2] = 0.0f;
                    return;
                }
                kept |= std::uint32_t(1) << (16 * side + l);
                terms[l] = *term;
                sum = addLight(sum, lights[l].color, *term);
            }
        }
        if (side == 0) {
            std::memcpy(r + kSum, &sum, sizeof sum);
        } else {
            m_backSum[v] = sum;
        }
    }
    std::memcpy(r + kKept, &kept, sizeof kept);
    std::memcpy(r + kToLight, toLight, m_lights * sizeof(Vec3f));
}

void SharedVertexColors::prefetchVertices(std::uint32_t t) const {
    if (m_corner.empty()) {
        return;
    }
    for (std::size_t k = 0; k < 3; ++k) {
        const std::uint32_t v = m_corner[3 * std::size_t(t) + k];
        if (v != kNoVertex) {
            const float* r = record(v);
            __builtin_prefetch(r);
            if (m_stride > kLineFloats) {
                __builtin_prefetch(r + m_stride - 1);
            }
        }
    }
}

bool SharedVertexColors::cornerColor(std::uint32_t t, int k, const Vec3f& faceNormal,
                                     const SceneShading& shading, Vec3f& color) const {
    Vec3f colors[3];
    if ((triangleColors(t, faceNormal, shading, colors) >> k & 1) == 0) {
        return false;
    }
    color = colors[k];
    return true;
}

unsigned SharedVertexColors::triangleColors(std::uint32_t t, const Vec3f& faceNormal,
                                            const SceneShading& shading, Vec3f (&color)[3]) const {
    // faceNormals' normalisation of the face normal, once for the three corners (its fallback
    // is never taken: prepare() shares no corner of a triangle without a face normal).
    const Vec3f unitFace = normalizedOr(faceNormal, Vec3f(0));
    unsigned done = 0;
    for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = m_corner[3 * std::size_t(t) + std::size_t(k)];
        if (v == kNoVertex) {
            continue;
        }
        const float* r = record(v);
        if (r[kDir] == 0.0f && r[kDir + 1] == 0.0f && r[kDir + 2] == 0.0f) {
            continue; // a normalisation's fallback: per corner
        }
        colorOf(v, unitFace, shading, color[k]);
        done |= 1u << k;
    }
    return done;
}

void SharedVertexColors::chunkColorsScalar(const std::uint32_t* t, int n,
                                           const SceneTriangle* triangles,
                                           const SceneShading& shading, Vec3f (*color)[3],
                                           std::uint16_t (&done)[3]) const {
    done[0] = done[1] = done[2] = 0;
    for (int i = 0; i < n; ++i) {
        const unsigned bits = triangleColors(t[i], triangles[t[i]].faceNormal, shading, color[i]);
        for (int k = 0; k < 3; ++k) {
            done[k] = std::uint16_t(done[k] | (bits >> k & 1) << i);
        }
    }
}

inline void SharedVertexColors::colorOf(std::uint32_t v, const Vec3f& unitFace,
                                        const SceneShading& shading, Vec3f& color) const {
    const float* r = record(v);
    // faceNormals(faceNormal, vertex normal, dir) as the per-corner path has it: the geometric
    // normal turned to the eye, the (already normalised) shading normal turned to its side.
    const Vec3f dir(r[kDir], r[kDir + 1], r[kDir + 2]);
    const Vec3f geometric = fmaDot(unitFace, dir) < 0.0f ? unitFace : -unitFace;
    const Vec3f normal(r[kNormal], r[kNormal + 1], r[kNormal + 2]);
    const std::size_t side = fmaDot(normal, geometric) < 0.0f ? 1 : 0;
    std::uint32_t kept;
    std::memcpy(&kept, r + kKept, sizeof kept);
    kept = kept >> (16 * side) & 0xFFFF;
    // localTerm's second test, in its form, for the lights the side keeps: taken for every
    // light and masked, without a branch per light (which lights a side keeps varies from
    // vertex to vertex, and mispredicted).
    std::uint32_t pass = 0;
    for (std::size_t l = 0; l < m_lights; ++l) {
        const float* toLight = r + kToLight + 3 * l;
        const bool passes = !(fmaDot(geometric, Vec3f(toLight[0], toLight[1], toLight[2])) <= 0.0f);
        pass |= std::uint32_t(passes) << l;
    }
    pass &= kept;
    if (pass == kept) {
        // Every kept light passes: the record's sum is this corner's, add for add.
        if (side == 0) {
            std::memcpy(&color, r + kSum, sizeof color);
        } else {
            color = m_backSum[v];
        }
        return;
    }
    color = partialColor(v, pass, shading);
}

Vec3f SharedVertexColors::partialColor(std::uint32_t v, std::uint32_t pass,
                                       const SceneShading& shading) const {
    const ShadingMaterial& m = shading.materials()[std::size_t(m_material[v])];
    const std::vector<ShadingLight>& lights = shading.lights();
    const Vec3f* terms = local(v);
    Vec3f rgb = ambientTerm(shading.ambient(), m, m.color);
    for (std::uint32_t left = pass; left != 0; left &= left - 1) {
        const int l = __builtin_ctz(left);
        rgb = addLight(rgb, lights[std::size_t(l)].color, terms[l]);
    }
    return rgb;
}

} // namespace sightline
