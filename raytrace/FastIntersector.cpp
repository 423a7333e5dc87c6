#include "raytrace/FastIntersector.h"

namespace sightline {

void FastIntersector::build(const Scene&, const SceneGeometry& geometry) {
    m_geometry = &geometry;
    m_planes.clear();
    m_opaqueObjects.clear();
    m_transparentObjects.clear();
    std::vector<BoxF> opaqueBoxes, transparentBoxes;
    for (std::size_t i = 0; i < geometry.size(); ++i) {
        if (geometry.kind(i) == ShapeKind::Plane) {
            m_planes.push_back(std::uint32_t(i));
        } else if (geometry.transmit(i) > 0.0f) {
            m_transparentObjects.push_back(std::uint32_t(i));
            transparentBoxes.push_back(geometry.worldBounds(i));
        } else {
            m_opaqueObjects.push_back(std::uint32_t(i));
            opaqueBoxes.push_back(geometry.worldBounds(i));
        }
    }
    m_opaque.build(opaqueBoxes, 2);
    m_transparent.build(transparentBoxes, 2);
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
    for (std::uint32_t p : m_planes) {
        found |= testObject(p, range.max);
    }
    // Each traversal starts from the nearest hit so far, so it prunes what lies behind it.
    const auto viaBvh = [&](const WideBvh& bvh, const std::vector<std::uint32_t>& objects) {
        if (bvh.traverse<false>(ray, range, [&](std::uint32_t k, float& tMax) {
                return testObject(objects[k], tMax);
            })) {
            found = true;
            range.max = hit.t;
        }
    };
    viaBvh(m_opaque, m_opaqueObjects);
    viaBvh(m_transparent, m_transparentObjects);
    return found;
}

float FastIntersector::visibility(const Ray& ray, Interval range) const {
    float t;
    std::int32_t triangle;
    for (std::uint32_t p : m_planes) {
        if (m_geometry->transmit(p) == 0.0f &&
            m_geometry->intersectObject(p, ray, range, t, triangle)) {
            return 0.0f;
        }
    }
    const bool blocked = m_opaque.traverse<true>(ray, range, [&](std::uint32_t k, float&) {
        return m_geometry->intersectObject(m_opaqueObjects[k], ray, range, t, triangle);
    });
    if (blocked) {
        return 0.0f;
    }
    // Every transparent object crossed passes its share once: collect them all.
    float passed = 1.0f;
    for (std::uint32_t p : m_planes) {
        if (m_geometry->transmit(p) > 0.0f &&
            m_geometry->intersectObject(p, ray, range, t, triangle)) {
            passed *= m_geometry->transmit(p);
        }
    }
    m_transparent.traverse<false>(ray, range, [&](std::uint32_t k, float&) {
        const std::uint32_t object = m_transparentObjects[k];
        if (m_geometry->intersectObject(object, ray, range, t, triangle)) {
            passed *= m_geometry->transmit(object);
        }
        return false; // keep the full range: every crossing counts, not just the nearest
    });
    return passed;
}

} // namespace sightline
