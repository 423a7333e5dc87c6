// Drives a renderer through the frames of an animation: per frame, the scene at that time
// (core/scene/Animation.h) and, when objects move, the renderer's per-scene rebuild (BVH,
// tessellation) — which therefore counts in the frame's time, as the dynamic image of #1 must
// pay it. When only the camera moves, the scene is set once and only the camera changes.
#pragma once

#include "core/render/Renderer.h"
#include "core/scene/Animation.h"
#include "core/scene/Scene.h"

#include <memory>

namespace sightline {

enum class AnimationMode {
    Static,       // the scene's own camera, every frame the same image
    Scene,        // the scene's "animation" (looping after its last frame)
    DefaultOrbit, // no animation in the scene: the camera orbits (defaultOrbit)
};

const char* animationModeName(AnimationMode mode); // "static", "scene", "default-orbit"

// Scene when the scene has an animation, DefaultOrbit when it has none; Static if `still`.
AnimationMode chooseAnimationMode(const Scene& scene, bool still);

class AnimationPlayer {
public:
    AnimationPlayer(std::shared_ptr<const Scene> base, AnimationMode mode);

    AnimationMode mode() const { return m_mode; }
    double fps() const;
    // Whether frames rebuild the renderer's scene (objects move).
    bool rebuildsPerFrame() const { return m_objectsMove; }
    double timeOfFrame(int frame) const;

    // The first call sets the scene on `renderer`; later ones only when objects move. Returns
    // the camera of `frame`. The scene given to the renderer stays alive until the next call.
    CameraDesc prepare(int frame, Renderer& renderer, const RenderSettings& settings);
    const Scene& current() const { return m_current ? *m_current : *m_base; }

private:
    std::shared_ptr<const Scene> m_base;
    AnimationMode m_mode;
    CameraPath m_path;
    bool m_objectsMove = false;
    bool m_sceneSet = false;
    std::unique_ptr<Scene> m_current;
};

} // namespace sightline
