// The Gouraud records (#38): see hsr/GouraudPixels.h for what a record holds and why it is
// exact, hsr/GouraudRecords.h for why the lanes give the scalar bits.
#include "hsr/GouraudRecords.h"

#include "core/math/Fma.h"
#include "core/shading/Shading.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#define SIGHTLINE_GOURAUD_RECORD_LANES 1
#endif

namespace sightline {

namespace {

// The coefficients (A, B, C) of H·d(x, y) = A + B·u + C·v for each row H of the 3 × 3 matrix
// `h` (columns: the per-vertex vectors h_k mixed with the vertex values), at the pixel centre
// (x, y) = (refX + u + ½, refY + v + ½).
void affineCoefficients(const Vec3d (&h)[3], const FilmMapping& film, double refX, double refY,
                        Vec3f& a, Vec3f& b, Vec3f& c) {
    const double fx = std::fma(film.kx, refX + 0.5, film.ox);
    const double fy = std::fma(film.ky, refY + 0.5, film.oy);
    for (int row = 0; row < 3; ++row) {
        const double r = fmaDot(h[row], film.right), u = fmaDot(h[row], film.up);
        a[row] = float(std::fma(fy, u, std::fma(fx, r, fmaDot(h[row], film.forward))));
        b[row] = float(film.kx * r);
        c[row] = float(film.ky * u);
    }
}

// Σ_k value_k[row] · h_k, one row per component of the vertex values (k = 0 rounded, then
// k = 1 and k = 2 fused in turn).
void mixRows(const Vec3d (&hk)[3], const Vec3f (&value)[3], Vec3d (&out)[3]) {
    for (int row = 0; row < 3; ++row) {
        const double v0 = value[0][row], v1 = value[1][row], v2 = value[2][row];
        for (int c = 0; c < 3; ++c) {
            out[row][c] = std::fma(v2, hk[2][c], std::fma(v1, hk[1][c], v0 * hk[0][c]));
        }
    }
}

} // namespace

GouraudTriangle gouraudTriangle(const SceneTriangle& t, const Vec3d& origin, const Vec3d& g1,
                                const Vec3d& g2, const Vec3f colors[3], const FilmMapping& film,
                                double nearDistance) {
    GouraudTriangle g;
    g.objectId = t.objectId;
    const float faceLength = std::sqrt(fmaDot(t.faceNormal, t.faceNormal));
    const Vec3d w = film.eye - origin;
    // n = g1 × g2, normal to the plane (g1, g2 lie in it): each component's first product
    // rounded, the second fused.
    const Vec3d n(std::fma(-g2.y, g1.z, g1.y * g2.z), std::fma(-g1.x, g2.z, g1.z * g2.x),
                  std::fma(-g1.y, g2.x, g1.x * g2.y));
    const double nw = std::fma(n.z, w.z, std::fma(n.x, w.x, n.y * w.y));
    // Not exact with the eye within the near distance of the plane, nor without a face normal:
    // see GouraudPixels.h.
    if (!(faceLength > 0.0f) || !std::isfinite(faceLength) ||
        !(std::abs(nw) > nearDistance * std::sqrt(fmaDot(n, n)))) {
        g.flags = GouraudTriangle::kExact;
        return g;
    }
    // h_k: b_k = z·(h_k·d); h_0 from b_0 = 1 − b_1 − b_2 and 1/z = −(n·d)/(n·w).
    Vec3d hk[3];
    const double s1 = fmaDot(g1, w) / nw, s2 = fmaDot(g2, w) / nw;
    for (int c = 0; c < 3; ++c) {
        hk[1][c] = std::fma(-s1, n[c], g1[c]);
        hk[2][c] = std::fma(-s2, n[c], g2[c]);
        hk[0][c] = -n[c] / nw - hk[1][c] - hk[2][c];
    }
    // The reference pixel: the one v0 projects into, where it is in front of the eye.
    const Vec3d q = origin - film.eye;
    const double depth = fmaDot(q, film.forward);
    double refX = 0, refY = 0;
    if (depth > 0) {
        refX = std::floor(
            std::clamp((fmaDot(q, film.right) / depth - film.ox) / film.kx, -16384.0, 16384.0));
        refY = std::floor(
            std::clamp((fmaDot(q, film.up) / depth - film.oy) / film.ky, -16384.0, 16384.0));
    }
    g.refX = float(refX);
    g.refY = float(refY);
    const Vec3f color[3] = {colors[0], colors[1], colors[2]};
    Vec3d rows[3];
    mixRows(hk, color, rows);
    affineCoefficients(rows, film, refX, refY, g.colorA, g.colorB, g.colorC);
    // core's faceNormals: the geometric normal on the side the eye is.
    const Vec3f unitFace = t.faceNormal * (1.0f / faceLength);
    g.geometric = fmaDot(Vec3d(unitFace), q) < 0.0 ? unitFace : -unitFace;
    if (t.normal[0] == t.normal[1] && t.normal[1] == t.normal[2]) {
        g.flags = GouraudTriangle::kConstantNormal;
        const Vec3f unit = normalizedOr(t.normal[0], g.geometric);
        g.normalA = fmaDot(unit, g.geometric) < 0.0f ? -unit : unit;
    } else {
        const Vec3f normal[3] = {t.normal[0], t.normal[1], t.normal[2]};
        mixRows(hk, normal, rows);
        affineCoefficients(rows, film, refX, refY, g.normalA, g.normalB, g.normalC);
    }
    return g;
}

[[gnu::noinline]] void barycentricGradients(const SceneTriangle& t, Vec3d& origin, Vec3d& g1,
                                            Vec3d& g2) {
    const Vec3d v0(t.position[0]);
    const Vec3d e1 = Vec3d(t.position[1]) - v0;
    const Vec3d e2 = Vec3d(t.position[2]) - v0;
    // n = e1 × e2 with the roundings g++ chose for main's build, z twice (g1.y and g2.y take
    // the second form): the vectorised code computed it in two lanes with different fusions.
    const double nx = std::fma(-e2.y, e1.z, e1.y * e2.z);
    const double ny = std::fma(e1.z, e2.x, -(e1.x * e2.z));
    const double nz = std::fma(-e2.x, e1.y, e1.x * e2.y);
    const double nzAlt = std::fma(e2.y, e1.x, -(e1.y * e2.x));
    const double n2 = std::fma(nz, nz, std::fma(ny, ny, nx * nx));
    const double inv = n2 > 0 ? 1.0 / n2 : 0.0;
    origin = v0;
    // g1 = (e2 × n) / n², g2 = (n × e1) / n².
    g1 = Vec3d(std::fma(-e2.z, ny, e2.y * nz) * inv, std::fma(-e2.x, nzAlt, e2.z * nx) * inv,
               std::fma(e2.x, ny, -(e2.y * nx)) * inv);
    g2 = Vec3d(std::fma(-e1.y, nz, e1.z * ny) * inv, std::fma(-e1.z, nx, e1.x * nzAlt) * inv,
               std::fma(e1.y, nx, -(e1.x * ny)) * inv);
}

void gouraudTrianglesScalar(const SceneTriangle* const* triangles, const Vec3f (*colors)[3],
                            int count, const FilmMapping& film, double nearDistance,
                            GouraudTriangle* out) {
    for (int i = 0; i < count; ++i) {
        // The gradients again rather than read from a per-scene array: in a large scene those
        // are cache misses, the arithmetic is not.
        Vec3d origin, g1, g2;
        barycentricGradients(*triangles[i], origin, g1, g2);
        out[i] = gouraudTriangle(*triangles[i], origin, g1, g2, colors[i], film, nearDistance);
    }
}

#if defined(SIGHTLINE_GOURAUD_RECORD_LANES)

// g++ 12's unmasked AVX-512 intrinsics (conversions, casts, unpacks) start from an
// "undefined" vector, which its -Wmaybe-uninitialized reports once they are inlined here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace {

using D = __m512d; // one double per triangle of the batch
using F = __m256;  // one float per triangle of the batch

// 8 rows of 16 floats → 16 columns of 8: 4 × 4 transposes inside the 128-bit lanes, then the
// lanes of rows 0–3 and 4–7 joined.
inline void columnsOf(const __m512 (&row)[8], F (&column)[16]) {
    __m512 t[8], u[8];
    for (int k = 0; k < 4; ++k) {
        t[2 * k] = _mm512_unpacklo_ps(row[2 * k], row[2 * k + 1]);
        t[2 * k + 1] = _mm512_unpackhi_ps(row[2 * k], row[2 * k + 1]);
    }
    for (int h = 0; h < 2; ++h) { // rows 4h .. 4h + 3
        u[4 * h + 0] = _mm512_shuffle_ps(t[4 * h], t[4 * h + 2], 0x44);
        u[4 * h + 1] = _mm512_shuffle_ps(t[4 * h], t[4 * h + 2], 0xEE);
        u[4 * h + 2] = _mm512_shuffle_ps(t[4 * h + 1], t[4 * h + 3], 0x44);
        u[4 * h + 3] = _mm512_shuffle_ps(t[4 * h + 1], t[4 * h + 3], 0xEE);
    }
    // u[m] lane L: column 4L + m of rows 0–3; u[4 + m] the same of rows 4–7.
    const __m512i lanes01 =
        _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 4, 5, 6, 7, 20, 21, 22, 23);
    const __m512i lanes23 = _mm512_add_epi32(lanes01, _mm512_set1_epi32(8));
    for (int m = 0; m < 4; ++m) {
        const __m512 lo = _mm512_permutex2var_ps(u[m], lanes01, u[4 + m]);
        const __m512 hi = _mm512_permutex2var_ps(u[m], lanes23, u[4 + m]);
        column[m] = _mm512_castps512_ps256(lo);
        column[4 + m] = _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(lo), 1));
        column[8 + m] = _mm512_castps512_ps256(hi);
        column[12 + m] = _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(hi), 1));
    }
}

