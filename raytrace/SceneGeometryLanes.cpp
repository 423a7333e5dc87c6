// SceneGeometry::hitRecordLanes: the hit records of a block of hits in SoA, for the ray tracer's
// shading blocks. The point on the ray, its re-projection onto the surface and the faced normals
// of untransformed spheres and of planes are one function of plain float operations
// (`surfaceLane`), those of transformed spheres, boxes and clipped quadrics another, with each
// lane's object affine maps as inputs (`placedLane`); the block's loops apply them to all lanes
// at once (the compiler vectorises them) and the scalar hitRecord to one hit; each lane's
// result is selected by its own shape. Polyhedra, meshes and heightfields take the scalar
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

// Per lane, the constants of a transformed sphere, a box or a clipped quadric (the object-space
// shapes of placedLane), in SoA over N lanes: N = kHitLanes for a block, 1 for hitRecord.
template <int N>
struct PlacedInputs {
    // objectFromRender (columns f0..f2, offset fo), renderFromObject (r0..r2, ro) and the
    // normals' matrix (n0..n2), each column as x, y, z arrays.
    alignas(64) float f[9][N], fo[3][N], r[9][N], ro[3][N], nm[9][N];
    alignas(64) float a[3][N], b[3][N]; // sphere centre and radius in b[0]; box/quadric bounds
    alignas(64) float q[10][N];
    alignas(64) std::int32_t kind[N]; // 0 sphere, 1 box, 2 quadric
    alignas(64) std::int32_t identity[N];
};

// Column-major 3×3 (column c, row k at m[3c + k]) times (x, y, z): glm's operation order.
template <int N>
__attribute__((always_inline)) inline void multiply(const float (&m)[9][N], int i, float x, float y,
                                                    float z, float& ox, float& oy, float& oz) {
    ox = m[0][i] * x + m[3][i] * y + m[6][i] * z;
    oy = m[1][i] * x + m[4][i] * y + m[7][i] * z;
    oz = m[2][i] * x + m[5][i] * y + m[8][i] * z;
}

// The box face nearest the object-space point (x, y, z) relative to the half-extents: its axis
// (the first of equal magnitudes) as one flag per axis, and whether it is the low face.
struct BoxFaceLane {
    std::int32_t x, y, z, low; // flags (bool members keep GCC from vectorising the loop)
};

__attribute__((always_inline)) inline BoxFaceLane
boxFaceLane(float lx, float ly, float lz, float hx, float hy, float hz, float x, float y, float z) {
    const float rx = (x - 0.5f * (lx + hx)) / (0.5f * (hx - lx));
    const float ry = (y - 0.5f * (ly + hy)) / (0.5f * (hy - ly));
    const float rz = (z - 0.5f * (lz + hz)) / (0.5f * (hz - lz));
    const bool yOverX = std::abs(ry) > std::abs(rx);
    const float best = yOverX ? ry : rx;
    const bool zOverBest = std::abs(rz) > std::abs(best);
    BoxFaceLane f;
    f.z = zOverBest;
    f.y = !zOverBest && yOverX;
    f.x = !zOverBest && !yOverX;
    f.low = (zOverBest ? rz : best) < 0.0f;
    return f;
}

// One Newton step of a point towards the quadric surface Q = 0 along ∇Q (lane i of `in`).
template <int N>
__attribute__((always_inline)) inline void newtonStep(const PlacedInputs<N>& in, int i, float& qx,
                                                      float& qy, float& qz) {
    const float value = in.q[0][i] * qx * qx + in.q[1][i] * qy * qy + in.q[2][i] * qz * qz +
                        in.q[3][i] * qy * qz + in.q[4][i] * qx * qz + in.q[5][i] * qx * qy +
                        in.q[6][i] * qx + in.q[7][i] * qy + in.q[8][i] * qz + in.q[9][i];
    const float g0 = 2 * in.q[0][i] * qx + in.q[4][i] * qz + in.q[5][i] * qy + in.q[6][i];
    const float g1 = 2 * in.q[1][i] * qy + in.q[3][i] * qz + in.q[5][i] * qx + in.q[7][i];
    const float g2 = 2 * in.q[2][i] * qz + in.q[3][i] * qy + in.q[4][i] * qx + in.q[8][i];
    const float gg = g0 * g0 + g1 * g1 + g2 * g2;
    const bool move = gg > 0.0f;
    const float f = value / gg;
    qx = move ? qx - f * g0 : qx, qy = move ? qy - f * g1 : qy, qz = move ? qz - f * g2 : qz;
}

