// The transparency buffers of #42's Z-buffer variant, for every image-space method: the
// method's visibility buffer holds the nearest OPAQUE surface of each pixel (the methods leave
// transparent polygons out: ShadingPass::transparent), and this collects, per frame, every
// piece of a transparent polygon in front of it — the notes' list of transparent polygons,
// scan converted with the same coverage rule and exact depth. The ShadingPass then composites
// each pixel's pieces over the opaque surface from back to front.
//
// Storage: one array of fragments grouped by pixel (a counting pass, a prefix sum, a filling
// pass), each pixel's fragments sorted nearest first by (depth, triangle index) so the order is
// the same for any thread count. Both arrays are kept between frames: after the first frame
// nothing is allocated unless a frame has more transparent fragments than any before it.
// Counter: "transparent fragments".
#pragma once

#include "core/render/Renderer.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/VisibilityBuffer.h"

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace sightline {

struct TransparentFragment {
    float depth;            // along the camera's forward axis
    std::uint32_t triangle; // index into PolygonPipeline::triangles()
};

class TransparencyBuffer {
public:
    // The pieces of the projected triangles with transparent[source triangle] set that lie in
    // front of `opaque` (strictly nearer than its depth), at every covered pixel centre; with a
    // `section` plane (unit normal, world space: a·x + b·y + c·z + d), only those on or behind
    // it, as zbuffer's --section keeps the opaque ones.
    void collect(const PolygonPipeline& pipeline, const std::vector<std::uint8_t>& transparent,
                 const VisibilityBuffer& opaque,
                 const std::optional<std::array<double, 4>>& section, FrameStats& stats);

    // The fragments of pixel (x, y), nearest first.
    std::span<const TransparentFragment> at(int x, int y) const {
        const std::size_t i = std::size_t(y) * std::size_t(m_width) + std::size_t(x);
        return {m_fragments.data() + m_offset[i], m_offset[i + 1] - m_offset[i]};
    }
    bool empty() const { return m_fragments.empty(); }
    std::uint64_t bytes() const {
        return m_offset.capacity() * sizeof(std::uint32_t) +
               m_fragments.capacity() * sizeof(TransparentFragment);
    }

private:
    template <typename Visit>
    void scan(const PolygonPipeline& pipeline, const std::vector<std::uint8_t>& transparent,
              const VisibilityBuffer& opaque, const std::optional<std::array<double, 4>>& section,
              Visit&& visit) const;

    int m_width = 0;
    std::vector<std::uint32_t> m_offset; // per pixel, plus one: first fragment
    std::vector<std::uint32_t> m_fill;   // per pixel: the next free slot while filling
    std::vector<TransparentFragment> m_fragments;
};

} // namespace sightline
