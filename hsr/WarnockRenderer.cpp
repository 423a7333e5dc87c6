// Warnock's window subdivision (#29–#30): see WarnockRenderer.h.
#include "hsr/WarnockRenderer.h"

#include <algorithm>
#include <chrono>

namespace sightline {

WarnockRenderer::WarnockRenderer(WarnockOptions options) : m_options(options) {}

void WarnockRenderer::setScene(const Scene& scene, const RenderSettings& settings) {
    m_pipeline.setScene(scene, m_options.tessellation);
    m_pipeline.setThreads(settings.threads); // the same triangles, in order, for any count
    m_shading.setScene(scene, settings, m_options.shading, m_options.tessellation);
}

void WarnockRenderer::prepare(int width, int height) {
    const std::vector<ProjectedTriangle>& triangles = m_pipeline.triangles();
    m_polygons.clear();
    for (std::uint32_t t = 0; t < triangles.size(); ++t) {
        Polygon p;
        // Transparent polygons are the ShadingPass's (#42: the opaque ones first).
        if (m_shading.transparent(triangles[t].material) ||
            !setupCoverage(triangles[t], width, height, p.cover)) {
            continue; // no area or no pixel centre in the image: nothing to classify
        }
        p.grid = gridTriangle(triangles[t]);
        p.invZ = triangles[t].invZ;
        p.triangle = t;
        m_polygons.push_back(p);
    }
    // The first window: the whole image with every polygon, in scene order.
    m_lists.resize(m_polygons.size());
    for (std::uint32_t k = 0; k < m_lists.size(); ++k) {
        m_lists[k] = k;
    }
    m_stack.clear();
    m_stack.push_back({0, 0, width, height, 0, 0, std::uint32_t(m_lists.size())});
}

void WarnockRenderer::drawCovered(const Polygon& p, const Window& w) {
    // #29 cases 2–3: the polygon's scan conversion limited to the window (the notes clip it to
    // the window first; the coverage rule per pixel centre gives the same pixels exactly).
    const int x0 = std::max(w.x0, p.cover.x0), x1 = std::min(w.x1, p.cover.x1);
    const int y0 = std::max(w.y0, p.cover.y0), y1 = std::min(w.y1, p.cover.y1);
    for (int j = y0; j < y1; ++j) {
        for (int i = x0; i < x1; ++i) {
            if (!p.cover.covers(i, j)) {
                continue;
            }
            const double invZ = p.invZ.at(i + 0.5, j + 0.5);
            if (invZ > 0) { // else only inside through the vertex snapping, at the eye
                m_visible.set(m_visible.index(i, j), p.triangle, float(1.0 / invZ));
            }
        }
    }
}

void WarnockRenderer::fill(const Polygon& p, const Window& w) {
    // #29 cases 4–5: every centre of the window is strictly inside the surrounding polygon.
    for (int j = w.y0; j < w.y1; ++j) {
        for (int i = w.x0; i < w.x1; ++i) {
            const double invZ = p.invZ.at(i + 0.5, j + 0.5);
            if (invZ > 0) {
                m_visible.set(m_visible.index(i, j), p.triangle, float(1.0 / invZ));
            }
        }
    }
}

void WarnockRenderer::resolvePixel(const Window& w) {
    // A one-pixel window: the nearest polygon covering the centre (largest 1/z; the first in
    // scene order on a tie, the lists keeping scene order).
    const int i = w.x0, j = w.y0;
    const double x = i + 0.5, y = j + 0.5;
    std::uint32_t best = VisibilityBuffer::kNone;
    double bestInvZ = 0;
    for (std::uint32_t k = w.first; k < w.last; ++k) {
        const Polygon& p = m_polygons[m_lists[k]];
        if (!p.cover.covers(i, j)) {
            continue;
        }
        const double invZ = p.invZ.at(x, y);
        if (invZ > bestInvZ) {
            bestInvZ = invZ;
            best = p.triangle;
        }
    }
    if (best != VisibilityBuffer::kNone) {
        m_visible.set(m_visible.index(i, j), best, float(1.0 / bestInvZ));
    }
}

std::uint32_t WarnockRenderer::frontSurrounder(const Window& w, std::uint32_t first,
                                               std::uint32_t last,
                                               std::uint32_t surrounders) const {
    if (surrounders == 0) {
        return last;
    }
    const double cx[4] = {w.x0 + 0.5, w.x1 - 0.5, w.x1 - 0.5, w.x0 + 0.5};
    const double cy[4] = {w.y0 + 0.5, w.y0 + 0.5, w.y1 - 0.5, w.y1 - 0.5};
    // The only candidate: the surrounding polygon nearest at the first corner (any other
    // cannot be in front of it there).
    std::uint32_t candidate = last;
    double nearest = 0;
    for (std::uint32_t k = first; k < last; ++k) {
        if (m_classes[k] != WindowClass::Surrounding) {
            continue;
        }
        const double v = m_polygons[m_lists[k]].invZ.at(cx[0], cy[0]);
        if (candidate == last || v > nearest) {
            candidate = k;
            nearest = v;
        }
    }
    const InverseDepthPlane& s = m_polygons[m_lists[candidate]].invZ;
    double front[4];
    for (int c = 0; c < 4; ++c) {
        front[c] = s.at(cx[c], cy[c]);
        if (!(front[c] > 0)) {
            return last;
        }
    }
    // In front of every other polygon's plane at all four corners (larger 1/z: nearer).
    for (std::uint32_t k = first; k < last; ++k) {
        if (k == candidate) {
            continue;
        }
        const InverseDepthPlane& o = m_polygons[m_lists[k]].invZ;
        for (int c = 0; c < 4; ++c) {
            if (!(front[c] > o.at(cx[c], cy[c]))) {
                return last;
            }
        }
    }
    return candidate;
}

void WarnockRenderer::examine(const Window& w, Counters& counters) {
    ++counters.windows;
    counters.depth = std::max(counters.depth, w.level);
    // Step 1: classify, keeping the polygons not disjoint from the window (in scene order).
    const GridRect rect = windowCentres(w.x0, w.y0, w.x1, w.y1);
    if (m_classes.size() < m_lists.size()) {
        m_classes.resize(m_lists.size());
    }
    std::uint32_t kept = w.first, surrounders = 0;
    for (std::uint32_t k = w.first; k < w.last; ++k) {
        const WindowClass c = classifyAgainstWindow(m_polygons[m_lists[k]].grid, rect);
        ++counters.classified[int(c)];
        if (c == WindowClass::Disjoint) {
            continue;
        }
        surrounders += c == WindowClass::Surrounding ? 1 : 0;
        m_lists[kept] = m_lists[k];
        m_classes[kept] = c;
        ++kept;
    }
    const Window here{w.x0, w.y0, w.x1, w.y1, w.level, w.first, kept};
    // Step 2: the background (the buffer was cleared to it).
    if (kept == w.first) {
        ++counters.background;
        return;
    }
    // Step 3: one polygon alone.
    if (kept - w.first == 1) {
        ++counters.single;
        const Polygon& p = m_polygons[m_lists[w.first]];
        if (m_classes[w.first] == WindowClass::Surrounding) {
            fill(p, here);
        } else {
            drawCovered(p, here);
        }
        return;
    }
    // Step 5's end: a pixel is decided at its centre.
    if (w.x1 - w.x0 == 1 && w.y1 - w.y0 == 1) {
        ++counters.pixel;
        resolvePixel(here);
        return;
    }
    // Step 4: a surrounding polygon in front of all the others.
    const std::uint32_t s = frontSurrounder(here, w.first, kept, surrounders);
    if (s != kept) {
        ++counters.surrounder;
        fill(m_polygons[m_lists[s]], here);
        return;
    }
    // Step 5: four sub-windows (two where the window is one pixel wide or high). Their lists
    // are appended in reverse order of examination, so the next one examined owns the end of
    // m_lists and everything after a window's list belongs to windows already done.
    const int xm = w.x1 - w.x0 > 1 ? w.x0 + (w.x1 - w.x0) / 2 : w.x1;
    const int ym = w.y1 - w.y0 > 1 ? w.y0 + (w.y1 - w.y0) / 2 : w.y1;
    const int xs[3] = {w.x0, xm, w.x1}, ys[3] = {w.y0, ym, w.y1};
    m_lists.resize(kept);
    for (int q = 3; q >= 0; --q) {
        const int qx = q % 2, qy = q / 2;
        const Window child{xs[qx], ys[qy], xs[qx + 1], ys[qy + 1], w.level + 1, 0, 0};
        if (child.x0 == child.x1 || child.y0 == child.y1) {
            continue;
        }
        const GridRect childRect = windowCentres(child.x0, child.y0, child.x1, child.y1);
        const std::uint32_t first = std::uint32_t(m_lists.size());
        for (std::uint32_t k = w.first; k < kept; ++k) {
            if (!boxOutsideWindow(m_polygons[m_lists[k]].grid, childRect)) {
                m_lists.push_back(m_lists[k]);
            }
        }
        m_stack.push_back({child.x0, child.y0, child.x1, child.y1, child.level, first,
                           std::uint32_t(m_lists.size())});
    }
}

void WarnockRenderer::subdivide(Counters& counters) {
    while (!m_stack.empty()) {
        const Window w = m_stack.back();
        m_stack.pop_back();
        m_lists.resize(w.last); // drop the lists of windows finished since w was pushed
        examine(w, counters);
    }
}

void WarnockRenderer::renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    m_pipeline.run(camera, stats);
    {
        StageTimer timer(stats, "visibility");
        m_visible.resize(camera.width(), camera.height());
        m_visible.clear();
        prepare(camera.width(), camera.height());
        Counters counters;
        subdivide(counters);
        stats.addCount("windows", counters.windows);
        stats.addCount("window depth", std::uint64_t(counters.depth));
        stats.addCount("windows background", counters.background);
        stats.addCount("windows one polygon", counters.single);
        stats.addCount("windows surrounder", counters.surrounder);
        stats.addCount("windows pixel", counters.pixel);
        stats.addCount("classified disjoint", counters.classified[int(WindowClass::Disjoint)]);
        stats.addCount("classified contained", counters.classified[int(WindowClass::Contained)]);
        stats.addCount("classified intersecting",
                       counters.classified[int(WindowClass::Intersecting)]);
        stats.addCount("classified surrounding",
                       counters.classified[int(WindowClass::Surrounding)]);
    }
    m_shading.shade(camera, m_pipeline, m_visible, target, stats);
    const std::uint64_t own =
        m_polygons.capacity() * sizeof(Polygon) + m_lists.capacity() * sizeof(std::uint32_t) +
        m_classes.capacity() * sizeof(WindowClass) + m_stack.capacity() * sizeof(Window);
    stats.peakBytes =
        std::max<std::uint64_t>(stats.peakBytes, m_pipeline.frameBytes() + m_visible.bytes() + own);
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sightline
