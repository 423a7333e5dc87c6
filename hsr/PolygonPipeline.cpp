// The #1 stages for the image-space methods: see PolygonPipeline.h.
#include "hsr/PolygonPipeline.h"

#include <algorithm>
#include <cmath>

namespace sightline {

FilmMapping::FilmMapping(const Camera& camera)
    : eye(camera.eye()), forward(camera.forward()), right(camera.right()), up(camera.up()) {
    // The camera's own ray through the film corner (W, 0) gives tan(fov/2)·aspect and
    // tan(fov/2) as its right and up components per unit of forward.
    const Vec3d d = camera.generateRayD(camera.width(), 0).direction;
    const double perForward = 1.0 / glm::dot(d, forward);
    const double tanX = glm::dot(d, right) * perForward;
    const double tanY = glm::dot(d, up) * perForward;
    kx = 2.0 * tanX / camera.width();
    ox = -tanX;
    ky = -2.0 * tanY / camera.height();
    oy = tanY;
}

void PolygonPipeline::setScene(const Scene& scene, const TessellationPolicy& policy) {
    m_worldPositions.clear();
    m_triangleIndex.clear();
    m_triangles.clear();
    for (const ObjectPolygons& object : scenePolygons(scene, policy)) {
        const TriangleMesh& mesh = object.mesh;
        const auto base = std::uint32_t(m_worldPositions.size());
        m_worldPositions.insert(m_worldPositions.end(), mesh.positions.begin(),
                                mesh.positions.end());
        for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
            const auto& tri = mesh.triangles[t];
            SceneTriangle s{};
            s.faceNormal = mesh.faceNormal(t);
            for (int k = 0; k < 3; ++k) {
                s.position[k] = mesh.positions[tri[std::size_t(k)]];
                s.normal[k] =
                    mesh.normals.empty() ? s.faceNormal : mesh.normals[tri[std::size_t(k)]];
                m_triangleIndex.push_back(base + tri[std::size_t(k)]);
            }
            s.objectId = object.objectId;
            s.material = object.material;
            m_triangles.push_back(s);
        }
    }
    prepare(scene);
}

void PolygonPipeline::setTriangles(const Scene& scene, std::vector<SceneTriangle> triangles) {
    m_worldPositions.clear();
    m_triangleIndex.clear();
    m_triangles = std::move(triangles);
    for (const SceneTriangle& s : m_triangles) {
        for (const Vec3f& p : s.position) {
            m_triangleIndex.push_back(std::uint32_t(m_worldPositions.size()));
            m_worldPositions.push_back(p);
        }
    }
    prepare(scene);
}

void PolygonPipeline::prepare(const Scene& scene) {
    // Room for a frame where every triangle passes unclipped, so the first frame does not grow
    // the arrays step by step (clipping can still need more: up to 8 vertices a triangle).
    m_cameraPositions.reserve(m_worldPositions.size());
    m_clipVertices.reserve(m_triangleIndex.size());
    m_clipPolygons.reserve(m_triangleIndex.size());
    m_projected.reserve(m_triangles.size());
    Box3d around = scene.boundedExtent();
    around.expand(scene.camera.eye);
    const double size = glm::length(around.extent());
    m_near = 1e-5 * (size > 0 ? size : 1.0);
}

namespace {

// Signed distance of a camera-space point to clip plane `k` (≥ 0 inside): the near plane and
// the four guard-band side planes through the eye.
double planeDistance(int k, const Vec3d& p, double near, double sideX, double sideY) {
    switch (k) {
    case 0:
        return p.z - near;
    case 1:
        return p.x + sideX * p.z;
    case 2:
        return sideX * p.z - p.x;
    case 3:
        return p.y + sideY * p.z;
    default:
        return sideY * p.z - p.y;
    }
}

bool lexicographicLess(const Vec3d& a, const Vec3d& b) {
    if (a.x != b.x) {
        return a.x < b.x;
    }
    if (a.y != b.y) {
        return a.y < b.y;
    }
    return a.z < b.z;
}

} // namespace

