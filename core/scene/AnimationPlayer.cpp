#include "core/scene/AnimationPlayer.h"
#include "core/scene/SceneAnimation.h"

namespace sightline {

namespace {
constexpr double kDefaultFps = 30;
}

const char* animationModeName(AnimationMode mode) {
    switch (mode) {
    case AnimationMode::Static:
        return "static";
    case AnimationMode::Scene:
        return "scene";
    case AnimationMode::DefaultOrbit:
        return "default-orbit";
    }
    return "?";
}

AnimationMode chooseAnimationMode(const Scene& scene, bool still) {
    if (still) {
        return AnimationMode::Static;
    }
    return scene.animation ? AnimationMode::Scene : AnimationMode::DefaultOrbit;
}

AnimationPlayer::AnimationPlayer(std::shared_ptr<const Scene> base, AnimationMode mode)
    : m_base(std::move(base)), m_mode(mode) {
    if (m_mode == AnimationMode::Scene && !m_base->animation) {
        m_mode = AnimationMode::DefaultOrbit;
    }
    if (m_mode == AnimationMode::Scene) {
        m_path = m_base->animation->camera;
        m_objectsMove = hasObjectMotion(*m_base);
    } else if (m_mode == AnimationMode::DefaultOrbit) {
        m_path = defaultOrbit(m_base->camera);
    }
}

double AnimationPlayer::fps() const {
    return m_mode == AnimationMode::Scene ? m_base->animation->fps : kDefaultFps;
}

double AnimationPlayer::timeOfFrame(int frame) const {
    switch (m_mode) {
    case AnimationMode::Static:
        return 0;
    case AnimationMode::Scene:
        return m_base->animation->timeOfFrame(frame % m_base->animation->frames);
    case AnimationMode::DefaultOrbit:
        return double(frame) / kDefaultFps;
    }
    return 0;
}

CameraDesc AnimationPlayer::prepare(int frame, Renderer& renderer, const RenderSettings& settings) {
    const double t = timeOfFrame(frame);
    if (m_objectsMove) {
        auto next = std::make_unique<Scene>(sceneAtTime(*m_base, t));
        renderer.setScene(*next, settings);
        m_current = std::move(next);
        return m_current->camera;
    }
    if (!m_sceneSet) {
        renderer.setScene(*m_base, settings);
        m_sceneSet = true;
    }
    return m_path.at(m_base->camera, t);
}

} // namespace sightline