// (low, high) as one vector.
inline __m512 join(F low, F high) {
    return _mm512_castpd_ps(_mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_castps_pd(low)),
                                               _mm256_castps_pd(high), 1));
}

// The inverse: 16 columns of 8 floats → 8 rows of 16.
inline void rowsOf(const F* column, __m512 (&row)[8]) {
    const __m512i even =
        _mm512_setr_epi32(0, 1, 2, 3, 8, 9, 10, 11, 16, 17, 18, 19, 24, 25, 26, 27);
    const __m512i odd = _mm512_add_epi32(even, _mm512_set1_epi32(4));
    __m512 u[8], t[8];
    for (int m = 0; m < 4; ++m) {
        const __m512 lo = join(column[m], column[4 + m]);
        const __m512 hi = join(column[8 + m], column[12 + m]);
        u[m] = _mm512_permutex2var_ps(lo, even, hi);
        u[4 + m] = _mm512_permutex2var_ps(lo, odd, hi);
    }
    for (int h = 0; h < 2; ++h) {
        t[0] = _mm512_unpacklo_ps(u[4 * h], u[4 * h + 1]);
        t[1] = _mm512_unpackhi_ps(u[4 * h], u[4 * h + 1]);
        t[2] = _mm512_unpacklo_ps(u[4 * h + 2], u[4 * h + 3]);
        t[3] = _mm512_unpackhi_ps(u[4 * h + 2], u[4 * h + 3]);
        row[4 * h + 0] = _mm512_shuffle_ps(t[0], t[2], 0x44);
        row[4 * h + 1] = _mm512_shuffle_ps(t[0], t[2], 0xEE);
        row[4 * h + 2] = _mm512_shuffle_ps(t[1], t[3], 0x44);
        row[4 * h + 3] = _mm512_shuffle_ps(t[1], t[3], 0xEE);
    }
}

