// The #33 priority list: see PriorityListRenderer.h.
#include "hsr/PriorityListRenderer.h"

#include "hsr/Coverage.h"
#include "hsr/ParallelFor.h"

#include <algorithm>
#include <chrono>

namespace sightline {

void PriorityListRenderer::setScene(const Scene& scene, const RenderSettings& settings) {
    m_pipeline.setScene(scene, m_options.tessellation);
    m_pipeline.setThreads(settings.threads); // the same triangles, in order, for any count
    const int threads = settings.threads > 0 ? settings.threads : tbb::info::default_concurrency();
    m_arena = threads > 1 ? std::make_unique<tbb::task_arena>(threads) : nullptr;
    m_shading.setScene(scene, settings, m_options.shading, m_options.tessellation);
    const std::size_t n = m_pipeline.sceneTriangles().size();
    m_pool.reserve(n);
    m_sortedPool.reserve(n);
    m_boxes.reserve(n);
    m_list.reserve(n);
    m_painted.reserve(n);
}

bool PriorityListRenderer::before(std::uint32_t a, std::uint32_t b) const {
    const double wa = m_boxes[a].wMin, wb = m_boxes[b].wMin;
    return wa < wb || (wa == wb && a < b); // a total order: the same list on every run
}

void PriorityListRenderer::buildList(int width, int height, FrameStats& stats) {
    StageTimer timer(stats, "sort");
    m_pool.clear();
    m_boxes.clear();
    m_list.clear();
    m_painted.clear();
    const std::vector<ProjectedTriangle>& triangles = m_pipeline.triangles();
    TriangleCoverage cover;
    for (std::size_t p = 0; p < triangles.size(); ++p) {
        const ProjectedTriangle& t = triangles[p];
        // Transparent polygons are the ShadingPass's (#42: the opaque ones first); a triangle
        // that covers no pixel centre of the image cannot hide anything.
        if (m_shading.transparent(t.material) || !setupCoverage(t, width, height, cover)) {
            continue;
        }
        const double x[3] = {t.raster[0].x, t.raster[1].x, t.raster[2].x};
        const double y[3] = {t.raster[0].y, t.raster[1].y, t.raster[2].y};
        m_list.push_back(addPolygon(makeListPolygon(x, y, t.invZ, std::uint32_t(p))));
    }
    // #33 step 1: increasing Z_min, the farthest polygon first.
    std::sort(m_list.begin(), m_list.end(),
              [this](std::uint32_t a, std::uint32_t b) { return before(a, b); });
    // The pool itself put in that order, so the scans read the boxes front to back (the
    // list's indices ascend but where polygons moved or were cut). Ties keep their order.
    m_sortedPool.clear();
    for (const std::uint32_t index : m_list) {
        m_sortedPool.push_back(m_pool[index]);
    }
    m_pool.swap(m_sortedPool);
    for (std::size_t i = 0; i < m_list.size(); ++i) {
        m_list[i] = std::uint32_t(i);
        m_boxes[i] = m_pool[i].box;
    }
}

std::uint32_t PriorityListRenderer::addPolygon(const ListPolygon& polygon) {
    const auto index = std::uint32_t(m_pool.size());
    m_pool.push_back(polygon);
    m_boxes.push_back(polygon.box);
    return index;
}

void PriorityListRenderer::insertSorted(std::uint32_t polygon) {
    const auto at =
        std::upper_bound(m_list.begin() + std::ptrdiff_t(m_sortedFrom), m_list.end(), polygon,
                         [this](std::uint32_t a, std::uint32_t b) { return before(a, b); });
    m_list.insert(at, polygon);
}

void PriorityListRenderer::moveToFront(std::size_t k) {
    // Q to the head, P and the polygons moved before it one place back: the sorted tail loses
    // Q and stays sorted.
    const auto head = m_list.begin() + std::ptrdiff_t(m_head);
    std::rotate(head, m_list.begin() + std::ptrdiff_t(k), m_list.begin() + std::ptrdiff_t(k + 1));
    if (k >= m_sortedFrom) {
        ++m_sortedFrom;
    }
    m_pool[m_list[m_head]].moved = true;
}

void PriorityListRenderer::replaceByPieces(std::size_t k, const ListPolygon* pieces, int count) {
    m_list.erase(m_list.begin() + std::ptrdiff_t(k));
    if (k < m_sortedFrom) {
        --m_sortedFrom; // with no moved polygons the head itself joins the sorted part
    }
    for (int i = 0; i < count; ++i) {
        insertSorted(addPolygon(pieces[i]));
    }
    m_sortedFrom = std::max(m_sortedFrom, m_head + 1);
}

void PriorityListRenderer::order(FrameStats& stats) {
    StageTimer timer(stats, "order");
    const std::uint64_t splitBudget = kSplitsPerPolygon * m_list.size() + kMinSplits;
    std::uint64_t decided[5] = {}, pairs = 0, swaps = 0, cycles = 0, splits = 0;
    m_head = 0;
    m_sortedFrom = 1;
    while (m_head < m_list.size()) {
        bool again = false; // the list changed at or after the head: test the new head
        const ListPolygon* p = &m_pool[m_list[m_head]];
        const ListBox pBox = p->box;
        for (std::size_t k = m_head + 1; k < m_list.size(); ++k) {
            // The scan reads the boxes first (a compact array): most pairs end there.
            const ListBox& qBox = m_boxes[m_list[k]];
            // #33 step 3 is for the Q with Z_max(P) > Z_min(Q) only; the sorted tail has no
            // more of them after the first that fails it.
            if (qBox.wMin >= pBox.wMax) {
                if (k >= m_sortedFrom) {
                    break;
                }
                continue;
            }
            ++pairs;
            // The tests a–e in the notes' order; the first that passes decides.
            if (testA(pBox, qBox)) {
                ++decided[0];
                continue;
            }
            if (testB(pBox, qBox)) {
                ++decided[1];
                continue;
            }
            const ListPolygon& q = m_pool[m_list[k]];
            const int test = testC(*p, q) ? 2 : testD(*p, q) ? 3 : testE(*p, q) ? 4 : -1;
            if (test >= 0) {
                ++decided[test];
                continue;
            }
            // Every test failed: P may hide Q, so Q must be painted first.
            if (!q.moved) {
                moveToFront(k);
                ++swaps;
                again = true;
                break;
            }
            // Q was moved once already: a cyclic overlap.
            ++cycles;
            if (splits == splitBudget) {
                continue; // the budget is spent: the cycle stays as it is (see the header)
            }
            ListPolygon pieces[3];
            int count = 0;
            if (splitByPlane(*p, q.plane, pieces, count)) {
                replaceByPieces(m_head, pieces, count); // the notes' cut: P by Q's plane
            } else if (splitByPlane(q, p->plane, pieces, count)) {
                replaceByPieces(k, pieces, count); // P does not cross it: Q by P's plane
            } else if (splitInHalf(*p, pieces, count)) {
                replaceByPieces(m_head, pieces, count); // neither crosses: a longer cycle
            } else {
                continue; // nothing left to cut (below the coverage grid)
            }
            ++splits;
            again = true;
            break;
        }
        if (!again) {
            m_painted.push_back(m_list[m_head]);
            ++m_head;
            m_sortedFrom = std::max(m_sortedFrom, m_head + 1);
        }
    }
    static const char* const kTestNames[5] = {"tests a", "tests b", "tests c", "tests d",
                                              "tests e"};
    for (int t = 0; t < 5; ++t) {
        stats.addCount(kTestNames[t], decided[t]);
    }
    stats.addCount("overlap tests", pairs);
    stats.addCount("swaps", swaps);
    stats.addCount("cyclic overlaps", cycles);
    stats.addCount("splits", splits);
}

void PriorityListRenderer::paint(int width, int height, FrameStats& stats) {
    StageTimer timer(stats, "paint");
    m_visible.resize(width, height);
    m_visible.clear();
    // Each polygon's coverage set up once, in painting order (an empty candidate range where
    // it covers nothing).
    m_covers.resize(m_painted.size());
    ProjectedTriangle t{};
    for (std::size_t n = 0; n < m_painted.size(); ++n) {
        const ListPolygon& p = m_pool[m_painted[n]];
        for (int k = 0; k < 3; ++k) {
            t.raster[k] = Vec3d(p.x[k], p.y[k], 0);
        }
        TriangleCoverage& cover = m_covers[n];
        if (!setupCoverage(t, width, height, cover)) {
            cover.y1 = cover.y0;
        }
    }
    // Bands of rows in parallel, each painting every polygon in the list's order over its own
    // rows: a pixel ends with the last polygon covering it, whatever the bands and threads.
    const auto paintBand = [&](std::size_t band) {
        const int y0 = int(band) * kBandRows, y1 = std::min(height, y0 + kBandRows);
        for (std::size_t n = 0; n < m_painted.size(); ++n) {
            const TriangleCoverage& cover = m_covers[n];
            const int j0 = std::max(y0, cover.y0), j1 = std::min(y1, cover.y1);
            if (j0 >= j1) {
                continue;
            }
            const ListPolygon& p = m_pool[m_painted[n]];
            for (int j = j0; j < j1; ++j) {
                const double y = j + 0.5;
                for (int i = cover.x0; i < cover.x1; ++i) {
                    if (!cover.covers(i, j)) {
                        continue;
                    }
                    const double invZ = p.plane.at(i + 0.5, y);
                    if (!(invZ > 0)) {
                        continue; // a centre only inside through the vertex snapping, at the eye
                    }
                    // No depth test: whatever is painted later lies nearer (#33).
                    m_visible.set(m_visible.index(i, j), p.triangle, float(1.0 / invZ));
                }
            }
        }
    };
    const std::size_t bands = std::size_t((height + kBandRows - 1) / kBandRows);
    parallelForIn(m_arena.get(), bands, paintBand);
    stats.addCount("polygons painted", m_painted.size());
}

void PriorityListRenderer::renderFrame(const Camera& camera, Framebuffer& target,
                                       FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    m_pipeline.run(camera, stats);
    buildList(camera.width(), camera.height(), stats);
    order(stats);
    paint(camera.width(), camera.height(), stats);
    m_shading.shade(camera, m_pipeline, m_visible, target, stats);
    const std::uint64_t own = (m_pool.capacity() + m_sortedPool.capacity()) * sizeof(ListPolygon) +
                              m_boxes.capacity() * sizeof(ListBox) +
                              (m_list.capacity() + m_painted.capacity()) * sizeof(std::uint32_t) +
                              m_covers.capacity() * sizeof(TriangleCoverage);
    stats.peakBytes =
        std::max<std::uint64_t>(stats.peakBytes, m_pipeline.frameBytes() + m_visible.bytes() + own);
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sightline
