#include "core/image/Framebuffer.h"

#include <algorithm>

namespace sightline {

void Framebuffer::resize(int width, int height) {
    if (width == m_width && height == m_height) {
        return;
    }
    m_width = width;
    m_height = height;
    const std::size_t n = pixelCount();
    m_rgba.assign(n, Vec4f(0));
    m_depth.assign(n, kInfinity);
    m_normal.assign(n, Vec3f(0));
    m_objectId.assign(n, 0);
}

void Framebuffer::clear(const Vec3f& background) {
    std::fill(m_rgba.begin(), m_rgba.end(), Vec4f(background, 0.0f));
    std::fill(m_depth.begin(), m_depth.end(), kInfinity);
    std::fill(m_normal.begin(), m_normal.end(), Vec3f(0));
    std::fill(m_objectId.begin(), m_objectId.end(), 0u);
}

} // namespace sightline