// Three lanes vectors: x, y, z by index.
struct D3 {
    D c[3];
    D& operator[](int i) { return c[i]; }
    const D& operator[](int i) const { return c[i]; }
};
struct F3 {
    F c[3];
    F& operator[](int i) { return c[i]; }
    const F& operator[](int i) const { return c[i]; }
};
constexpr int X = 0, Y = 1, Z = 2;

inline D widen(F f) {
    return _mm512_cvtps_pd(f);
}
inline D3 widen(const F3& f) {
    return {{widen(f[X]), widen(f[Y]), widen(f[Z])}};
}
inline D3 broadcast(const Vec3d& v) {
    return {{_mm512_set1_pd(v.x), _mm512_set1_pd(v.y), _mm512_set1_pd(v.z)}};
}
inline D3 sub(const D3& a, const D3& b) {
    return {{_mm512_sub_pd(a[X], b[X]), _mm512_sub_pd(a[Y], b[Y]), _mm512_sub_pd(a[Z], b[Z])}};
}
// fmaDot per lane.
inline D dot(const D3& a, const D3& b) {
    return _mm512_fmadd_pd(a[Z], b[Z], _mm512_fmadd_pd(a[Y], b[Y], _mm512_mul_pd(a[X], b[X])));
}
inline F dot(const F3& a, const F3& b) {
    return _mm256_fmadd_ps(a[Z], b[Z], _mm256_fmadd_ps(a[Y], b[Y], _mm256_mul_ps(a[X], b[X])));
}
// −v by its sign bit, as the scalar negation (0 − v would turn −0 into +0).
inline D negate(D v) {
    return _mm512_castsi512_pd(
        _mm512_xor_si512(_mm512_castpd_si512(v), _mm512_set1_epi64(std::int64_t(1) << 63)));
}
inline F3 negate(const F3& v) {
    const F sign = _mm256_set1_ps(-0.0f);
    return {{_mm256_xor_ps(v[X], sign), _mm256_xor_ps(v[Y], sign), _mm256_xor_ps(v[Z], sign)}};
}
inline F3 scale(const F3& v, F s) {
    return {{_mm256_mul_ps(v[X], s), _mm256_mul_ps(v[Y], s), _mm256_mul_ps(v[Z], s)}};
}
inline F3 select(__mmask8 m, const F3& ifSet, const F3& otherwise) {
    return {{_mm256_mask_blend_ps(m, otherwise[X], ifSet[X]),
             _mm256_mask_blend_ps(m, otherwise[Y], ifSet[Y]),
             _mm256_mask_blend_ps(m, otherwise[Z], ifSet[Z])}};
}
// len > 0 && std::isfinite(len) per lane.
inline __mmask8 finitePositive(F len) {
    return _mm256_cmp_ps_mask(len, _mm256_setzero_ps(), _CMP_GT_OQ) &
           _mm256_cmp_ps_mask(len, _mm256_set1_ps(FLT_MAX), _CMP_LE_OQ);
}

