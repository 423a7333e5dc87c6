#include "raytrace/FastIntersector.h"

namespace sightline {

namespace {

// t of the ray's crossing with normal · p = offset; false when parallel or outside `range`.
inline bool hitPlane(const Vec3f& normal, float offset, const Ray& ray, Interval range, float& t) {
    const float denom = glm::dot(normal, ray.direction);
    t = (offset - glm::dot(normal, ray.origin)) / denom;
    return denom != 0.0f && range.surrounds(t);
}

// Whether the ray crosses the plane inside `range`, without dividing: t = num / denom lies in
// (min, max) exactly when num lies between min·denom and max·denom (the order set by denom's
// sign). A parallel ray (denom = 0) never crosses.
inline bool crossesPlane(const Vec3f& normal, float offset, const Ray& ray, Interval range) {
    const float denom = glm::dot(normal, ray.direction);
    const float num = offset - glm::dot(normal, ray.origin);
    return denom > 0.0f   ? num > range.min * denom && num < range.max * denom
           : denom < 0.0f ? num < range.min * denom && num > range.max * denom
                          : false;
}

} // namespace

void FastIntersector::build(const Scene&, const SceneGeometry& geometry) {
    m_geometry = &geometry;
    m_planes.clear();
    m_objects.clear();
    std::vector<BoxF> boxes;
    for (std::size_t i = 0; i < geometry.size(); ++i) {
        if (geometry.kind(i) == ShapeKind::Plane) {
            const auto [normal, offset] = geometry.worldPlane(i);
            m_planes.push_back({normal, offset, std::uint32_t(i), geometry.transmit(i)});
        } else {
            m_objects.push_back(std::uint32_t(i));
            boxes.push_back(geometry.worldBounds(i));
        }
    }
    m_bounded.build(boxes, 2);
    // Store the object indices in the BVH's leaf order.
    std::vector<std::uint32_t> byLeaf(m_objects.size());
    for (std::size_t k = 0; k < byLeaf.size(); ++k) {
        byLeaf[k] = m_objects[m_bounded.order()[k]];
    }
    m_objects = std::move(byLeaf);
}

bool FastIntersector::intersect(const Ray& ray, Interval range, NearestHit& hit) const {
    bool found = false;
    auto testObject = [&](std::uint32_t object, float& tMax) {
        float t;
        std::int32_t triangle = -1;
        if (m_geometry->intersectObject(object, ray, {range.min, tMax}, t, triangle)) {
            tMax = t;
            hit = {t, std::int32_t(object), triangle};
            return true;
        }
        return false;
    };
    // Planes first: the floor is usually near, and its t prunes the BVH traversal.
    for (const Plane& p : m_planes) {
        float t;
        if (hitPlane(p.normal, p.offset, ray, range, t)) {
            range.max = t;
            hit = {t, std::int32_t(p.object), -1};
            found = true;
        }
    }
    found |= m_bounded.traverse<false>(
        ray, range, [&](std::uint32_t k, float& tMax) { return testObject(m_objects[k], tMax); });
    return found;
}

float FastIntersector::visibility(const Ray& ray, Interval range) const {
    // An opaque blocker ends the any-hit traversal (the test returns true); every transparent
    // object crossed passes its `transmit` once and the traversal goes on past it.
    float passed = 1.0f;
    auto testObject = [&](std::uint32_t object, float&) {
        float t;
        std::int32_t triangle = -1;
        if (!m_geometry->intersectObject(object, ray, range, t, triangle)) {
            return false;
        }
        passed *= m_geometry->transmit(object);
        return passed == 0.0f;
    };
    for (const Plane& p : m_planes) {
        if (crossesPlane(p.normal, p.offset, ray, range)) {
            if (p.transmit == 0.0f) {
                return 0.0f;
            }
            passed *= p.transmit;
        }
    }
    if (m_bounded.traverse<true>(ray, range, [&](std::uint32_t k, float& tMax) {
            return testObject(m_objects[k], tMax);
        })) {
        return 0.0f;
    }
    return passed;
}

} // namespace sightline
