// SceneGeometry::intersectPacket: the per-shape tests of SceneGeometry.h for a packet of rays at
// once (AVX-512 or AVX2 + FMA, RayPacket.h). Each kernel is the scalar one written lane-wise — the
// same sphere formula without cancellation, the same slab test with its NaN rules, the same stable
// quadratic and bounds clip — so a lane's answer matches intersectObject on its ray to float
// rounding. Meshes, whose own BVH the lanes would leave at once, run the scalar test lane by lane;
// so does every shape on CPUs without AVX2.
#include "raytrace/SceneGeometry.h"

namespace sightline {

unsigned SceneGeometry::intersectLaneByLane(std::size_t index, const RayPacket& packet,
                                            unsigned lanes, const float* tMax, float* tHit,
                                            std::int32_t* triangle) const {
    unsigned hits = 0;
    for (unsigned m = lanes; m; m &= m - 1) {
        const int lane = __builtin_ctz(m);
        if (intersectObject(index, packet.ray(lane), {packet.tMin[lane], tMax[lane]}, tHit[lane],
                            triangle[lane])) {
            hits |= 1u << lane;
        }
    }
    return hits;
}

#if defined(SIGHTLINE_PACKET_SIMD)

namespace {

using namespace simd;

// A packet's rays in an object's space: eight origins and directions.
struct PacketRays {
    V ox, oy, oz, dx, dy, dz;
};

// p' = L p + offset, lane-wise (glm is column-major: L[column][row]).
template <typename Affine>
PacketRays transformed(const Affine& f, const PacketRays& r, bool identity) {
    if (identity) {
        return r;
    }
    const Mat3f& L = f.linear;
    const auto row = [&](int k, V x, V y, V z, float offset) {
        return add(dot3(splat(L[0][k]), x, splat(L[1][k]), y, splat(L[2][k]), z), splat(offset));
    };
    return {row(0, r.ox, r.oy, r.oz, f.offset.x), row(1, r.ox, r.oy, r.oz, f.offset.y),
            row(2, r.ox, r.oy, r.oz, f.offset.z), row(0, r.dx, r.dy, r.dz, 0.0f),
            row(1, r.dx, r.dy, r.dz, 0.0f),       row(2, r.dx, r.dy, r.dz, 0.0f)};
}

// The nearer of two ordered roots inside the range, else the farther; the mask says whether
// that one is inside.
M pickRoot(V t0, V t1, V tMin, V tMax, V& t) {
    t = select(surrounds(t0, tMin, tMax), t0, t1);
    return surrounds(t, tMin, tMax);
}

// |o + t d − c|² = r², as SceneGeometry::intersectObject.
M sphere(const PacketRays& r, const Vec3f& centre, float radius2, V tMin, V tMax, V& t) {
    const V ocx = sub(r.ox, splat(centre.x));
    const V ocy = sub(r.oy, splat(centre.y));
    const V ocz = sub(r.oz, splat(centre.z));
    const V a = dot3(r.dx, r.dx, r.dy, r.dy, r.dz, r.dz);
    const V bh = dot3(ocx, r.dx, ocy, r.dy, ocz, r.dz);
    const V c = sub(dot3(ocx, ocx, ocy, ocy, ocz, ocz), splat(radius2));
    // Distance² from the centre to the ray's line, without cancellation.
    const V s = div(bh, a);
    const V px = sub(ocx, mul(s, r.dx));
    const V py = sub(ocy, mul(s, r.dy));
    const V pz = sub(ocz, mul(s, r.dz));
    const V disc = mul(a, sub(splat(radius2), dot3(px, px, py, py, pz, pz)));
    const M real = ge(disc, splat(0.0f));
    const V root = sqrt(max(disc, splat(0.0f)));
    const V negB = sub(splat(0.0f), bh);
    const V q = select(lt(bh, splat(0.0f)), add(negB, root), sub(negB, root));
    const V t0 = div(q, a);
    const V t1 = select(neq(q, splat(0.0f)), div(c, q), t0);
    return andMask(real, pickRoot(min(t0, t1), max(t0, t1), tMin, tMax, t));
}

// The slab test of ShapeKernels.h, with its NaN rules: a NaN slab distance never moves the
// running near/far values.
M slabs(const PacketRays& r, const Vec3f& lo, const Vec3f& hi, V& tNear, V& tFar) {
    tNear = splat(-kInfinity);
    tFar = splat(kInfinity);
    const V o[3] = {r.ox, r.oy, r.oz};
    const V d[3] = {r.dx, r.dy, r.dz};
    for (int axis = 0; axis < 3; ++axis) {
        const V inv = div(splat(1.0f), d[axis]);
        const V t0 = mul(sub(splat(lo[axis]), o[axis]), inv);
        const V t1 = mul(sub(splat(hi[axis]), o[axis]), inv);
        const M swap = gt(t0, t1);
        tNear = max(select(swap, t1, t0), tNear);
        tFar = min(select(swap, t0, t1), tFar);
    }
    return le(tNear, tFar);
}

M box(const PacketRays& r, const Vec3f& lo, const Vec3f& hi, V tMin, V tMax, V& t) {
    V tNear, tFar;
    const M hit = slabs(r, lo, hi, tNear, tFar);
    return andMask(hit, pickRoot(tNear, tFar, tMin, tMax, t));
}

// Inside the bounds box widened by insideBox's slack (constant per object).
M insideSlackBox(const PacketRays& r, V t, const Vec3f& lo, const Vec3f& hi) {
    constexpr float kSlack = 1e-6f;
    const V p[3] = {fma(t, r.dx, r.ox), fma(t, r.dy, r.oy), fma(t, r.dz, r.oz)};
    M inside = allTrue();
    for (int axis = 0; axis < 3; ++axis) {
        const float s = kSlack * std::max(1.0f, std::max(std::abs(lo[axis]), std::abs(hi[axis])));
        inside = andMask(
            inside, andMask(ge(p[axis], splat(lo[axis] - s)), le(p[axis], splat(hi[axis] + s))));
    }
    return inside;
}

// The quadric of the notes' #36 in object space, clipped by its bounds; roots by the stable
// form of Quadratic.h (a = 0 is the linear case).
M quadric(const PacketRays& r, const float* q, const Vec3f& lo, const Vec3f& hi, V tMin, V tMax,
          V& t) {
    const V q0 = splat(q[0]), q1 = splat(q[1]), q2 = splat(q[2]), q3 = splat(q[3]),
            q4 = splat(q[4]), q5 = splat(q[5]), q6 = splat(q[6]), q7 = splat(q[7]),
            q8 = splat(q[8]);
    const V &ox = r.ox, &oy = r.oy, &oz = r.oz, &dx = r.dx, &dy = r.dy, &dz = r.dz;
    const V a = add(dot3(mul(q0, dx), dx, mul(q1, dy), dy, mul(q2, dz), dz),
                    dot3(mul(q3, dy), dz, mul(q4, dx), dz, mul(q5, dx), dy));
    const V mixed = dot3(q3, add(mul(oy, dz), mul(oz, dy)), q4, add(mul(ox, dz), mul(oz, dx)), q5,
                         add(mul(ox, dy), mul(oy, dx)));
    const V b =
        add(add(mul(splat(2.0f), dot3(mul(q0, ox), dx, mul(q1, oy), dy, mul(q2, oz), dz)), mixed),
            dot3(q6, dx, q7, dy, q8, dz));
    const V c = add(add(dot3(mul(q0, ox), ox, mul(q1, oy), oy, mul(q2, oz), oz),
                        dot3(mul(q3, oy), oz, mul(q4, ox), oz, mul(q5, ox), oy)),
                    add(dot3(q6, ox, q7, oy, q8, oz), splat(q[9])));
    const V zero = splat(0.0f);
    // Quadratic roots.
    const V disc = sub(mul(b, b), mul(mul(splat(4.0f), a), c));
    const V root = sqrt(max(disc, zero));
    const V qq = mul(splat(-0.5f), select(lt(b, zero), sub(b, root), add(b, root)));
    V t0 = div(qq, a);
    V t1 = div(c, qq);
    const M doubleZero = eq(qq, zero);
    t0 = select(doubleZero, zero, t0);
    t1 = select(doubleZero, zero, t1);
    M real = ge(disc, zero);
    // Linear case.
    const M linear = eq(a, zero);
    const V tLinear = div(sub(zero, c), b);
    t0 = select(linear, tLinear, t0);
    t1 = select(linear, tLinear, t1);
    real = selectMask(linear, neq(b, zero), real);
    const V lo0 = min(t0, t1), hi0 = max(t0, t1);
    // The nearer root may be clipped away by the bounds.
    const M ok0 = andMask(surrounds(lo0, tMin, tMax), insideSlackBox(r, lo0, lo, hi));
    const M ok1 = andMask(surrounds(hi0, tMin, tMax), insideSlackBox(r, hi0, lo, hi));
    t = select(ok0, lo0, hi0);
    return andMask(real, orMask(ok0, ok1));
}

} // namespace

unsigned SceneGeometry::intersectPacket(std::size_t index, const RayPacket& packet, unsigned lanes,
                                        const float* tMax, float* tHit,
                                        std::int32_t* triangle) const {
    const Object& o = m_objects[index];
    if (o.kind == ShapeKind::Mesh || o.kind == ShapeKind::Plane ||
        o.kind == ShapeKind::Heightfield || o.kind == ShapeKind::Polyhedron) {
        // The mesh's own BVH (a heightfield's too) is traversed ray by ray; polyhedra (#23's
        // per-plane loop) and planes take the scalar test lane by lane as well.
        return intersectLaneByLane(index, packet, lanes, tMax, tHit, triangle);
    }
    const PacketRays world{load(packet.ox), load(packet.oy), load(packet.oz),
                           load(packet.dx), load(packet.dy), load(packet.dz)};
    const PacketRays r = transformed(o.objectFromRender, world, o.identity);
    const V tMin = load(packet.tMin);
    const V tEnd = load(tMax);
    V t;
    M hit;
    switch (o.kind) {
    case ShapeKind::Sphere:
        hit = sphere(r, o.a, o.scalar, tMin, tEnd, t);
        break;
    case ShapeKind::Box:
        hit = box(r, o.a, o.b, tMin, tEnd, t);
        break;
    default: // Quadric
        hit = quadric(r, o.q, o.a, o.b, tMin, tEnd, t);
        break;
    }
    store(tHit, t);
    return bits(hit) & lanes;
}

#else

unsigned SceneGeometry::intersectPacket(std::size_t index, const RayPacket& packet, unsigned lanes,
                                        const float* tMax, float* tHit,
                                        std::int32_t* triangle) const {
    return intersectLaneByLane(index, packet, lanes, tMax, tHit, triangle);
}

#endif

} // namespace sightline