// The film's constants in lanes, once per batch.
struct FilmLanes {
    D kx, ox, ky, oy;
    D3 eye, forward, right, up;
    explicit FilmLanes(const FilmMapping& film)
        : kx(_mm512_set1_pd(film.kx)), ox(_mm512_set1_pd(film.ox)), ky(_mm512_set1_pd(film.ky)),
          oy(_mm512_set1_pd(film.oy)), eye(broadcast(film.eye)), forward(broadcast(film.forward)),
          right(broadcast(film.right)), up(broadcast(film.up)) {}
};

// mixRows then affineCoefficients per lane: the record's A, B, C of one vertex attribute
// (value[k] the attribute at vertex k) into columns out[0..8] (A.xyz, B.xyz, C.xyz), zero
// where `keep` is clear.
inline void affineLanes(const D3 (&hk)[3], const F3 (&value)[3], const FilmLanes& film, D fx, D fy,
                        __mmask8 keep, F* out) {
    for (int row = 0; row < 3; ++row) {
        const D v0 = widen(value[0][row]), v1 = widen(value[1][row]), v2 = widen(value[2][row]);
        D3 h;
        for (int c = 0; c < 3; ++c) {
            h[c] = _mm512_fmadd_pd(v2, hk[2][c],
                                   _mm512_fmadd_pd(v1, hk[1][c], _mm512_mul_pd(v0, hk[0][c])));
        }
        const D r = dot(h, film.right), u = dot(h, film.up);
        const D a = _mm512_fmadd_pd(fy, u, _mm512_fmadd_pd(fx, r, dot(h, film.forward)));
        out[row] = _mm512_maskz_cvtpd_ps(keep, a);
        out[3 + row] = _mm512_maskz_cvtpd_ps(keep, _mm512_mul_pd(film.kx, r));
        out[6 + row] = _mm512_maskz_cvtpd_ps(keep, _mm512_mul_pd(film.ky, u));
    }
}

