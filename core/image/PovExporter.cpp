// The POV-Ray 3.7 version of a scene. Mapping, as checked against POV-Ray 3.7.0.10 (Debian)
// by tests/test_pov_export.cpp, which renders a scene with both and compares the images:
//
// Coordinates. Ours are right-handed, POV-Ray's left-handed; both have y up. Mirroring z,
// S = diag(1, 1, −1), turns one into the other: every world-space point and vector (camera,
// lights, plane offsets of patterns) is written as S·p. Shapes stay in their own object space,
// exactly as the scene file gives them, and carry the matrix S·renderFromObject (an improper
// matrix, det < 0, which POV-Ray handles like any other).
//
// POV-Ray's `matrix <v00, v01, v02, v10, ..., v32>` is in row-vector convention:
// p' = (x, y, z, 1)·V, so (v00, v01, v02) is the image of the x axis and (v30, v31, v32) the
// translation. Our Mat4d is column-vector (p' = M·p) and column-major, so row i of V is column i
// of M (glm's m[i]), first three rows of it; S negates the z component of each. translate(1, 2, 3)
// becomes `matrix <1, 0, 0, 0, 1, 0, 0, 0, -1, 1, 2, -3>`.
//
// Camera. `location S·eye`, `sky S·up`, `look_at S·look_at`, `right x*W/H`, `up y`, and the
// horizontal `angle` 2·atan(tan(fov_y/2)·W/H) in degrees (POV-Ray's angle is horizontal: the
// direction vector gets length ½|right|/tan(angle/2)). POV-Ray's right is sky × direction,
// which under the mirror is S·(f × up) = S·r, our screen right: the image is not mirrored. POV-Ray
// shoots its one ray per pixel (no antialiasing) through the pixel centre, as we do. W and H are
// the scene's image size; rendering at another aspect ratio makes POV-Ray print a warning.
//
// Settings. `max_trace_level maxDepth + 1` (POV-Ray counts the primary ray as level 1),
// `adc_bailout 1/512` (our kMinRayWeight in core/shading/Shading.h, so both trace the same
// ray tree), `assumed_gamma 1.0` (linear colours, like ours), `ambient_light` the scene's ambient
// intensity, `background` its background colour; point lights with shadows (POV-Ray's
// default), no fading.
//
// Materials, one `#declare Mat_<index> = material { texture { ... } interior { ... } }` each,
// index 0 the default material:
// - pigment `color rgb C`, or rgbt with `transmit` when transmit > 0 (clamped to 1: POV-Ray
//   has no amplifying transmission);
// - checker → `checker C0, C1 scale <s, s, -s>`: POV-Ray's checker, like ours, is a 3D checker
//   of unit cells, (⌊x⌋ + ⌊y⌋ + ⌊z⌋) odd → second colour, and the scale undoes the mirror so
//   the cells fall where ours do (without the −s every cell would flip colour). The texture
//   follows the object's matrix, so it stays in world space, as our patterns are. Our checker
//   looks a thousandth of a cell behind the surface (Material.h); for planes, which lie on
//   cell boundaries in practice, the material is moved by that thousandth towards the eye so
//   that POV-Ray picks the same cell;
// - finish { ambient ka, diffuse kd, phong ks, phong_size shininess, reflection reflect }:
//   POV-Ray's ambient is ka·C·ambient_light, its phong ks·(R·V)^phong_size times the light's
//   colour, its reflection reflect × the reflected ray, as in #37. POV-Ray scales a surface's
//   ambient and diffuse terms (not phong) by its opacity 1 − transmit; ka and kd are divided by
//   it to keep our model (transmit < 1);
// - transmit > 0 → `interior { ior }`. POV-Ray also lets `transmit` of a light through
//   transmitting objects onto the points they shadow, and reflects on total internal reflection.
//
// The oracle test checks geometry and flat colours (ambient only); the shading terms above were
// checked on single pixels by hand, and scenes/whitted.json renders visibly alike in both.
//
// Objects, in object space, then the matrix, then the material:
// - plane → `plane { normal, offset }`, sphere → `sphere { center, radius }`, box →
//   `box { min, max }`;
// - quadric → `quadric { <A, B, C>, <D, E, F>, <G, H, I>, J }` with POV-Ray's
//   A x² + B y² + C z² + D xy + E xz + F yz + G x + H y + I z + J, so from our
//   [a1, a2, a3, b1 (yz), b2 (xz), b3 (xy), c1, c2, c3, d]: <a1, a2, a3>, <b3, b2, b1>,
//   <c1, c2, c3>, d; `clipped_by { box { bounds } }` in object space (before the matrix), which
//   POV-Ray also uses as the bounding box;
// - mesh → `mesh2 { vertex_vectors, normal_vectors (smooth meshes), face_indices }`.
//
// Numbers are written in shortest round-trip form (std::to_chars), so nothing is rounded.
#include "core/image/PovExporter.h"

#include "core/shading/Shading.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

