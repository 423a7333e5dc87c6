#include "bench/LayerScene.h"

#include "core/scene/SceneError.h"

#include <algorithm>
#include <cmath>

namespace sightline {

namespace {

// One band of the rectangle [x0, x1] × [y1, y0] (y0 above) as `count` >= 2 triangles: a top
// points split the upper edge into ceil(count/2) equal parts and the lower into floor(count/2);
// walking both edges left to right, each triangle joins the current pair of points to the next
// point of whichever edge's next point is further left, so the triangles tile the band.
void addBand(TriangleMesh& mesh, long long count, double x0, double x1, double y0, double y1,
             double z) {
    const long long top = (count + 1) / 2, bottom = count / 2;
    auto topPoint = [&](long long i) {
        return Vec3f(Vec3d(x0 + (x1 - x0) * double(i) / double(top), y0, z));
    };
    auto bottomPoint = [&](long long j) {
        return Vec3f(Vec3d(x0 + (x1 - x0) * double(j) / double(bottom), y1, z));
    };
    long long i = 0, j = 0;
    while (i < top || j < bottom) {
        const bool advanceTop = j == bottom || (i < top && double(i + 1) / double(top) <=
                                                               double(j + 1) / double(bottom));
        const Vec3f a = topPoint(i), b = bottomPoint(j);
        const Vec3f c = advanceTop ? topPoint(i + 1) : bottomPoint(j + 1);
        const auto base = std::uint32_t(mesh.positions.size());
        // Facing the eye at −z: (b − a) × (c − a) must point to −z.
        const Vec3f n = glm::cross(b - a, c - a);
        mesh.positions.push_back(a);
        if (n.z < 0) {
            mesh.positions.push_back(b);
            mesh.positions.push_back(c);
        } else {
            mesh.positions.push_back(c);
            mesh.positions.push_back(b);
        }
        mesh.triangles.push_back({base, base + 1, base + 2});
        (advanceTop ? i : j) += 1;
    }
}

} // namespace

Scene generateLayerScene(long long triangles, int depth, int width, int height) {
    if (depth < 1 || triangles < 2LL * depth) {
        throw InputError("--sweep: " + std::to_string(triangles) + " triangles cannot make " +
                         std::to_string(depth) +
                         " layers (each layer needs at least 2 triangles: N >= 2 * depth)");
    }
    Scene s;
    s.width = width;
    s.height = height;
    s.camera.eye = {0, 0, kLayerEyeZ};
    s.camera.lookAt = {0, 0, kLayerNear};
    s.camera.fovY = 45;
    s.background = {0.05, 0.05, 0.1};
    s.maxDepth = 0;
    s.lights.push_back({Vec3d(-3, 5, -6), Vec3d(1)});
    s.materials.push_back(Material{});
    const double aspect = double(width) / double(height);
    const double tanHalf = std::tan(radians(s.camera.fovY) * 0.5);
    auto mesh = std::make_shared<TriangleMesh>();
    mesh->positions.reserve(std::size_t(3 * triangles));
    mesh->triangles.reserve(std::size_t(triangles));
    for (int l = 0; l < depth; ++l) {
        const double z =
            depth == 1 ? kLayerNear : kLayerNear + (kLayerFar - kLayerNear) * l / (depth - 1);
        // The frustum's cross-section at z: every pixel centre is half a pixel inside it.
        const double hh = (z - kLayerEyeZ) * tanHalf, hw = hh * aspect;
        const long long m = triangles / depth + (l < triangles % depth ? 1 : 0);
        // Rows so that the cells are about square: m ≈ 2·rows·columns, columns ≈ rows·aspect.
        const long long rows =
            std::clamp<long long>(std::llround(std::sqrt(double(m) / (2 * aspect))), 1, m / 2);
        for (long long r = 0; r < rows; ++r) {
            const long long count = m / rows + (r < m % rows ? 1 : 0);
            const double y0 = hh - 2 * hh * double(r) / double(rows);
            const double y1 = r + 1 == rows ? -hh : hh - 2 * hh * double(r + 1) / double(rows);
            addBand(*mesh, count, -hw, hw, y0, y1, z);
        }
    }
    SceneObject o;
    o.shape = MeshShape{mesh, "generated", false};
    o.name = "layers";
    s.objects.push_back(std::move(o));
    return s;
}

long long layerTrianglesFor(double pixelsPerTriangle, int depth, int width, int height) {
    const double n = double(width) * double(height) * depth / std::max(pixelsPerTriangle, 1e-9);
    return std::max<long long>(2LL * depth, std::llround(n));
}

} // namespace sightline