// The reference pixel coordinate per lane: floor(clamp(value, ±16384)), 0 where not in front.
inline D referenceLanes(D value, __mmask8 front) {
    const D lo = _mm512_set1_pd(-16384.0), hi = _mm512_set1_pd(16384.0);
    // std::clamp: v < lo ? lo : (hi < v ? hi : v), NaN kept.
    D v = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(value, lo, _CMP_LT_OQ), value, lo);
    v = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(hi, v, _CMP_LT_OQ), v, hi);
    return _mm512_maskz_roundscale_pd(front, v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
}

// Eight records: scene triangles tri[0..7], vertex colours col[0..7], written to
// out[0..count).
void recordLanes(const SceneTriangle* const (&tri)[8], const Vec3f* const (&col)[8],
                 const FilmLanes& film, D near, GouraudTriangle* out, int count) {
    static_assert(sizeof(SceneTriangle) == 23 * sizeof(float) &&
                  offsetof(SceneTriangle, normal) == 9 * sizeof(float) &&
                  offsetof(SceneTriangle, faceNormal) == 18 * sizeof(float) &&
                  offsetof(SceneTriangle, objectId) == 21 * sizeof(float));
    // The triangles' fields as columns: floats 0–15 and 7–22 of each (its 92 bytes, no read
    // past them), the colours' 9 floats each.
    F a[16], b[16], c[16];
    {
        __m512 rows[8];
        for (int i = 0; i < 8; ++i) {
            rows[i] = _mm512_loadu_ps(reinterpret_cast<const float*>(tri[i]));
        }
        columnsOf(rows, a);
        for (int i = 0; i < 8; ++i) {
            rows[i] = _mm512_loadu_ps(reinterpret_cast<const float*>(tri[i]) + 7);
        }
        columnsOf(rows, b);
        for (int i = 0; i < 8; ++i) {
            rows[i] = _mm512_maskz_loadu_ps(0x1FF, &col[i][0].x);
        }
        columnsOf(rows, c);
    }
    const F3 p0f{{a[0], a[1], a[2]}}, p1f{{a[3], a[4], a[5]}}, p2f{{a[6], a[7], a[8]}};
    const F3 normal[3] = {{{a[9], a[10], a[11]}}, {{a[12], a[13], a[14]}}, {{a[15], b[9], b[10]}}};
    const F3 face{{b[11], b[12], b[13]}};
    const F objectId = b[14];
    const F3 color[3] = {{{c[0], c[1], c[2]}}, {{c[3], c[4], c[5]}}, {{c[6], c[7], c[8]}}};

    // barycentricGradients per lane.
    const D3 origin = widen(p0f);
    const D3 e1 = sub(widen(p1f), origin), e2 = sub(widen(p2f), origin);
    const D nx = _mm512_fnmadd_pd(e2[Y], e1[Z], _mm512_mul_pd(e1[Y], e2[Z]));
    const D ny = _mm512_fmsub_pd(e1[Z], e2[X], _mm512_mul_pd(e1[X], e2[Z]));
    const D nz = _mm512_fnmadd_pd(e2[X], e1[Y], _mm512_mul_pd(e1[X], e2[Y]));
    const D nzAlt = _mm512_fmsub_pd(e2[Y], e1[X], _mm512_mul_pd(e1[Y], e2[X]));
    const D n2 = _mm512_fmadd_pd(nz, nz, _mm512_fmadd_pd(ny, ny, _mm512_mul_pd(nx, nx)));
    const D zero = _mm512_setzero_pd();
    const D inv =
        _mm512_maskz_div_pd(_mm512_cmp_pd_mask(n2, zero, _CMP_GT_OQ), _mm512_set1_pd(1.0), n2);
    const D3 g1{{_mm512_mul_pd(_mm512_fnmadd_pd(e2[Z], ny, _mm512_mul_pd(e2[Y], nz)), inv),
                 _mm512_mul_pd(_mm512_fnmadd_pd(e2[X], nzAlt, _mm512_mul_pd(e2[Z], nx)), inv),
                 _mm512_mul_pd(_mm512_fmsub_pd(e2[X], ny, _mm512_mul_pd(e2[Y], nx)), inv)}};
    const D3 g2{{_mm512_mul_pd(_mm512_fnmadd_pd(e1[Y], nz, _mm512_mul_pd(e1[Z], ny)), inv),
                 _mm512_mul_pd(_mm512_fnmadd_pd(e1[Z], nx, _mm512_mul_pd(e1[X], nzAlt)), inv),
                 _mm512_mul_pd(_mm512_fmsub_pd(e1[Y], nx, _mm512_mul_pd(e1[X], ny)), inv)}};

    // gouraudTriangle per lane; `keep` clear: kExact.
    const F faceLength = _mm256_sqrt_ps(dot(face, face));
    const D3 w = sub(film.eye, origin);
    const D3 n{{_mm512_fnmadd_pd(g2[Y], g1[Z], _mm512_mul_pd(g1[Y], g2[Z])),
                _mm512_fnmadd_pd(g1[X], g2[Z], _mm512_mul_pd(g1[Z], g2[X])),
                _mm512_fnmadd_pd(g1[Y], g2[X], _mm512_mul_pd(g1[X], g2[Y]))}};
    const D nw =
        _mm512_fmadd_pd(n[Z], w[Z], _mm512_fmadd_pd(n[X], w[X], _mm512_mul_pd(n[Y], w[Y])));
    const __mmask8 keep =
        finitePositive(faceLength) &
        _mm512_cmp_pd_mask(_mm512_abs_pd(nw), _mm512_mul_pd(near, _mm512_sqrt_pd(dot(n, n))),
                           _CMP_GT_OQ);
    const D s1 = _mm512_div_pd(dot(g1, w), nw), s2 = _mm512_div_pd(dot(g2, w), nw);
    D3 hk[3];
    for (int k = 0; k < 3; ++k) {
        hk[1][k] = _mm512_fnmadd_pd(s1, n[k], g1[k]);
        hk[2][k] = _mm512_fnmadd_pd(s2, n[k], g2[k]);
        hk[0][k] =
            _mm512_sub_pd(_mm512_sub_pd(_mm512_div_pd(negate(n[k]), nw), hk[1][k]), hk[2][k]);
    }
    const D3 q = sub(origin, film.eye);
    const D depth = dot(q, film.forward);
    const __mmask8 front = _mm512_cmp_pd_mask(depth, zero, _CMP_GT_OQ);
    const D refX = referenceLanes(
        _mm512_div_pd(_mm512_sub_pd(_mm512_div_pd(dot(q, film.right), depth), film.ox), film.kx),
        front);
    const D refY = referenceLanes(
        _mm512_div_pd(_mm512_sub_pd(_mm512_div_pd(dot(q, film.up), depth), film.oy), film.ky),
        front);
    const D half = _mm512_set1_pd(0.5);
    const D fx = _mm512_fmadd_pd(film.kx, _mm512_add_pd(refX, half), film.ox);
    const D fy = _mm512_fmadd_pd(film.ky, _mm512_add_pd(refY, half), film.oy);

    // The record as 32 float columns in GouraudTriangle's order (25–31: its padding, zero).
    F field[32];
    const F none = _mm256_setzero_ps();
    for (F& f : field) {
        f = none;
    }
    field[0] = _mm512_maskz_cvtpd_ps(keep, refX);
    field[1] = _mm512_maskz_cvtpd_ps(keep, refY);
    field[2] = objectId;
    affineLanes(hk, color, film, fx, fy, keep, &field[4]);
    const F3 unitFace = scale(face, _mm256_div_ps(_mm256_set1_ps(1.0f), faceLength));
    const __mmask8 towards = _mm512_cmp_pd_mask(dot(widen(unitFace), q), zero, _CMP_LT_OQ);
    const F3 geometric = select(towards, unitFace, negate(unitFace));
    for (int k = 0; k < 3; ++k) {
        field[13 + k] = _mm256_maskz_mov_ps(keep, geometric[k]);
    }
    // A constant normal where the three vertex normals are equal (float ==: −0 equals +0).
    __mmask8 constant = keep;
    for (int k = 0; k < 3; ++k) {
        constant &= _mm256_cmp_ps_mask(normal[0][k], normal[1][k], _CMP_EQ_OQ) &
                    _mm256_cmp_ps_mask(normal[1][k], normal[2][k], _CMP_EQ_OQ);
    }
    const __mmask8 smooth = keep & ~constant;
    if (smooth != 0) {
        affineLanes(hk, normal, film, fx, fy, smooth, &field[16]);
    }
    if (constant != 0) {
        const F len = _mm256_sqrt_ps(dot(normal[0], normal[0]));
        const F3 unit =
            select(finitePositive(len), scale(normal[0], _mm256_div_ps(_mm256_set1_ps(1.0f), len)),
                   geometric);
        const __mmask8 flip = _mm256_cmp_ps_mask(dot(unit, geometric), none, _CMP_LT_OQ);
        const F3 faced = select(flip, negate(unit), unit);
        for (int k = 0; k < 3; ++k) {
            field[16 + k] = _mm256_mask_mov_ps(field[16 + k], constant, faced[k]);
        }
    }
    const __m256i exactFlag = _mm256_set1_epi32(int(GouraudTriangle::kExact));
    const __m256i constantFlag = _mm256_set1_epi32(int(GouraudTriangle::kConstantNormal));
    field[3] = _mm256_castsi256_ps(_mm256_mask_mov_epi32(
        _mm256_maskz_mov_epi32(constant, constantFlag), __mmask8(~keep), exactFlag));

    // Back to records, two 64-byte halves each.
    for (int half16 = 0; half16 < 2; ++half16) {
        __m512 rows[8];
        rowsOf(field + 16 * half16, rows);
        for (int i = 0; i < count; ++i) {
            _mm512_store_ps(reinterpret_cast<float*>(&out[i]) + 16 * half16, rows[i]);
        }
    }
}

} // namespace

