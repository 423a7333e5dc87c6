// The scene model (sightline-scene/1): one description that every method renders — the ray
// tracer from the analytic shapes, the hidden-surface methods from their tessellation.
#pragma once

#include "core/geometry/Heightfield.h"
#include "core/geometry/Polyhedron.h"
#include "core/geometry/TriangleMesh.h"
#include "core/math/Bounds.h"
#include "core/math/Camera.h"
#include "core/math/Transform.h"
#include "core/scene/Animation.h"
#include "core/scene/Material.h"

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace sightline {

// normal · p = offset, with a unit normal (the loader normalises both).
struct PlaneShape {
    Vec3d normal{0, 1, 0};
    double offset = 0;
};

struct SphereShape {
    Vec3d center{0};
    double radius = 1;
};

struct BoxShape {
    Box3d box;
};

// a1x² + a2y² + a3z² + b1yz + b2xz + b3xy + c1x + c2y + c3z + d = 0 (#36), clipped by `bounds`.
struct QuadricShape {
    std::array<double, 10> coefficients{};
    Box3d bounds;

    double value(const Vec3d& p) const;
    Vec3d gradient(const Vec3d& p) const;
};

struct MeshShape {
    std::shared_ptr<const TriangleMesh> mesh;
    std::filesystem::path file;
    bool smooth = true;
};

// PolyhedronShape (core/geometry/Polyhedron.h) and HeightfieldShape (core/geometry/Heightfield.h)
// are built by their own functions, which check them.
// New alternatives go at the end: ShapeKind is the variant's index.
using Shape = std::variant<PlaneShape, SphereShape, BoxShape, QuadricShape, MeshShape,
                           PolyhedronShape, HeightfieldShape>;

enum class ShapeKind { Plane, Sphere, Box, Quadric, Mesh, Polyhedron, Heightfield };
const char* shapeKindName(ShapeKind kind);

struct SceneObject {
    Shape shape;
    Transform renderFromObject;   // object space → world space
    int material = 0;             // index into Scene::materials
    std::string name;             // optional, for messages and `sightline info`
    std::string pointer;          // JSON pointer of the object in its file, for messages
    std::vector<MotionOp> motion; // applied after renderFromObject (core/scene/Animation.h)

    ShapeKind kind() const { return ShapeKind(shape.index()); }
    // Object-space bounds (infinite for a plane).
    Box3d objectBounds() const;
    // World-space bounds: a box, and a sphere around it (#36). Infinite for planes.
    Box3d worldBounds() const;
    BoundingSphere worldSphere() const;
    bool bounded() const { return kind() != ShapeKind::Plane; }
};

struct PointLight {
    Vec3d position{0};
    Vec3d color{1};
};

struct Scene {
    std::filesystem::path source; // the file it was loaded from ("" when built in code)
    int width = 640;
    int height = 480;
    CameraDesc camera;
    Vec3d background{0};
    Vec3d ambient{1};
    int maxDepth = 5;
    std::vector<PointLight> lights;
    std::vector<Material> materials; // index 0 is the default material
    std::vector<SceneObject> objects;
    // The scene's animation ("animation" in the file); none for a still scene.
    std::optional<AnimationDesc> animation;

    // The box around every bounded object (planes excluded); empty when there are none.
    Box3d boundedExtent() const;
};

} // namespace sightline
