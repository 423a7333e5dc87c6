// The notes' ray-casting method (#36), step by step, as the faithful baseline:
//   1. per object: surface coefficients, a bounding sphere and a bounding box (set-up);
//   2. per ray: the bounding-sphere test with the t_min formula → the candidate list (CAT);
//   3. the transform that aligns the ray with the z axis;
//   4. per candidate: the box test in the aligned frame (the box's projection must straddle
//      x' = 0 and y' = 0), then the quadric transformed into the aligned frame, where x' = y' = 0
//      leaves a quadratic in z' → the hit list (SP);
//   5. the nearest hit; SceneGeometry applies the inverse transform for the hit record.
// Spheres and planes are quadrics here too. Polyhedra, after the same bound tests, are clipped by
// #23's three-dimensional Cyrus–Beck in double precision (the ray's line against every plane).
// Boxes, meshes and heightfields (a triangle mesh of their grid) are not quadrics: after the
// same bound tests they use the direct object-space test (the notes do not cover them).
#pragma once

#include "raytrace/Intersector.h"

#include <vector>

namespace sightline {

class SeedIntersector final : public Intersector {
public:
    const char* name() const override { return "seed"; }
    void build(const Scene& scene, const SceneGeometry& geometry) override;
    bool intersect(const Ray& ray, Interval range, NearestHit& hit) const override;
    float visibility(const Ray& ray, Interval range) const override;

private:
    struct Object {
        bool bounded = true;
        bool quadric = false; // sphere, plane, quadric: solved in the aligned frame
        Vec3d sphereCenter{0};
        double sphereRadius2 = 0;
        std::array<Vec3d, 8> boxCorners{}; // the object's bounds box, world space
        Mat4d coefficients{0.0};           // symmetric 4×4 form of the quadric, object space
        Mat4d objectFromRender{1.0};
        bool clipped = false; // quadrics: hits must lie inside the object-space bounds
        Box3d bounds;
        std::vector<Vec4d> planes; // polyhedra: n·p + w ≤ 0, object space (empty otherwise)
    };
    // The rigid transform that maps the ray's origin to 0 and its direction to +z.
    struct AlignedFrame {
        Mat4d alignedFromRender;
        Mat4d renderFromAligned;
    };
    static AlignedFrame alignRay(const RayD& ray);
    bool passesBoxTest(const Object& o, const AlignedFrame& frame) const;
    // The ray parameter of the quadric's nearest root in `range`, in the aligned frame.
    bool solveAligned(const Object& o, const AlignedFrame& frame, double directionLength,
                      Interval range, float& t) const;
    // #23 for a polyhedron: the nearest of the ray's entry and exit t in `range`, and the plane.
    bool clipPolyhedron(const Object& o, const Ray& ray, Interval range, float& t,
                        std::int32_t& plane) const;
    // Steps 2–4 for one object: false when it is not hit inside `range`.
    bool testObject(std::size_t i, const Ray& ray, const RayD& rayD, double directionLength,
                    const AlignedFrame& frame, Interval range, float& t,
                    std::int32_t& triangle) const;

    const SceneGeometry* m_geometry = nullptr;
    std::vector<Object> m_objects;
};

} // namespace sightline