void gouraudTriangles(const SceneTriangle* const* triangles, const Vec3f (*colors)[3], int count,
                      const FilmMapping& film, double nearDistance, GouraudTriangle* out) {
    // A single triangle left goes one at a time: a padded batch of 8 costs about 1.4 scalar
    // records (micro-benchmark GouraudRecords, docs/performance.md).
    constexpr int kMinLanes = 2;
    const FilmLanes lanes(film);
    const D near = _mm512_set1_pd(nearDistance);
    int first = 0;
    for (; first + kMinLanes <= count; first += 8) {
        const int n = std::min(8, count - first);
        // A short batch repeats its last triangle in the unused lanes (not stored).
        const SceneTriangle* tri[8];
        const Vec3f* col[8];
        for (int i = 0; i < 8; ++i) {
            const int at = first + std::min(i, n - 1);
            tri[i] = triangles[at];
            col[i] = colors[at];
        }
        recordLanes(tri, col, lanes, near, out + first, n);
    }
    if (first < count) {
        gouraudTrianglesScalar(triangles + first, colors + first, count - first, film, nearDistance,
                               out + first);
    }
}

#pragma GCC diagnostic pop

#else

void gouraudTriangles(const SceneTriangle* const* triangles, const Vec3f (*colors)[3], int count,
                      const FilmMapping& film, double nearDistance, GouraudTriangle* out) {
    gouraudTrianglesScalar(triangles, colors, count, film, nearDistance, out);
}

#endif

} // namespace sightline
