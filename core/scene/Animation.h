// Animation: the "dynamic image" of the notes' #1. A scene may carry per-object motion
// operators (rotation about an axis through a point, translation with a velocity, orbit of the
// object's pivot about an axis) and a camera path (an orbit, or key frames of eye / look_at /
// up / fov_y with linear or Catmull-Rom interpolation). `sceneAtTime` evaluates them in closed
// form at time t, so frame k of an animation is the same scene whatever frames came before.
// The format is documented in docs/scene-format.md ("Animation").
#pragma once

#include "core/math/Camera.h"
#include "core/math/Math.h"
#include "core/math/Transform.h"

#include <optional>
#include <vector>

namespace sightline {

// The most frames an animation may have (a typo must not make `render --frames` or the
// loader's per-frame camera check run for hours).
constexpr int kMaxAnimationFrames = 100000;
// The largest |deg_per_s| and velocity component a scene may give.
constexpr double kMaxAnimationSpeed = 1e6;

// One motion operator of an object; the operators apply in their order, after the object's
// static `transform`.
struct MotionOp {
    enum class Kind {
        Rotate,    // spin by degPerSecond·t about `axis` through `point` (#21 rotateAbout)
        Translate, // move by velocity·t
        Orbit      // carry the object's pivot round `axis` through `point`, orientation kept
    };
    Kind kind = Kind::Translate;
    Vec3d axis{0, 1, 0};
    // Rotate: the point the axis passes through; with `aboutPivot` the object's own pivot is
    // used instead (spin in place). Orbit: the centre of the circle.
    Vec3d point{0};
    bool aboutPivot = false;
    double degPerSecond = 0;
    Vec3d velocity{0};

    // This operator at time `seconds`, for an object whose pivot (after the earlier operators)
    // is at `pivot`.
    Transform at(double seconds, const Vec3d& pivot) const;
};

// One camera key frame.
struct CameraKey {
    double time = 0; // seconds
    CameraDesc camera;
};

struct CameraPath {
    enum class Kind { None, Orbit, Keys };
    Kind kind = Kind::None;
    // Orbit: eye, look_at and up turn by degPerSecond·t about `axis` through `center`.
    Vec3d center{0};
    Vec3d axis{0, 1, 0};
    double degPerSecond = 0;
    // Keys, in strictly increasing time; before the first / after the last the path holds.
    std::vector<CameraKey> keys;
    bool catmullRom = false; // else linear

    // The camera at time `seconds`, starting from the scene's static camera `base`.
    CameraDesc at(const CameraDesc& base, double seconds) const;
};

struct AnimationDesc {
    int frames = 1;
    double fps = 30;
    CameraPath camera;

    double timeOfFrame(int frame) const { return double(frame) / fps; }
};

// The default camera orbit of `sightline bench` for scenes without an animation: the eye turns
// about the camera's up axis through look_at at kDefaultOrbitDegPerSecond.
constexpr double kDefaultOrbitDegPerSecond = 45.0;
CameraPath defaultOrbit(const CameraDesc& camera);

} // namespace sightline
