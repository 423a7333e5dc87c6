// Film-space convex clipping for #31 step 2: see WeilerAthertonClip.h.
#include "hsr/WeilerAthertonClip.h"

#include <algorithm>
#include <cmath>

namespace sightline {

double polygonArea(const Vec2d* points, std::uint32_t count) {
    double twice = 0;
    for (std::uint32_t i = 0; i < count; ++i) {
        const Vec2d& p = points[i];
        const Vec2d& q = points[(i + 1) % count];
        twice += p.x * q.y - p.y * q.x;
    }
    return std::abs(twice) * 0.5;
}

bool lineThrough(const Vec2d& p, const Vec2d& q, const Vec2d& inside, FilmLine& out) {
    const double dx = q.x - p.x, dy = q.y - p.y;
    const double length = std::hypot(dx, dy);
    if (!(length > 0)) {
        return false;
    }
    out.a = -dy / length;
    out.b = dx / length;
    out.c = -(out.a * p.x + out.b * p.y);
    if (out.at(inside) < 0) {
        out.a = -out.a;
        out.b = -out.b;
        out.c = -out.c;
    }
    return true;
}

bool makeClipper(std::uint32_t polygon, const Vec2d* points, std::uint32_t count,
                 FilmClipper& out) {
    constexpr std::uint32_t kMaxEdges = sizeof(out.line) / sizeof(out.line[0]);
    if (count < 3 || count > kMaxEdges || !(polygonArea(points, count) > kSliverArea)) {
        return false;
    }
    // The centroid of the vertices is inside a convex polygon: it orients every edge line.
    Vec2d centre(0.0);
    for (std::uint32_t i = 0; i < count; ++i) {
        centre += points[i];
    }
    centre /= double(count);
    out.polygon = polygon;
    out.edges = 0;
    out.minX = out.maxX = points[0].x;
    out.minY = out.maxY = points[0].y;
    for (std::uint32_t i = 0; i < count; ++i) {
        const Vec2d& p = points[i];
        out.minX = std::min(out.minX, p.x);
        out.maxX = std::max(out.maxX, p.x);
        out.minY = std::min(out.minY, p.y);
        out.maxY = std::max(out.maxY, p.y);
        if (lineThrough(p, points[(i + 1) % count], centre, out.line[out.edges])) {
            ++out.edges;
        }
    }
    return out.edges >= 3;
}

std::uint32_t PiecePool::add(std::uint32_t polygon, const Vec2d* points, std::uint32_t count) {
    if (count < 3 || !(polygonArea(points, count) > kSliverArea)) {
        return kNoPiece;
    }
    FilmPiece piece;
    piece.polygon = polygon;
    piece.first = std::uint32_t(m_points.size());
    piece.count = count;
    piece.minX = piece.maxX = points[0].x;
    piece.minY = piece.maxY = points[0].y;
    for (std::uint32_t i = 0; i < count; ++i) {
        piece.minX = std::min(piece.minX, points[i].x);
        piece.maxX = std::max(piece.maxX, points[i].x);
        piece.minY = std::min(piece.minY, points[i].y);
        piece.maxY = std::max(piece.maxY, points[i].y);
        m_points.push_back(points[i]);
    }
    m_pieces.push_back(piece);
    return std::uint32_t(m_pieces.size() - 1);
}

void PiecePool::split(std::uint32_t k, const FilmLine& line, std::uint32_t* inner,
                      std::uint32_t* outer) {
    const FilmPiece piece = m_pieces[k]; // a copy: add() may move the array
    bool anyIn = false, anyOut = false;
    for (std::uint32_t i = 0; i < piece.count; ++i) {
        const double d = line.at(m_points[piece.first + i]);
        anyIn |= d > kOnLine;
        anyOut |= d < -kOnLine;
    }
    if (!anyOut || !anyIn) {
        *inner = anyOut ? kNoPiece : k;
        *outer = anyOut ? k : kNoPiece;
        return;
    }
    // #18's edge-by-edge step for one line, keeping both halves: a vertex on the line goes to
    // both, an edge crossing it gives one point that both halves take.
    m_scratchIn.clear();
    m_scratchOut.clear();
    for (std::uint32_t i = 0; i < piece.count; ++i) {
        const Vec2d p = m_points[piece.first + i];
        const Vec2d q = m_points[piece.first + (i + 1) % piece.count];
        const double dp = line.at(p), dq = line.at(q);
        const int sp = dp > kOnLine ? 1 : dp < -kOnLine ? -1 : 0;
        const int sq = dq > kOnLine ? 1 : dq < -kOnLine ? -1 : 0;
        if (sp >= 0) {
            m_scratchIn.push_back(p);
        }
        if (sp <= 0) {
            m_scratchOut.push_back(p);
        }
        if (sp * sq < 0) {
            const Vec2d x = p + (dp / (dp - dq)) * (q - p);
            m_scratchIn.push_back(x);
            m_scratchOut.push_back(x);
        }
    }
    *inner = add(piece.polygon, m_scratchIn.data(), std::uint32_t(m_scratchIn.size()));
    *outer = add(piece.polygon, m_scratchOut.data(), std::uint32_t(m_scratchOut.size()));
}

std::uint32_t PiecePool::clip(std::uint32_t k, const FilmClipper& clipper,
                              std::vector<std::uint32_t>& outside) {
    {
        const FilmPiece& p = m_pieces[k];
        if (p.maxX < clipper.minX || p.minX > clipper.maxX || p.maxY < clipper.minY ||
            p.minY > clipper.maxY) {
            outside.push_back(k); // the boxes are apart: wholly outside
            return kNoPiece;
        }
    }
    // P ∩ H1 ∩ … ∩ H(e−1) ∩ ¬He goes to the outer list for each edge e, what is left is inside.
    std::uint32_t rest = k;
    for (int e = 0; e < clipper.edges && rest != kNoPiece; ++e) {
        std::uint32_t in = kNoPiece, out = kNoPiece;
        split(rest, clipper.line[e], &in, &out);
        if (out != kNoPiece) {
            outside.push_back(out);
        }
        rest = in;
    }
    return rest;
}

} // namespace sightline
