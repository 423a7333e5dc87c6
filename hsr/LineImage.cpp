#include "hsr/LineImage.h"

#include "core/image/VectorWriters.h"

#include <algorithm>
#include <cmath>

namespace sightline {

namespace {

// One segment, stepped one pixel at a time along its longer film axis (a DDA). 1/depth is
// affine along the projected segment, so each step's depth is 1 / lerp(1/za, 1/zb, s).
std::size_t drawSegment(const LineSegment& segment, const Vec3f& rgb, const Camera& camera,
                        Framebuffer& target) {
    Vec3d a = segment.a, b = segment.b;
    if (!clipToFront(camera, a, b, 1e-6)) {
        return 0;
    }
    const Vec3d pa = camera.toRaster(a);
    const Vec3d pb = camera.toRaster(b);
    const double dx = pb.x - pa.x;
    const double dy = pb.y - pa.y;
    // The film parameter range [s0, s1] inside the image (Liang-Barsky), so a segment that runs
    // far off the film costs only the pixels it crosses.
    double s0 = 0, s1 = 1;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {pa.x, double(target.width()) - pa.x, pa.y, double(target.height()) - pa.y};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0) {
            if (q[i] < 0) {
                return 0;
            }
            continue;
        }
        const double r = q[i] / p[i];
        if (p[i] < 0) {
            s0 = std::max(s0, r);
        } else {
            s1 = std::min(s1, r);
        }
    }
    if (s0 > s1) {
        return 0;
    }
    const double length = (s1 - s0) * std::max(std::abs(dx), std::abs(dy));
    const int steps = int(std::ceil(length));
    const double invA = 1.0 / pa.z;
    const double invB = 1.0 / pb.z;
    std::size_t written = 0;
    for (int k = 0; k <= steps; ++k) {
        const double s = steps == 0 ? s0 : s0 + (s1 - s0) * double(k) / double(steps);
        const int x = int(std::floor(pa.x + s * dx));
        const int y = int(std::floor(pa.y + s * dy));
        if (x < 0 || y < 0 || x >= target.width() || y >= target.height()) {
            continue;
        }
        const float z = float(1.0 / ((1.0 - s) * invA + s * invB));
        if (z < target.depth(x, y)) {
            target.setHit(x, y, rgb, z, Vec3f(0), segment.objectId);
            ++written;
        }
    }
    return written;
}

} // namespace

std::size_t drawVisibleLines(const VectorFrame& vectors, const Scene& scene, const Camera& camera,
                             Framebuffer& target) {
    target.clear(Vec3f(scene.background));
    std::size_t written = 0;
    for (const LineSegment& segment : vectors.segments) {
        if (segment.visible) {
            written += drawSegment(segment, Vec3f(materialColour(scene, segment.objectId)), camera,
                                   target);
        }
    }
    return written;
}

} // namespace sightline