namespace sightline {

namespace {

// Material.h's CheckerPattern::at looks this far behind the surface, in cells.
constexpr double kCheckerStep = 1e-3;

Vec3d mirrorZ(const Vec3d& v) {
    return {v.x, v.y, -v.z};
}

// Appends every part to `out` (plain appends: no temporaries, and none of GCC 12's false
// -Wrestrict warnings about `"literal" + std::string&&`).
template <typename... Parts>
void put(std::string& out, const Parts&... parts) {
    (out.append(std::string_view(parts)), ...);
}

template <typename... Parts>
std::string cat(const Parts&... parts) {
    std::string out;
    put(out, parts...);
    return out;
}

template <typename T>
std::string num(T v) {
    if (v == T(0)) {
        v = T(0); // no "-0"
    }
    char buf[64];
    const auto result = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, result.ptr);
}

template <typename V>
std::string vec(const V& v) {
    return cat("<", num(v.x), ", ", num(v.y), ", ", num(v.z), ">");
}

std::string rgb(const Vec3d& c, double transmit) {
    if (transmit > 0) {
        return cat("color rgbt <", num(c.x), ", ", num(c.y), ", ", num(c.z), ", ", num(transmit),
                   ">");
    }
    return cat("color rgb ", vec(c));
}

// Names and paths go into `//` comments: keep them on their line.
std::string commentText(const std::string& text) {
    std::string out = text;
    for (char& ch : out) {
        if ((unsigned char)ch < 0x20 || ch == 0x7f) {
            ch = '?';
        }
    }
    return out;
}

// S·renderFromObject in POV-Ray's row-vector order (see the top of this file).
std::string povMatrix(const Transform& renderFromObject) {
    const Mat4d& m = renderFromObject.matrix();
    std::string out = "matrix <";
    for (int column = 0; column < 4; ++column) {
        for (int row = 0; row < 3; ++row) {
            const double value = row == 2 ? -m[column][row] : m[column][row];
            put(out, num(value), column != 3 || row != 2 ? ", " : ">");
        }
    }
    return out;
}

void writeMaterial(std::string& out, std::size_t index, const Material& m) {
    const double transmit = std::min(m.transmit, 1.0);
    // POV-Ray scales ambient and diffuse by the opacity 1 − transmit; undo that.
    const double opacity = transmit > 0 && transmit < 1 ? 1 - transmit : 1;
    const std::string id = std::to_string(index);
    put(out, "// material ", id, ": ", index == 0 ? std::string("(default)") : commentText(m.name),
        "\n");
    put(out, "#declare Mat_", id, " = material {\n", "    texture {\n");
    if (m.pattern) {
        const std::string s = num(m.pattern->size);
        put(out, "        pigment { checker ", rgb(m.pattern->colors[0], transmit), ", ",
            rgb(m.pattern->colors[1], transmit), " scale <", s, ", ", s, ", ",
            num(-m.pattern->size), "> }\n");
    } else {
        put(out, "        pigment { ", rgb(m.color, transmit), " }\n");
    }
    put(out, "        finish { ambient ", num(m.ka / opacity), " diffuse ", num(m.kd / opacity),
        " phong ", num(m.ks), " phong_size ", num(m.shininess), " reflection ", num(m.reflect),
        " }\n", "    }\n");
    if (transmit > 0) {
        put(out, "    interior { ior ", num(m.ior), " }\n");
    }
    put(out, "}\n");
}

void writeMesh(std::string& out, const MeshShape& shape) {
    const TriangleMesh& mesh = *shape.mesh;
    const auto list = [&out](const char* name, std::size_t count, auto&& item) {
        put(out, "    ", name, " {\n        ", std::to_string(count));
        for (std::size_t i = 0; i < count; ++i) {
            put(out, i % 4 == 0 ? ",\n        " : ", ", item(i));
        }
        put(out, "\n    }\n");
    };
    put(out, "mesh2 {\n");
    list("vertex_vectors", mesh.positions.size(),
         [&](std::size_t i) { return vec(mesh.positions[i]); });
    if (shape.smooth && mesh.normals.size() == mesh.positions.size()) {
        list("normal_vectors", mesh.normals.size(),
             [&](std::size_t i) { return vec(mesh.normals[i]); });
    }
    list("face_indices", mesh.triangles.size(), [&](std::size_t i) {
        const auto& t = mesh.triangles[i];
        return cat("<", std::to_string(t[0]), ", ", std::to_string(t[1]), ", ",
                   std::to_string(t[2]), ">");
    });
}

// The shape's opening, in object space, up to where the matrix goes.
void writeShape(std::string& out, const SceneObject& object) {
    std::visit(
        [&out](const auto& shape) {
            using T = std::decay_t<decltype(shape)>;
            if constexpr (std::is_same_v<T, PlaneShape>) {
                put(out, "plane {\n    ", vec(shape.normal), ", ", num(shape.offset), "\n");
            } else if constexpr (std::is_same_v<T, SphereShape>) {
                put(out, "sphere {\n    ", vec(shape.center), ", ", num(shape.radius), "\n");
            } else if constexpr (std::is_same_v<T, BoxShape>) {
                put(out, "box {\n    ", vec(shape.box.min), ", ", vec(shape.box.max), "\n");
            } else if constexpr (std::is_same_v<T, QuadricShape>) {
                const auto& q = shape.coefficients;
                // Ours: a1 a2 a3 b1(yz) b2(xz) b3(xy) c1 c2 c3 d; POV-Ray's: xx yy zz xy xz yz.
                put(out, "quadric {\n    <", num(q[0]), ", ", num(q[1]), ", ", num(q[2]), ">, <",
                    num(q[5]), ", ", num(q[4]), ", ", num(q[3]), ">, <", num(q[6]), ", ", num(q[7]),
                    ", ", num(q[8]), ">, ", num(q[9]), "\n");
                put(out, "    clipped_by { box { ", vec(shape.bounds.min), ", ",
                    vec(shape.bounds.max), " } }\n");
            } else {
                writeMesh(out, shape);
            }
        },
        object.shape);
}

// For a plane with a checker material: the world-space (ours) shift of the material that makes
// POV-Ray evaluate the checker a thousandth of a cell behind the plane as seen from the eye.
Vec3d checkerShift(const SceneObject& object, const Material& m, const Vec3d& eye) {
    const auto* plane = std::get_if<PlaneShape>(&object.shape);
    if (!plane || !m.pattern) {
        return Vec3d(0);
    }
    const Transform& t = object.renderFromObject;
    const Vec3d n = glm::normalize(t.normal(plane->normal));
    const double offset = glm::dot(n, t.point(plane->normal * plane->offset));
    const Vec3d towardsEye = glm::dot(n, eye) >= offset ? n : -n;
    return towardsEye * (m.pattern->size * kCheckerStep);
}

} // namespace

