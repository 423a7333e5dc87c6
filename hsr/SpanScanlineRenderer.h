// `span-scanline`: the notes' interval (span) scanline method (#34, "Интервальные методы
// построчного сканирования"). Instead of a depth test per pixel, each scanline is cut by the
// projections of the edge crossings into intervals, and in each interval the visible polygon is
// chosen once:
//  - no polygon in the interval: the background (nothing is written);
//  - one polygon: it fills the interval;
//  - several: the one with the nearest depth at the interval's left end fills it, unless
//    another's depth crosses its own inside the interval, sign(w₁ − w₂) differing at the two
//    ends; then the interval is split at the crossing, the part before it filled, and the rest
//    decided again (case 4 of the notes).
// Preparation, the y-groups and the active polygon and edge lists are those of the scanline
// Z-buffer (ScanlineTables, ScanlineActiveLists). The edge crossings of a row are the columns
// at which the pairs' spans start and end, exact under the pixel-centre rule (ScanlineTables.h),
// so an interval is a run of whole pixels whose centres every polygon of the interval covers.
// Two lists of the active pairs, sorted by span start and by span end, are kept from row to row
// and re-sorted by insertion (a row's order is nearly the last row's; the pairs that join are
// sorted apart and merged in); a sweep over both gives the intervals and the set of polygons
// inside each.
//
// Depth along a row is w = 1/z, affine in x, so two polygons' depths cross where their w lines
// meet: x* = x_л + (w₂ − w₁)/(a₁ − a₂) from the values at the left end; the pixels whose centres
// lie before x* go to the front polygon. The result is the zbuffer's except where two polygons
// are within rounding of each other in depth (ties).
//
// Options are the zbuffer's. The #32 section plane along a row is a half-line in x for each
// polygon (the plane's value times w is affine in x), so each pair's span is first clipped to
// the pixels whose centre lies on or behind the plane.
//
// Stages: the pipeline's, "y-groups", "visibility", "shading". Counters: the pipeline's,
// "polygons drawn", "active polygons max", "active edges max", "intervals" (between crossings,
// with at least one polygon), "spans" (runs filled with one polygon), "splits at depth
// crossings".
#pragma once

#include "core/render/Renderer.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/ScanlineActiveLists.h"
#include "hsr/ScanlineSection.h"
#include "hsr/ScanlineTables.h"
#include "hsr/ShadingPass.h"
#include "hsr/VisibilityBuffer.h"
#include "hsr/ZBufferRenderer.h"

#include <cstdint>
#include <vector>

namespace sightline {

class SpanScanlineRenderer : public Renderer {
public:
    explicit SpanScanlineRenderer(ZBufferOptions options = {});

    const char* name() const override { return "span-scanline"; }
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;

    const PolygonPipeline& pipeline() const { return m_pipeline; }
    const VisibilityBuffer& visibility() const { return m_visible; }

private:
    struct RowCounts {
        std::uint64_t intervals = 0, spans = 0, splits = 0;
    };
    void scan(const Camera& camera, FrameStats& stats);
    // This row's span of each pair (clipped by the section plane) and the sorted lists; the
    // first `inherited` pairs were active on the row above.
    void prepareRow(int row, std::size_t inherited, const ScanlineSection& section);
    // The sweep over the crossings of `row`: every interval decided and filled.
    void sweepRow(int row, RowCounts& counts);
    // Interval [left, right) of `row` with the pairs in m_inside: filled front to back.
    void resolveInterval(int row, int left, int right, RowCounts& counts);
    void fill(int row, int left, int right, const ActiveEdgePair& pair);

    ZBufferOptions m_options;
    PolygonPipeline m_pipeline;
    ScanlineTables m_tables;
    ScanlineActiveLists m_active;
    // Per active pair (by its index in the lists), this row: its span after the section clip,
    // and its place in m_inside (kGone when outside the current interval).
    std::vector<int> m_start, m_end;
    std::vector<std::uint32_t> m_insideSlot;
    std::vector<std::uint32_t> m_byStart, m_byEnd; // pair indices, sorted by m_start / m_end
    std::vector<std::uint32_t> m_inside;           // the pairs covering the current interval
    std::vector<std::uint32_t> m_remap;
    std::vector<std::uint32_t> m_scratch; // merge buffer of the sorted lists
    VisibilityBuffer m_visible;
    ShadingPass m_shading;
};

} // namespace sightline
