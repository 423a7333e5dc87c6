// The pinhole camera of docs/scene-format.md. Every method, ray traced or rasterised, sees the
// scene through this one class, so their images line up pixel for pixel.
#pragma once

#include "core/math/Math.h"
#include "core/math/Ray.h"

namespace sightline {

// What a scene file says about the camera.
struct CameraDesc {
    Vec3d eye{0, 0, 0};
    Vec3d lookAt{0, 0, 1};
    Vec3d up{0, 1, 0};
    double fovY = 45; // degrees, vertical
};

class Camera {
public:
    Camera() = default;
    // The description must be valid (the scene loader checks it): eye ≠ look_at, up not
    // parallel to the view direction, 0 < fov_y < 180.
    Camera(const CameraDesc& desc, int width, int height);

    int width() const { return m_width; }
    int height() const { return m_height; }
    const Vec3d& eye() const { return m_eye; }
    const Vec3d& forward() const { return m_forward; } // f
    const Vec3d& right() const { return m_right; }     // r = normalize(f × up)
    const Vec3d& up() const { return m_up; }           // u = r × f

    // The primary ray of pixel (i, j) through the pixel centre:
    // d = normalize(f + (2(i+0.5)/W − 1)·tan(fov/2)·(W/H)·r + (1 − 2(j+0.5)/H)·tan(fov/2)·u).
    Ray generateRay(int i, int j) const {
        const float sx = (2.0f * (float(i) + 0.5f)) * m_invWidth - 1.0f;
        const float sy = 1.0f - (2.0f * (float(j) + 0.5f)) * m_invHeight;
        return {m_eyeF, glm::normalize(m_forwardF + sx * m_rightScaledF + sy * m_upScaledF)};
    }
    // The same ray in double precision for any film position (x, y) in pixels, where pixel
    // (i, j) has its centre at (i + 0.5, j + 0.5): for validation and references.
    RayD generateRayD(double x, double y) const;

    // Camera space: (along r, along u, along f). z is the depth the Z channel stores.
    Vec3d toCamera(const Vec3d& world) const;
    double depth(const Vec3d& world) const { return glm::dot(world - m_eye, m_forward); }
    // Perspective projection of a camera-space point onto the film, in continuous pixel
    // coordinates (x right, y down, pixel (i, j) covering [i, i+1) × [j, j+1)); z passes through.
    Vec3d cameraToRaster(const Vec3d& cam) const;
    Vec3d toRaster(const Vec3d& world) const { return cameraToRaster(toCamera(world)); }

private:
    int m_width = 1;
    int m_height = 1;
    Vec3d m_eye{0};
    Vec3d m_forward{0, 0, 1};
    Vec3d m_right{1, 0, 0};
    Vec3d m_up{0, 1, 0};
    double m_tanHalfFov = 1;
    double m_aspect = 1;
    // Per-frame float copies for the hot loop.
    Vec3f m_eyeF{0};
    Vec3f m_forwardF{0, 0, 1};
    Vec3f m_rightScaledF{1, 0, 0};
    Vec3f m_upScaledF{0, 1, 0};
    float m_invWidth = 1;
    float m_invHeight = 1;
};

} // namespace sightline
