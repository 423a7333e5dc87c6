// Axis-aligned boxes and bounding spheres: the two bounds every object carries (#36).
#pragma once

#include "core/math/Math.h"

#include <algorithm>

namespace sightline {

struct Box3d {
    Vec3d min{std::numeric_limits<double>::infinity()};
    Vec3d max{-std::numeric_limits<double>::infinity()};

    bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
    Vec3d center() const { return 0.5 * (min + max); }
    Vec3d extent() const { return max - min; }
    void expand(const Vec3d& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    void expand(const Box3d& b) {
        min = glm::min(min, b.min);
        max = glm::max(max, b.max);
    }
    bool contains(const Vec3d& p) const {
        return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y && p.z >= min.z &&
               p.z <= max.z;
    }
    Vec3d corner(int i) const {
        return {(i & 1) ? max.x : min.x, (i & 2) ? max.y : min.y, (i & 4) ? max.z : min.z};
    }
};

struct BoundingSphere {
    Vec3d center{0};
    double radius = 0;
};

} // namespace sightline