// One hit on a transformed sphere, a box or a clipped quadric (lane i of `in`), in two halves
// (placedPoint, placedNormal; together "placedLane"): the ray into object space (unless the
// object is untransformed), p = o + t·d there, re-projected onto the analytic surface (pbrt:
// the sphere's radius, the box face's plane, two Newton steps along the quadric's gradient,
// stopping at a zero gradient); then the outward normal there, both back into world space, and
// faceNormals' facing. Branch-free: every shape's arithmetic is done and the lane's own kind
// selects, so that a loop of each half is vector code.
template <int N>
__attribute__((always_inline)) inline void
placedPoint(const PlacedInputs<N>& in, int i, float wox, float woy, float woz, float wdx, float wdy,
            float wdz, float t, float& px, float& py, float& pz) {
    const bool identity = in.identity[i] != 0;
    float ox, oy, oz, dx, dy, dz;
    multiply(in.f, i, wox, woy, woz, ox, oy, oz);
    // (Every input is loaded whatever the selects pick: a load under a condition keeps the
    // loop from being vectorised.)
    const float fox = in.fo[0][i], foy = in.fo[1][i], foz = in.fo[2][i];
    ox = identity ? wox : ox + fox, oy = identity ? woy : oy + foy;
    oz = identity ? woz : oz + foz;
    multiply(in.f, i, wdx, wdy, wdz, dx, dy, dz);
    dx = identity ? wdx : dx, dy = identity ? wdy : dy, dz = identity ? wdz : dz;
    const float x = ox + t * dx, y = oy + t * dy, z = oz + t * dz;
    const float ax = in.a[0][i], ay = in.a[1][i], az = in.a[2][i];
    const float bx = in.b[0][i], by = in.b[1][i], bz = in.b[2][i];
    const int kind = in.kind[i];
    // Sphere: c + (p − c)·(r / |p − c|).
    const float sx = x - ax, sy = y - ay, sz = z - az;
    const float len = std::sqrt(sx * sx + sy * sy + sz * sz);
    const float k = bx / len;
    const bool onRadius = len > 0.0f;
    const float spx = onRadius ? ax + sx * k : x, spy = onRadius ? ay + sy * k : y;
    const float spz = onRadius ? az + sz * k : z;
    // Box: the face's coordinate snapped onto its plane.
    const BoxFaceLane hitFace = boxFaceLane(ax, ay, az, bx, by, bz, x, y, z);
    const float bpx = hitFace.x != 0 ? (hitFace.low != 0 ? ax : bx) : x;
    const float bpy = hitFace.y != 0 ? (hitFace.low != 0 ? ay : by) : y;
    const float bpz = hitFace.z != 0 ? (hitFace.low != 0 ? az : bz) : z;
    // Quadric: p ← p − Q(p)·∇Q / |∇Q|², twice; a zero gradient (a cone's apex) leaves p.
    float qx = x, qy = y, qz = z;
    newtonStep(in, i, qx, qy, qz);
    newtonStep(in, i, qx, qy, qz);
    px = kind == 0 ? spx : (kind == 1 ? bpx : qx);
    py = kind == 0 ? spy : (kind == 1 ? bpy : qy);
    pz = kind == 0 ? spz : (kind == 1 ? bpz : qz);
}

// The second half of placedLane: the outward normal at the re-projected object-space point p,
// p and the normal in world space, faced to the world ray's direction d.
template <int N>
__attribute__((always_inline)) inline SurfaceLane placedNormal(const PlacedInputs<N>& in, int i,
                                                               float px, float py, float pz,
                                                               float wdx, float wdy, float wdz) {
    const bool identity = in.identity[i] != 0;
    const float rox = in.ro[0][i], roy = in.ro[1][i], roz = in.ro[2][i];
    const float ax = in.a[0][i], ay = in.a[1][i], az = in.a[2][i];
    const float bx = in.b[0][i], by = in.b[1][i], bz = in.b[2][i];
    const int kind = in.kind[i];
    // Outward normals at the refined point: p − c; the face's axis; the gradient.
    const BoxFaceLane face = boxFaceLane(ax, ay, az, bx, by, bz, px, py, pz);
    const float side = face.low != 0 ? -1.0f : 1.0f;
    const float gx = 2 * in.q[0][i] * px + in.q[4][i] * pz + in.q[5][i] * py + in.q[6][i];
    const float gy = 2 * in.q[1][i] * py + in.q[3][i] * pz + in.q[5][i] * px + in.q[7][i];
    const float gz = 2 * in.q[2][i] * pz + in.q[3][i] * py + in.q[4][i] * px + in.q[8][i];
    const float bnx = face.x != 0 ? side : 0.0f, bny = face.y != 0 ? side : 0.0f;
    const float bnz = face.z != 0 ? side : 0.0f;
    const bool sphere = kind == 0, box = kind == 1;
    const float snx = px - ax, sny = py - ay, snz = pz - az;
    float nx = box ? bnx : gx, ny = box ? bny : gy, nz = box ? bnz : gz;
    nx = sphere ? snx : nx, ny = sphere ? sny : ny, nz = sphere ? snz : nz;
    SurfaceLane out;
    float wx, wy, wz, mx, my, mz;
    multiply(in.r, i, px, py, pz, wx, wy, wz);
    multiply(in.nm, i, nx, ny, nz, mx, my, mz);
    out.px = identity ? px : wx + rox, out.py = identity ? py : wy + roy;
    out.pz = identity ? pz : wz + roz;
    nx = identity ? nx : mx, ny = identity ? ny : my, nz = identity ? nz : mz;
    // faceNormals: unit (or −d where the length is zero or not finite), towards the ray.
    const float glen = std::sqrt(nx * nx + ny * ny + nz * nz);
    const bool usable = glen > 0.0f && glen < kInfinity;
    const float inv = 1.0f / glen;
    const float ux = usable ? nx * inv : -wdx;
    const float uy = usable ? ny * inv : -wdy;
    const float uz = usable ? nz * inv : -wdz;
    out.entering = ux * wdx + uy * wdy + uz * wdz < 0.0f;
    out.gx = out.entering ? ux : -ux;
    out.gy = out.entering ? uy : -uy;
    out.gz = out.entering ? uz : -uz;
    return out;
}

} // namespace

