// `roberts`, step 4 (#35): penetration lines, where two convex bodies pass into each other.
// The boundary of A ∩ B is made of pieces of A's faces and of B's faces; where a piece of a
// face of A meets a piece of a face of B runs a penetration line. Each face of A is clipped by
// B's planes (Sutherland–Hodgman, every side remembering the plane that made it): the sides
// made by a plane of B lie on that face of B, inside B, and on the face of A, so they are
// exactly the penetration lines. Clipping B's faces by A gives the same segments again, so
// one direction is enough.
//
// The segments do not depend on the view: roberts finds them once per scene and only tests
// their visibility per frame.
#pragma once

#include "hsr/RobertsBody.h"

#include <cstdint>
#include <vector>

namespace sightline {

struct PenetrationSegment {
    Vec3d a{0}, b{0};
    std::uint32_t bodyA = 0, faceA = 0; // the face of A it lies on (A: the clipped body)
    std::uint32_t bodyB = 0, faceB = 0; // the face of B it lies on
};

// Appends the penetration segments of bodies[a] and bodies[b] to `out`. A point counts as
// inside B when it is at least `margin` deep, so bodies that only touch have none.
void penetrationSegments(const std::vector<RobertsBody>& bodies, std::uint32_t a, std::uint32_t b,
                         double margin, std::vector<PenetrationSegment>& out);

} // namespace sightline
