// #21: 3D transforms as homogeneous 4×4 matrices in the notes' layout: a point is the row vector
// [x y z 1] and is multiplied from the left, p' = p·M, so translations sit in the bottom row and
// the perspective term −1/c in the last column. `a.then(b)` is p·A·B: a first, then b.
//
// core/math/Transform.h holds the renderer's column-vector transforms; this class keeps the
// notes' conventions so the hidden-line and view pipeline code can be read next to #21.
#pragma once

#include "core/math/Camera.h"
#include "core/math/Math.h"

#include <array>

namespace sightline {

class Transform3d {
public:
    // The identity.
    Transform3d();
    explicit Transform3d(const std::array<std::array<double, 4>, 4>& rows) : m_m(rows) {}

    // #21 (1): x1 = x + dx, … (the bottom row).
    static Transform3d translate(const Vec3d& delta);
    // #21 (2): scaling by k about the centre (x_M, y_M, z_M): x1 = kx·x + (1 − kx)·x_M, …
    static Transform3d scaleAbout(const Vec3d& centre, const Vec3d& factors);
    // #21 (3): the notes' three axis rotations by `radians` about an axis through `centre`,
    // right-handed (about z, x turns towards y).
    static Transform3d rotateXAbout(const Vec3d& centre, double radians);
    static Transform3d rotateYAbout(const Vec3d& centre, double radians);
    static Transform3d rotateZAbout(const Vec3d& centre, double radians);
    // Rotation about any axis through `centre` (the notes compose it from axis rotations; this
    // is the same matrix written out by Rodrigues' formula). `axis` must be non-zero.
    static Transform3d rotateAbout(const Vec3d& centre, const Vec3d& axis, double radians);
    // #21 (4): the perspective matrix, centre of projection on the z axis at z = c, picture
    // plane z = 0: the entry −1/c gives w = 1 − z/c, hence x' = x / (1 − z/c) = x·c / (c − z).
    // c must be non-zero.
    static Transform3d perspective(double c);

    // The view transform of a Camera: world → camera space (along r, along u, along f), the
    // space Camera::toCamera gives (translate the eye to the origin, then turn r, u, f onto
    // the axes).
    static Transform3d view(const Camera& camera);
    // Camera space → homogeneous raster coordinates: after the division by w (= depth) x, y are
    // Camera::cameraToRaster's pixel coordinates and z is 1/depth, the quantity that is linear
    // across the screen (what a depth buffer interpolates); toRaster turns it back into depth.
    static Transform3d rasterProjection(const Camera& camera);

    // p·A·B: this transform first, then `next`.
    Transform3d then(const Transform3d& next) const;

    // The homogeneous product [x y z 1]·M.
    Vec4d applyHomogeneous(const Vec3d& p) const;
    // The product divided by w; w must be non-zero (the caller clips first).
    Vec3d apply(const Vec3d& p) const;
    // For a view·rasterProjection product: pixel x, y and the depth (as Camera::toRaster).
    Vec3d toRaster(const Vec3d& p) const;

    double at(int row, int col) const { return m_m[std::size_t(row)][std::size_t(col)]; }

private:
    std::array<std::array<double, 4>, 4> m_m;
};

} // namespace sightline
