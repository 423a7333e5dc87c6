// The film-space clipping step of `weiler-atherton` (#31 step 2, "sorting on the plane"): a
// piece of a polygon cut by the clip polygon into the part inside it (the inner list) and the
// parts outside it (the outer list).
//
// Why a convex clipper and not raster/'s general Weiler–Atherton (#19): #31 says the clip
// polygon is always a copy of an *original* polygon, never a remainder, and the original
// polygons here are the pipeline's projected triangles, so the clip polygon is always convex.
// Pieces are kept convex too: the part of a convex piece outside a convex clipper is cut into
// the disjoint convex pieces P ∩ H1 ∩ … ∩ H(k−1) ∩ ¬Hk (Hk the inner half-plane of the clipper's
// edge k, #17/#18), and the part inside is P ∩ H1 ∩ … ∩ Hn. Each cut splits one piece by one line
// and computes each crossing point once for both halves, so the halves share their common edge
// exactly: the inner and outer pieces of a polygon tile it with no gap and no overlap. Convex
// pieces need no holes, no linked vertex lists and no heap allocation per cut (all points live
// in one pool reused between frames); raster/'s exact clipper (maps, per-node vectors, 256-bit
// predicates) is the right tool for arbitrary polygons with holes, but it costs microseconds
// per call and the hidden-surface loop makes thousands of calls per frame.
#pragma once

#include "core/math/Math.h"

#include <cstdint>
#include <vector>

namespace sightline {

// A convex piece of one polygon: points m_points[first, first + count) of its PiecePool, in
// either winding, with its bounding box.
struct FilmPiece {
    std::uint32_t polygon = 0; // the renderer's polygon index
    std::uint32_t first = 0;
    std::uint32_t count = 0;
    double minX = 0, minY = 0, maxX = 0, maxY = 0;
};

// A line a·x + b·y + c = 0 with (a, b) a unit vector: the value is the signed distance in
// pixels, > 0 on the kept (inner) side.
struct FilmLine {
    double a = 0, b = 0, c = 0;
    double at(const Vec2d& p) const { return a * p.x + b * p.y + c; }
};

// Points closer than this to a cutting line (pixels) count as on it: they belong to both
// halves, so rounding cannot create a piece between them.
inline constexpr double kOnLine = 1e-9;
// Pieces with less area than this (square pixels) are slivers of rounding, dropped.
inline constexpr double kSliverArea = 1e-9;

// The convex clip polygon: its edges' lines, inner side positive.
struct FilmClipper {
    std::uint32_t polygon = 0;
    int edges = 0;
    FilmLine line[3 + 61]; // a triangle, or a convex piece (the cycle fallback), up to 64 sides
    double minX = 0, minY = 0, maxX = 0, maxY = 0;
};

class PiecePool {
public:
    void clear() {
        m_points.clear();
        m_pieces.clear();
    }
    // A piece from `count` points (a convex polygon); returns its index or kNoPiece when it is
    // a sliver.
    std::uint32_t add(std::uint32_t polygon, const Vec2d* points, std::uint32_t count);
    const FilmPiece& piece(std::uint32_t k) const { return m_pieces[k]; }
    const Vec2d* points(std::uint32_t k) const { return m_points.data() + m_pieces[k].first; }
    std::size_t size() const { return m_pieces.size(); }
    std::uint64_t bytes() const {
        return m_points.capacity() * sizeof(Vec2d) + m_pieces.capacity() * sizeof(FilmPiece);
    }

    // Splits piece k by `line` into the part on the inner side (*inner) and on the outer side
    // (*outer), either kNoPiece when empty (or a sliver). A piece wholly on one side is returned
    // as itself, not copied.
    void split(std::uint32_t k, const FilmLine& line, std::uint32_t* inner, std::uint32_t* outer);

    // #31 step 2 for one piece: its part inside `clipper` (returned, or kNoPiece) and its parts
    // outside it, appended to `outside` (the piece itself when the boxes are apart).
    std::uint32_t clip(std::uint32_t k, const FilmClipper& clipper,
                       std::vector<std::uint32_t>& outside);

    static constexpr std::uint32_t kNoPiece = 0xFFFFFFFFu;

private:
    std::vector<Vec2d> m_points;
    std::vector<FilmPiece> m_pieces;
    std::vector<Vec2d> m_scratchIn, m_scratchOut; // one split's halves, reused
};

// The line through p and q, oriented so that `inside` (a point off the line) is on the inner
// side; false when p = q.
bool lineThrough(const Vec2d& p, const Vec2d& q, const Vec2d& inside, FilmLine& out);

// The clipper of a convex polygon (>= 3 points, at most 64), either winding; false when it has
// no area.
bool makeClipper(std::uint32_t polygon, const Vec2d* points, std::uint32_t count, FilmClipper& out);

// The area of a polygon (absolute value of the shoelace sum).
double polygonArea(const Vec2d* points, std::uint32_t count);

} // namespace sightline
