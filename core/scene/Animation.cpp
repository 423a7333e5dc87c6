#include "core/scene/Animation.h"

#include <algorithm>

namespace sightline {

Transform MotionOp::at(double seconds, const Vec3d& pivot) const {
    switch (kind) {
    case Kind::Rotate:
        // #21: rotation about an axis through a point = translate, rotate, translate back.
        return Transform::rotateAbout(aboutPivot ? pivot : point, axis, degPerSecond * seconds);
    case Kind::Translate:
        return Transform::translate(velocity * seconds);
    case Kind::Orbit: {
        // The pivot moves on its circle; the object only translates, so it keeps facing the
        // same way (a moon that does not spin).
        const Vec3d moved =
            Transform::rotateAbout(point, axis, degPerSecond * seconds).point(pivot);
        return Transform::translate(moved - pivot);
    }
    }
    return {};
}

namespace {

Vec3d lerp(const Vec3d& a, const Vec3d& b, double u) {
    return a + (b - a) * u;
}

// Cubic Hermite on [t0, t1] with values p0, p1 and time derivatives m0, m1.
Vec3d hermite(const Vec3d& p0, const Vec3d& m0, const Vec3d& p1, const Vec3d& m1, double h,
              double u) {
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u;
    const double h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    return h00 * p0 + h10 * h * m0 + h01 * p1 + h11 * h * m1;
}

// The Catmull-Rom tangent at key i for non-uniform key times: the central difference
// (P[i+1] − P[i−1]) / (t[i+1] − t[i−1]); one-sided at the ends.
template <typename Get>
Vec3d tangent(const std::vector<CameraKey>& keys, std::size_t i, Get get) {
    const std::size_t lo = i == 0 ? 0 : i - 1;
    const std::size_t hi = std::min(i + 1, keys.size() - 1);
    return (get(keys[hi]) - get(keys[lo])) / (keys[hi].time - keys[lo].time);
}

} // namespace

CameraDesc CameraPath::at(const CameraDesc& base, double seconds) const {
    switch (kind) {
    case Kind::None:
        return base;
    case Kind::Orbit: {
        const Transform r = Transform::rotateAbout(center, axis, degPerSecond * seconds);
        CameraDesc c = base;
        c.eye = r.point(base.eye);
        c.lookAt = r.point(base.lookAt);
        c.up = r.vector(base.up);
        return c;
    }
    case Kind::Keys:
        break;
    }
    if (keys.empty()) {
        return base;
    }
    if (seconds <= keys.front().time) {
        return keys.front().camera;
    }
    if (seconds >= keys.back().time) {
        return keys.back().camera;
    }
    // The segment [keys[i], keys[i+1]] that holds `seconds`.
    const auto next = std::upper_bound(keys.begin(), keys.end(), seconds,
                                       [](double s, const CameraKey& k) { return s < k.time; });
    const std::size_t i = std::size_t(next - keys.begin()) - 1;
    const CameraKey& a = keys[i];
    const CameraKey& b = keys[i + 1];
    const double h = b.time - a.time;
    const double u = (seconds - a.time) / h;
    CameraDesc c;
    if (!catmullRom) {
        c.eye = lerp(a.camera.eye, b.camera.eye, u);
        c.lookAt = lerp(a.camera.lookAt, b.camera.lookAt, u);
        c.up = lerp(a.camera.up, b.camera.up, u);
        c.fovY = a.camera.fovY + (b.camera.fovY - a.camera.fovY) * u;
        return c;
    }
    auto eye = [](const CameraKey& k) { return k.camera.eye; };
    auto look = [](const CameraKey& k) { return k.camera.lookAt; };
    auto up = [](const CameraKey& k) { return k.camera.up; };
    auto fov = [](const CameraKey& k) { return Vec3d(k.camera.fovY); };
    c.eye =
        hermite(a.camera.eye, tangent(keys, i, eye), b.camera.eye, tangent(keys, i + 1, eye), h, u);
    c.lookAt = hermite(a.camera.lookAt, tangent(keys, i, look), b.camera.lookAt,
                       tangent(keys, i + 1, look), h, u);
    c.up = hermite(a.camera.up, tangent(keys, i, up), b.camera.up, tangent(keys, i + 1, up), h, u);
    c.fovY = hermite(Vec3d(a.camera.fovY), tangent(keys, i, fov), Vec3d(b.camera.fovY),
                     tangent(keys, i + 1, fov), h, u)
                 .x;
    return c;
}

CameraPath defaultOrbit(const CameraDesc& camera) {
    CameraPath p;
    p.kind = CameraPath::Kind::Orbit;
    p.center = camera.lookAt;
    p.axis = camera.up;
    p.degPerSecond = kDefaultOrbitDegPerSecond;
    return p;
}

} // namespace sightline
