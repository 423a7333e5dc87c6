// What an image-space hidden-surface method decides per pixel, before any shading: which
// projected triangle is visible there (an index into PolygonPipeline::triangles()) and at
// what depth (distance along the camera's forward axis). Every image method fills one; the
// ShadingPass turns it into the Framebuffer, so shading is written once for all methods.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace sightline {

class VisibilityBuffer {
public:
    static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

    // Reallocates only when the size changes.
    void resize(int width, int height) {
        m_width = width;
        m_height = height;
        m_triangle.resize(std::size_t(width) * std::size_t(height));
        m_depth.resize(m_triangle.size());
    }
    // Every pixel: no triangle, depth +inf (the notes' #32 step 2, with z growing away).
    void clear() {
        std::fill(m_triangle.begin(), m_triangle.end(), kNone);
        std::fill(m_depth.begin(), m_depth.end(), std::numeric_limits<float>::infinity());
    }

    int width() const { return m_width; }
    int height() const { return m_height; }
    std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(m_width) + x; }

    std::uint32_t triangle(int x, int y) const { return m_triangle[index(x, y)]; }
    float depth(int x, int y) const { return m_depth[index(x, y)]; }
    void set(std::size_t i, std::uint32_t triangle, float depth) {
        m_triangle[i] = triangle;
        m_depth[i] = depth;
    }

    std::vector<std::uint32_t>& trianglePlane() { return m_triangle; }
    std::vector<float>& depthPlane() { return m_depth; }
    const std::vector<std::uint32_t>& trianglePlane() const { return m_triangle; }
    const std::vector<float>& depthPlane() const { return m_depth; }
    std::uint64_t bytes() const {
        return m_triangle.capacity() * sizeof(std::uint32_t) + m_depth.capacity() * sizeof(float);
    }

private:
    int m_width = 0;
    int m_height = 0;
    std::vector<std::uint32_t> m_triangle;
    std::vector<float> m_depth;
};

} // namespace sightline
