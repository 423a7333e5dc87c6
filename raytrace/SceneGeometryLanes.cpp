// SceneGeometry::hitRecordLanes: the hit records of a block of hits in SoA, for the ray tracer's
// shading blocks. The point on the ray, its re-projection onto the surface and the faced normals
// of untransformed spheres and of planes are one function of plain float operations
// (`surfaceLane`), which the block's loop applies to all lanes at once (the compiler vectorises
// it) and the scalar hitRecord to one hit; each lane's result is selected by its own shape.
// Other shapes (boxes, quadrics, polyhedra, meshes, transformed spheres) take the scalar
// hitRecord lane by lane. This file is compiled without floating-point contraction
// (raytrace/CMakeLists.txt): every operation is rounded on its own, in vector and scalar code
// alike, so the block's records equal hitRecord's bit for bit by construction.
#include "raytrace/SceneGeometry.h"

#include "core/shading/Shading.h"

#include <cmath>

namespace sightline {

namespace {

struct SurfaceLane {
    float px, py, pz; // the point on the surface
    float gx, gy, gz; // the unit normal, towards the ray
    bool entering;
};

// One hit on an untransformed sphere (centre a, radius s) or a plane (unit normal a, a·p = s):
// p = o + t·d (Ray::at) moved onto the surface, as hitRecord describes, and faceNormals'
// normal. Branch-free, so that a loop of it is vector code.
__attribute__((always_inline)) inline SurfaceLane surfaceLane(float ox, float oy, float oz,
                                                              float dx, float dy, float dz, float t,
                                                              float ax, float ay, float az, float s,
                                                              bool isSphere) {
    const float x = ox + t * dx, y = oy + t * dy, z = oz + t * dz;
    // Sphere: c + (p − c)·(r / |p − c|); the outward normal is the point's offset from c.
    const float rx = x - ax, ry = y - ay, rz = z - az;
    const float len = std::sqrt(rx * rx + ry * ry + rz * rz);
    const float k = s / len;
    const bool onRadius = len > 0.0f;
    const float sx = onRadius ? ax + rx * k : x;
    const float sy = onRadius ? ay + ry * k : y;
    const float sz = onRadius ? az + rz * k : z;
    // Plane: p − (n·p − offset)·n; its normal is its own.
    const float dist = ax * x + ay * y + az * z - s;
    const float qx = x - dist * ax, qy = y - dist * ay, qz = z - dist * az;
    SurfaceLane out;
    out.px = isSphere ? sx : qx, out.py = isSphere ? sy : qy, out.pz = isSphere ? sz : qz;
    const float gx = isSphere ? sx - ax : ax;
    const float gy = isSphere ? sy - ay : ay;
    const float gz = isSphere ? sz - az : az;
    // faceNormals: unit (or −d where the length is zero or not finite), towards the ray.
    const float glen = std::sqrt(gx * gx + gy * gy + gz * gz);
    const bool usable = glen > 0.0f && glen < kInfinity;
    const float inv = 1.0f / glen;
    const float ux = usable ? gx * inv : -dx;
    const float uy = usable ? gy * inv : -dy;
    const float uz = usable ? gz * inv : -dz;
    out.entering = ux * dx + uy * dy + uz * dz < 0.0f;
    out.gx = out.entering ? ux : -ux;
    out.gy = out.entering ? uy : -uy;
    out.gz = out.entering ? uz : -uz;
    return out;
}

} // namespace

HitRecord SceneGeometry::surfaceRecord(const Object& o, const Ray& ray,
                                       const NearestHit& hit) const {
    const bool isSphere = o.kind == ShapeKind::Sphere;
    const float s = isSphere ? o.b.x : o.scalar;
    const SurfaceLane l =
        surfaceLane(ray.origin.x, ray.origin.y, ray.origin.z, ray.direction.x, ray.direction.y,
                    ray.direction.z, hit.t, o.a.x, o.a.y, o.a.z, s, isSphere);
    HitRecord rec;
    rec.t = hit.t;
    rec.object = std::uint32_t(hit.object);
    rec.position = {l.px, l.py, l.pz};
    rec.normal = rec.geometricNormal = {l.gx, l.gy, l.gz};
    rec.entering = l.entering;
    return rec;
}

void SceneGeometry::hitRecordLanes(const RayLanes& r, const NearestHit* hits, int lanes,
                                   HitLanes& out) const {
    // Per lane: the sphere's centre and radius, or the plane's unit normal and offset. Lanes
    // of other shapes and past `lanes` get a unit plane through the origin, so that their
    // (discarded) arithmetic stays finite.
    alignas(64) float ax[kHitLanes], ay[kHitLanes], az[kHitLanes], s[kHitLanes], t[kHitLanes];
    alignas(64) std::int32_t sphere[kHitLanes], vector[kHitLanes];
    alignas(64) float ox[kHitLanes], oy[kHitLanes], oz[kHitLanes];
    alignas(64) float dx[kHitLanes], dy[kHitLanes], dz[kHitLanes];
    for (int i = 0; i < kHitLanes; ++i) {
        ax[i] = 0.0f, ay[i] = 1.0f, az[i] = 0.0f, s[i] = 0.0f, t[i] = 0.0f;
        sphere[i] = 0, vector[i] = 0;
    }
    for (int i = 0; i < lanes; ++i) {
        const NearestHit& h = hits[i];
        const Object& o = m_objects[std::size_t(h.object)];
        if (!takesSurfaceLane(o)) {
            out.set(i, hitRecord(r.ray(i), h));
            continue;
        }
        const bool isSphere = o.kind == ShapeKind::Sphere;
        ax[i] = o.a.x, ay[i] = o.a.y, az[i] = o.a.z, s[i] = isSphere ? o.b.x : o.scalar;
        sphere[i] = isSphere, vector[i] = 1;
        t[i] = h.t;
        out.t[i] = h.t;
        out.object[i] = std::uint32_t(h.object);
    }
    // Lanes past `lanes` repeat lane 0's ray (finite, unused).
    for (int i = 0; i < kHitLanes; ++i) {
        const int j = i < lanes ? i : 0;
        ox[i] = r.ox[j], oy[i] = r.oy[j], oz[i] = r.oz[j];
        dx[i] = r.dx[j], dy[i] = r.dy[j], dz[i] = r.dz[j];
    }
    alignas(64) std::int32_t entering[kHitLanes];
#pragma GCC ivdep
    for (int i = 0; i < kHitLanes; ++i) {
        const SurfaceLane l = surfaceLane(ox[i], oy[i], oz[i], dx[i], dy[i], dz[i], t[i], ax[i],
                                          ay[i], az[i], s[i], sphere[i] != 0);
        const bool keep = vector[i] == 0;
        out.px[i] = keep ? out.px[i] : l.px, out.py[i] = keep ? out.py[i] : l.py;
        out.pz[i] = keep ? out.pz[i] : l.pz;
        out.nx[i] = keep ? out.nx[i] : l.gx, out.ny[i] = keep ? out.ny[i] : l.gy;
        out.nz[i] = keep ? out.nz[i] : l.gz;
        out.gx[i] = keep ? out.gx[i] : l.gx, out.gy[i] = keep ? out.gy[i] : l.gy;
        out.gz[i] = keep ? out.gz[i] : l.gz;
        entering[i] = std::int32_t(l.entering);
    }
    std::uint32_t bits = out.entering;
    for (int i = 0; i < lanes; ++i) {
        if (vector[i] != 0) {
            bits = (bits & ~(1u << i)) | (std::uint32_t(entering[i]) << i);
        }
    }
    out.entering = bits;
}

} // namespace sightline