void PolygonPipeline::clip(std::uint32_t t) {
    const Vec3d c[3] = {m_cameraPositions[m_triangleIndex[3 * t]],
                        m_cameraPositions[m_triangleIndex[3 * t + 1]],
                        m_cameraPositions[m_triangleIndex[3 * t + 2]]};
    // Outcodes first: most triangles are wholly inside or wholly outside one plane.
    bool inside = true;
    for (int k = 0; k < 5; ++k) {
        int in = 0;
        for (const Vec3d& p : c) {
            in += planeDistance(k, p, m_near, m_sideX, m_sideY) >= 0 ? 1 : 0;
        }
        if (in == 0) {
            return;
        }
        inside = inside && in == 3;
    }
    std::vector<Vec3d>& polygon = m_scratchA;
    polygon.assign(c, c + 3);
    if (!inside) {
        // Sutherland–Hodgman (#18) against each plane in turn.
        std::vector<Vec3d>& next = m_scratchB;
        for (int k = 0; k < 5 && !polygon.empty(); ++k) {
            next.clear();
            for (std::size_t i = 0; i < polygon.size(); ++i) {
                const Vec3d& p = polygon[i];
                const Vec3d& q = polygon[(i + 1) % polygon.size()];
                const double dp = planeDistance(k, p, m_near, m_sideX, m_sideY);
                const double dq = planeDistance(k, q, m_near, m_sideX, m_sideY);
                if (dp >= 0) {
                    next.push_back(p);
                }
                if ((dp >= 0) != (dq >= 0)) {
                    // From the endpoints in a fixed order, so the neighbour sharing this edge
                    // computes the very same point.
                    const bool pFirst = lexicographicLess(p, q);
                    const Vec3d& a = pFirst ? p : q;
                    const Vec3d& b = pFirst ? q : p;
                    const double da = pFirst ? dp : dq, db = pFirst ? dq : dp;
                    next.push_back(a + (da / (da - db)) * (b - a));
                }
            }
            std::swap(polygon, next);
        }
        if (polygon.size() < 3) {
            return;
        }
    }
    const auto first = std::uint32_t(m_clipVertices.size());
    m_clipVertices.insert(m_clipVertices.end(), polygon.begin(), polygon.end());
    m_clipPolygons.push_back(t);
    m_clipPolygons.push_back(first);
    m_clipPolygons.push_back(std::uint32_t(polygon.size()));
}

void PolygonPipeline::run(const Camera& camera, FrameStats& stats) {
    m_film = FilmMapping(camera);
    m_width = camera.width();
    m_height = camera.height();
    m_sideX = -m_film.ox * (1.0 + 2.0 / m_width); // raster x in [−1, W + 1]
    m_sideY = m_film.oy * (1.0 + 2.0 / m_height); // raster y in [−1, H + 1]
    const auto triangleCount = std::uint32_t(m_triangles.size());
    stats.addCount("polygons in", triangleCount);
    {
        StageTimer timer(stats, "transform");
        m_cameraPositions.resize(m_worldPositions.size());
        for (std::size_t i = 0; i < m_worldPositions.size(); ++i) {
            m_cameraPositions[i] = camera.toCamera(Vec3d(m_worldPositions[i]));
        }
    }
    {
        StageTimer timer(stats, "clip");
        m_clipVertices.clear();
        m_clipPolygons.clear();
        for (std::uint32_t t = 0; t < triangleCount; ++t) {
            clip(t);
        }
    }
    {
        StageTimer timer(stats, "project");
        m_projected.clear();
        for (std::size_t p = 0; p < m_clipPolygons.size(); p += 3) {
            const std::uint32_t t = m_clipPolygons[p];
            // The plane n·P = d of the whole source triangle, in camera space; with
            // P = z·(x', y', 1) it gives 1/z = (n.x·x' + n.y·y' + n.z) / d, affine in (x, y).
            const Vec3d& c0 = m_cameraPositions[m_triangleIndex[3 * t]];
            const Vec3d& c1 = m_cameraPositions[m_triangleIndex[3 * t + 1]];
            const Vec3d& c2 = m_cameraPositions[m_triangleIndex[3 * t + 2]];
            const Vec3d n = glm::cross(c1 - c0, c2 - c0);
            const double d = glm::dot(n, c0);
            if (!(std::abs(d) > 0) || !std::isfinite(d)) {
                continue; // the plane passes through the eye: edge-on, no area on screen
            }
            InverseDepthPlane plane;
            plane.a = n.x * m_film.kx / d;
            plane.b = n.y * m_film.ky / d;
            plane.c = (n.x * m_film.ox + n.y * m_film.oy + n.z) / d;

            const Vec3d* v = &m_clipVertices[m_clipPolygons[p + 1]];
            const std::uint32_t count = m_clipPolygons[p + 2];
            const Vec3d r0 = camera.cameraToRaster(v[0]);
            Vec3d previous = camera.cameraToRaster(v[1]);
            for (std::uint32_t k = 2; k < count; ++k) {
                const Vec3d current = camera.cameraToRaster(v[k]);
                ProjectedTriangle out;
                out.raster[0] = r0;
                out.raster[1] = previous;
                out.raster[2] = current;
                out.invZ = plane;
                out.source = t;
                out.objectId = m_triangles[t].objectId;
                out.material = m_triangles[t].material;
                m_projected.push_back(out);
                previous = current;
            }
        }
    }
    stats.addCount("polygons after clip", m_projected.size());
}

std::uint64_t PolygonPipeline::frameBytes() const {
    return m_cameraPositions.capacity() * sizeof(Vec3d) +
           m_clipVertices.capacity() * sizeof(Vec3d) +
           m_clipPolygons.capacity() * sizeof(std::uint32_t) +
           m_projected.capacity() * sizeof(ProjectedTriangle) +
           (m_scratchA.capacity() + m_scratchB.capacity()) * sizeof(Vec3d);
}

} // namespace sightline
