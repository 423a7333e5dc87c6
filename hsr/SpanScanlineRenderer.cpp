// The interval scanline method of #34: see SpanScanlineRenderer.h.
#include "hsr/SpanScanlineRenderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace sightline {

namespace {

constexpr std::uint32_t kGone = ScanlineActiveLists::kGone;

// Sorts pair indices by key. The first `inherited` entries come sorted from the row above and
// are only slightly out of order on this one: insertion sort, linear for that. The pairs that
// joined on this row are appended in triangle order, anywhere in x: sorted apart and merged in
// (through `scratch`, kept between rows, so nothing is allocated per row).
void sortByKey(std::vector<std::uint32_t>& list, std::size_t inherited, const std::vector<int>& key,
               std::vector<std::uint32_t>& scratch) {
    for (std::size_t i = 1; i < inherited; ++i) {
        const std::uint32_t v = list[i];
        const int k = key[v];
        std::size_t j = i;
        for (; j > 0 && key[list[j - 1]] > k; --j) {
            list[j] = list[j - 1];
        }
        list[j] = v;
    }
    if (inherited == list.size()) {
        return;
    }
    const auto less = [&key](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; };
    const auto middle = list.begin() + std::ptrdiff_t(inherited);
    std::sort(middle, list.end(), less);
    scratch.resize(list.size());
    std::merge(list.begin(), middle, middle, list.end(), scratch.begin(), less);
    list.swap(scratch);
}

// The list after ScanlineActiveLists::advance: indices renumbered, finished pairs dropped.
void applyRemap(std::vector<std::uint32_t>& list, const std::vector<std::uint32_t>& remap) {
    std::size_t kept = 0;
    for (const std::uint32_t v : list) {
        if (remap[v] != kGone) {
            list[kept++] = remap[v];
        }
    }
    list.resize(kept);
}

} // namespace

SpanScanlineRenderer::SpanScanlineRenderer(ZBufferOptions options) : m_options(options) {
    m_options.section = ScanlineSection::normalised(m_options.section);
}

void SpanScanlineRenderer::setScene(const Scene& scene, const RenderSettings& settings) {
    m_pipeline.setScene(scene, m_options.tessellation);
    m_pipeline.setThreads(settings.threads); // the same triangles, in order, for any count
    m_shading.setScene(scene, settings, m_options.shading, m_options.tessellation);
    m_shading.setSection(m_options.section);
}

void SpanScanlineRenderer::prepareRow(int row, std::size_t inherited,
                                      const ScanlineSection& section) {
    const std::size_t n = m_active.size();
    m_start.resize(n);
    m_end.resize(n);
    m_insideSlot.assign(n, kGone);
    const double y = row + 0.5;
    const double width = m_visible.width();
    for (std::size_t k = 0; k < n; ++k) {
        const ActiveEdgePair& p = m_active.pair(k);
        int start = p.xStart, end = p.xEnd;
        if (section.active && start < end) {
            // Kept where s0·w + gx·x + gy·y + g0 ≤ 0 (the section test times w > 0), with
            // w = a·x + c on this row: α·x + β ≤ 0 over the pixel centres x = i + 0.5.
            const double c = p.w - p.dwdx * (p.xStart + 0.5);
            const double alpha = section.s0 * p.dwdx + section.gx;
            const double beta = section.s0 * c + section.gy * y + section.g0;
            if (alpha == 0) {
                end = beta <= 0 ? end : start;
            } else {
                const double bound = std::clamp(-beta / alpha, -2.0, width + 2.0);
                if (alpha > 0) { // centres x ≤ bound
                    end = std::min(end, int(std::floor(bound + 0.5)));
                } else { // centres x ≥ bound
                    start = std::max(start, int(std::ceil(bound - 0.5)));
                }
                end = std::max(end, start);
            }
        }
        m_start[k] = start;
        m_end[k] = end;
    }
    sortByKey(m_byStart, inherited, m_start, m_scratch);
    sortByKey(m_byEnd, inherited, m_end, m_scratch);
}

void SpanScanlineRenderer::fill(int row, int left, int right, const ActiveEdgePair& pair) {
    std::vector<std::uint32_t>& triangle = m_visible.trianglePlane();
    std::vector<float>& depth = m_visible.depthPlane();
    const std::size_t base = m_visible.index(0, row);
    double w = pair.wAt(left + 0.5);
    for (int i = left; i < right; ++i, w += pair.dwdx) {
        if (w > 0) { // else a centre inside only through the vertex snapping, at the eye
            triangle[base + std::size_t(i)] = pair.triangle;
            depth[base + std::size_t(i)] = float(1.0 / w);
        }
    }
}