template <typename Inputs>
void SceneGeometry::setPlacedLane(const Object& o, int lane, Inputs& in) {
    for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < 3; ++k) {
            in.f[3 * c + k][lane] = o.objectFromRender.linear[c][k];
            in.r[3 * c + k][lane] = o.renderFromObject.linear[c][k];
            in.nm[3 * c + k][lane] = o.normalToRender[c][k];
        }
        in.fo[c][lane] = o.objectFromRender.offset[c];
        in.ro[c][lane] = o.renderFromObject.offset[c];
        in.a[c][lane] = o.a[c];
        in.b[c][lane] = o.b[c];
    }
    for (int k = 0; k < 10; ++k) {
        in.q[k][lane] = o.q[k];
    }
    in.kind[lane] = o.kind == ShapeKind::Sphere ? 0 : (o.kind == ShapeKind::Box ? 1 : 2);
    in.identity[lane] = o.identity;
}

HitRecord SceneGeometry::placedRecord(const Object& o, const Ray& ray,
                                      const NearestHit& hit) const {
    PlacedInputs<1> in;
    setPlacedLane(o, 0, in);
    float px, py, pz;
    placedPoint(in, 0, ray.origin.x, ray.origin.y, ray.origin.z, ray.direction.x, ray.direction.y,
                ray.direction.z, hit.t, px, py, pz);
    const SurfaceLane l =
        placedNormal(in, 0, px, py, pz, ray.direction.x, ray.direction.y, ray.direction.z);
    HitRecord rec;
    rec.t = hit.t;
    rec.object = std::uint32_t(hit.object);
    rec.position = {l.px, l.py, l.pz};
    rec.normal = rec.geometricNormal = {l.gx, l.gy, l.gz};
    rec.entering = l.entering;
    return rec;
}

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
    PlacedInputs<kHitLanes> placed;
    alignas(64) std::int32_t placedLanes[kHitLanes];
    bool anyPlaced = false;
    for (int i = 0; i < kHitLanes; ++i) {
        placedLanes[i] = 0;
    }
    for (int i = 0; i < lanes; ++i) {
        const NearestHit& h = hits[i];
        const Object& o = m_objects[std::size_t(h.object)];
        if (takesPlacedLane(o)) {
            if (!anyPlaced) {
                placed = {}; // the other lanes: zeros (their arithmetic is discarded)
            }
            setPlacedLane(o, i, placed);
            placedLanes[i] = 1, anyPlaced = true;
            t[i] = h.t;
            out.t[i] = h.t;
            out.object[i] = std::uint32_t(h.object);
            continue;
        }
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
    if (anyPlaced) {
        // The transformed spheres', boxes' and quadrics' lanes, all at once.
        // (Two loops: GCC vectorises each half, not the whole.)
        alignas(64) float px[kHitLanes], py[kHitLanes], pz[kHitLanes];
#pragma GCC ivdep
        for (int i = 0; i < kHitLanes; ++i) {
            placedPoint(placed, i, ox[i], oy[i], oz[i], dx[i], dy[i], dz[i], t[i], px[i], py[i],
                        pz[i]);
        }
#pragma GCC ivdep
        for (int i = 0; i < kHitLanes; ++i) {
            const SurfaceLane l = placedNormal(placed, i, px[i], py[i], pz[i], dx[i], dy[i], dz[i]);
            const bool keep = placedLanes[i] == 0;
            out.px[i] = keep ? out.px[i] : l.px, out.py[i] = keep ? out.py[i] : l.py;
            out.pz[i] = keep ? out.pz[i] : l.pz;
            out.nx[i] = keep ? out.nx[i] : l.gx, out.ny[i] = keep ? out.ny[i] : l.gy;
            out.nz[i] = keep ? out.nz[i] : l.gz;
            out.gx[i] = keep ? out.gx[i] : l.gx, out.gy[i] = keep ? out.gy[i] : l.gy;
            out.gz[i] = keep ? out.gz[i] : l.gz;
            entering[i] = keep ? entering[i] : std::int32_t(l.entering);
            vector[i] = keep ? vector[i] : 1;
        }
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
