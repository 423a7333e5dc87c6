// secondaryLanes and secondaryRay: one lane function (`secondaryLane`), vectorised over a
// block and called for one hit. Compiled with -ffp-contract=off (raytrace/CMakeLists.txt):
// every product and sum is rounded on its own in both forms; spawnOrigin's one fused
// multiply-add is explicit.
#include "raytrace/SecondaryLanes.h"

#include "raytrace/SpawnOffset.h"

#include <cmath>

namespace sightline {

namespace {

struct Lane {
    float rx, ry, rz, tx, ty, tz, ox, oy, oz, ix, iy, iz;
    bool refracts;
};

__attribute__((always_inline)) inline Lane secondaryLane(float dx, float dy, float dz, float nx,
                                                         float ny, float nz, float gx, float gy,
                                                         float gz, float px, float py, float pz,
                                                         float margin, float ior, bool entering,
                                                         float scale) {
    Lane out;
    // #40's mirror direction: d − 2(d·n)n (reflect in Optics.h).
    const float dn = dx * nx + dy * ny + dz * nz;
    const float k = 2.0f * dn;
    out.rx = dx - k * nx, out.ry = dy - k * ny, out.rz = dz - k * nz;
    // #42, Snell (refract in Optics.h): entering, from the outside medium (ior 1) into the
    // object; leaving, back out.
    const float eta = entering ? 1.0f / ior : ior;
    const float cosIn = -dn;
    const float rest = 1.0f - cosIn * cosIn;
    const float sin2Out = eta * eta * (0.0f < rest ? rest : 0.0f); // std::max(0, rest)
    const float cosOut = std::sqrt(1.0f - sin2Out);
    const float c = eta * cosIn - cosOut;
    const float tx = eta * dx + c * nx, ty = eta * dy + c * ny, tz = eta * dz + c * nz;
    const float length2 = tx * tx + ty * ty + tz * tz;
    const float inv = 1.0f / std::sqrt(length2);
    out.tx = tx * inv, out.ty = ty * inv, out.tz = tz * inv;
    // NaN (an eta past float range) counts as no refraction, and so does a direction that
    // cancels to zero length or overflows: no ray with a NaN component is traced.
    out.refracts = sin2Out < 1.0f && length2 > 0.0f && length2 < kInfinity;
    // Spawn origins off the surface on both sides (spawnOrigin: the margin, then the ulp step).
    out.ox = offsetCoordinate(std::fma(margin, gx, px), gx, scale);
    out.oy = offsetCoordinate(std::fma(margin, gy, py), gy, scale);
    out.oz = offsetCoordinate(std::fma(margin, gz, pz), gz, scale);
    out.ix = offsetCoordinate(std::fma(margin, -gx, px), -gx, scale);
    out.iy = offsetCoordinate(std::fma(margin, -gy, py), -gy, scale);
    out.iz = offsetCoordinate(std::fma(margin, -gz, pz), -gz, scale);
    return out;
}

} // namespace

void secondaryLanes(const RayLanes& rays, const HitLanes& hits, const float* margin,
                    const float* ior, float sceneScale, SecondaryLanes& out) {
    alignas(64) std::int32_t entering[kHitLanes];
    for (int i = 0; i < kHitLanes; ++i) {
        entering[i] = std::int32_t(hits.entering >> i & 1u);
    }
#pragma GCC ivdep
    for (int i = 0; i < kHitLanes; ++i) {
        const Lane l =
            secondaryLane(rays.dx[i], rays.dy[i], rays.dz[i], hits.nx[i], hits.ny[i], hits.nz[i],
                          hits.gx[i], hits.gy[i], hits.gz[i], hits.px[i], hits.py[i], hits.pz[i],
                          margin[i], ior[i], entering[i] != 0, sceneScale);
        out.rx[i] = l.rx, out.ry[i] = l.ry, out.rz[i] = l.rz;
        out.tx[i] = l.tx, out.ty[i] = l.ty, out.tz[i] = l.tz;
        out.ox[i] = l.ox, out.oy[i] = l.oy, out.oz[i] = l.oz;
        out.ix[i] = l.ix, out.iy[i] = l.iy, out.iz[i] = l.iz;
        out.refracts[i] = l.refracts;
    }
}

SecondaryRay secondaryRay(const Vec3f& d, const HitRecord& hit, float margin, float ior,
                          float sceneScale) {
    const Vec3f& n = hit.normal;
    const Vec3f& g = hit.geometricNormal;
    const Vec3f& p = hit.position;
    const Lane l = secondaryLane(d.x, d.y, d.z, n.x, n.y, n.z, g.x, g.y, g.z, p.x, p.y, p.z, margin,
                                 ior, hit.entering, sceneScale);
    return {
        {l.rx, l.ry, l.rz}, {l.tx, l.ty, l.tz}, {l.ox, l.oy, l.oz}, {l.ix, l.iy, l.iz}, l.refracts};
}

} // namespace sightline