void SpanScanlineRenderer::resolveInterval(int row, int left, int right, RowCounts& counts) {
    ++counts.intervals;
    if (m_inside.size() == 1) { // case 2: one polygon
        fill(row, left, right, m_active.pair(m_inside[0]));
        ++counts.spans;
        return;
    }
    while (left < right) {
        // Case 3: the front polygon at the left end (largest w = nearest; equal w: the lower
        // triangle index, as the zbuffer's drawing order).
        const double xl = left + 0.5;
        const ActiveEdgePair* front = nullptr;
        double wFront = 0;
        for (const std::uint32_t k : m_inside) {
            const ActiveEdgePair& p = m_active.pair(k);
            const double w = p.wAt(xl);
            if (!front || w > wFront || (w == wFront && p.triangle < front->triangle)) {
                front = &p;
                wFront = w;
            }
        }
        // Case 4: a polygon nearer than the front one at the right end crosses it inside; the
        // first such crossing ends the front polygon's run.
        const double xr = right - 0.5;
        const double wFrontRight = front->wAt(xr);
        double crossing = xr + 1;
        for (const std::uint32_t k : m_inside) {
            const ActiveEdgePair& p = m_active.pair(k);
            if (&p == front || !(p.wAt(xr) > wFrontRight)) {
                continue;
            }
            const double slope = front->dwdx - p.dwdx; // < 0: p gains on the front polygon
            const double t = (p.wAt(xl) - wFront) / slope;
            crossing = std::min(crossing, std::isfinite(t) ? xl + t : xl);
        }
        if (crossing > xr || right - left == 1) {
            fill(row, left, right, *front);
            ++counts.spans;
            return;
        }
        // The pixels whose centre lies at or before the crossing stay with the front polygon
        // (at least one, so the loop ends; at most right − left − 1: the crossing is before xr).
        const int split = std::clamp(int(std::floor(crossing + 0.5)), left + 1, right - 1);
        fill(row, left, split, *front);
        ++counts.spans;
        ++counts.splits;
        left = split;
    }
}

void SpanScanlineRenderer::sweepRow(int row, RowCounts& counts) {
    const std::size_t n = m_byStart.size();
    std::size_t s = 0, e = 0;
    m_inside.clear();
    while (s < n || e < n) {
        // The next crossing: a span's start or end, whichever comes first.
        int x = e < n ? m_end[m_byEnd[e]] : 0;
        if (s < n && (e == n || m_start[m_byStart[s]] < x)) {
            x = m_start[m_byStart[s]];
        }
        for (; e < n && m_end[m_byEnd[e]] == x; ++e) {
            const std::uint32_t k = m_byEnd[e];
            const std::uint32_t slot = m_insideSlot[k];
            if (slot != kGone) { // leaves the interval set: the last one moves into its slot
                m_inside[slot] = m_inside.back();
                m_insideSlot[m_inside[slot]] = slot;
                m_inside.pop_back();
                m_insideSlot[k] = kGone;
            }
        }
        for (; s < n && m_start[m_byStart[s]] == x; ++s) {
            const std::uint32_t k = m_byStart[s];
            if (m_start[k] < m_end[k]) {
                m_insideSlot[k] = std::uint32_t(m_inside.size());
                m_inside.push_back(k);
            }
        }
        if (m_inside.empty()) {
            continue; // case 1: the background
        }
        // Some span in the set still ends, so the interval has a right end.
        int next = m_end[m_byEnd[e]];
        if (s < n) {
            next = std::min(next, m_start[m_byStart[s]]);
        }
        resolveInterval(row, x, next, counts);
    }
}

void SpanScanlineRenderer::scan(const Camera& camera, FrameStats& stats) {
    const int width = camera.width(), height = camera.height();
    const std::vector<ProjectedTriangle>& triangles = m_pipeline.triangles();
    {
        StageTimer timer(stats, "y-groups");
        m_tables.build(triangles, width, height, &m_shading);
    }
    StageTimer timer(stats, "visibility");
    m_visible.resize(width, height);
    m_visible.clear();
    const ScanlineSection section = ScanlineSection::along(m_options.section, m_pipeline.film());
    m_active.begin(m_tables, width);
    m_byStart.clear();
    m_byEnd.clear();
    RowCounts counts;
    for (int row = 0; row < height; ++row) {
        const std::size_t before = m_active.size();
        m_active.activate(row);
        for (std::size_t k = before; k < m_active.size(); ++k) {
            m_byStart.push_back(std::uint32_t(k));
            m_byEnd.push_back(std::uint32_t(k));
        }
        if (m_active.empty()) {
            continue;
        }
        prepareRow(row, before, section);
        sweepRow(row, counts);
        m_active.advance(row, &m_remap);
        applyRemap(m_byStart, m_remap);
        applyRemap(m_byEnd, m_remap);
    }
    stats.addCount("polygons drawn", m_tables.polygons().size());
    stats.addCount("active polygons max", m_active.maxActive());
    stats.addCount("active edges max", 2 * m_active.maxActive());
    stats.addCount("intervals", counts.intervals);
    stats.addCount("spans", counts.spans);
    stats.addCount("splits at depth crossings", counts.splits);
}

void SpanScanlineRenderer::renderFrame(const Camera& camera, Framebuffer& target,
                                       FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    m_pipeline.run(camera, stats);
    scan(camera, stats);
    m_shading.shade(camera, m_pipeline, m_visible, target, stats);
    const std::uint64_t rowLists =
        (m_start.capacity() + m_end.capacity()) * sizeof(int) +
        (m_insideSlot.capacity() + m_byStart.capacity() + m_byEnd.capacity() + m_inside.capacity() +
         m_remap.capacity() + m_scratch.capacity()) *
            sizeof(std::uint32_t);
    stats.peakBytes = std::max<std::uint64_t>(stats.peakBytes,
                                              m_pipeline.frameBytes() + m_tables.bytes() +
                                                  m_active.bytes() + rowLists + m_visible.bytes());
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sightline