std::string exportPov(const Scene& scene, int maxDepth) {
    std::vector<Material> materials = scene.materials;
    if (materials.empty()) {
        materials.emplace_back();
    }
    const auto materialIndex = [&materials](int index) {
        return index >= 0 && std::size_t(index) < materials.size() ? std::size_t(index) : 0;
    };
    const double aspect = double(scene.width) / double(scene.height);
    const double angle =
        2 * std::atan(std::tan(radians(scene.camera.fovY) / 2) * aspect) * (180 / kPi);
    const std::string width = std::to_string(scene.width);
    const std::string height = std::to_string(scene.height);

    std::string out;
    put(out, "// POV-Ray 3.7 version of ",
        scene.source.empty() ? std::string("a sightline scene")
                             : commentText(scene.source.string()),
        ", written by `sightline export-pov`.\n");
    put(out, "// Right-handed scene coordinates mirrored in z; see core/image/PovExporter.cpp.\n");
    put(out, "// Render at the exported size without antialiasing: povray +W", width, " +H", height,
        " -A +MV3.7 FILE.pov\n");
    put(out, "#version 3.7;\n\n");
    put(out, "#if (abs(image_width / image_height - ", num(aspect), ") > 1e-6)\n");
    put(out, "    #warning \"exported for a ", width, "x", height,
        " image: other aspect ratios stretch it\"\n");
    put(out, "#end\n\n");

    put(out, "global_settings {\n");
    put(out, "    assumed_gamma 1.0\n");
    put(out, "    max_trace_level ", std::to_string(maxDepth + 1), "\n");
    put(out, "    adc_bailout ", num(double(kMinRayWeight)), "\n");
    put(out, "    ambient_light rgb ", vec(scene.ambient), "\n");
    put(out, "}\n\n");
    put(out, "background { color rgb ", vec(scene.background), " }\n\n");

    const CameraDesc& c = scene.camera;
    put(out, "camera {\n");
    put(out, "    perspective\n");
    put(out, "    location ", vec(mirrorZ(c.eye)), "\n");
    put(out, "    right x * ", num(aspect), "\n");
    put(out, "    up y\n");
    put(out, "    sky ", vec(mirrorZ(c.up)), "\n");
    put(out, "    angle ", num(angle), "\n");
    put(out, "    look_at ", vec(mirrorZ(c.lookAt)), "\n");
    put(out, "}\n\n");

    for (const PointLight& light : scene.lights) {
        put(out, "light_source { ", vec(mirrorZ(light.position)), " color rgb ", vec(light.color),
            " }\n");
    }
    if (!scene.lights.empty()) {
        put(out, "\n");
    }

    for (std::size_t i = 0; i < materials.size(); ++i) {
        writeMaterial(out, i, materials[i]);
    }
    put(out, "\n");

    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const SceneObject& object = scene.objects[i];
        const std::size_t material = materialIndex(object.material);
        put(out, "// object ", std::to_string(i + 1), ": ", shapeKindName(object.kind()));
        if (!object.name.empty()) {
            put(out, " \"", commentText(object.name), "\"");
        }
        put(out, "\n");
        writeShape(out, object);
        put(out, "    ", povMatrix(object.renderFromObject), "\n");
        put(out, "    material { Mat_", std::to_string(material));
        const Vec3d shift = checkerShift(object, materials[material], c.eye);
        if (shift != Vec3d(0)) {
            put(out, " translate ", vec(mirrorZ(shift)));
        }
        put(out, " }\n}\n");
    }
    return out;
}

} // namespace sightline
