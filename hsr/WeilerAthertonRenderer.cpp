// Weiler–Atherton hidden-surface removal (#31): see WeilerAthertonRenderer.h.
#include "hsr/WeilerAthertonRenderer.h"

#include "hsr/Coverage.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

namespace sightline {

namespace {

// Step 3's depth comparison allows this relative difference of 1/z: coplanar polygons and
// polygons meeting along an edge are not "nearer somewhere" by rounding alone.
constexpr double kDepthTolerance = 1e-7;

} // namespace

WeilerAthertonRenderer::WeilerAthertonRenderer(WeilerAthertonOptions options)
    : m_options(options), m_in(kMaxDepth + 1) {}

void WeilerAthertonRenderer::setScene(const Scene& scene, const RenderSettings& settings) {
    m_pipeline.setScene(scene, m_options.tessellation);
    m_pipeline.setThreads(settings.threads); // the same triangles, in order, for any count
    m_shading.setScene(scene, settings, m_options.shading, m_options.tessellation);
    m_flat = SceneShading(scene);
}

void WeilerAthertonRenderer::binRange(double minX, double minY, double maxX, double maxY, int& x0,
                                      int& y0, int& x1, int& y1) const {
    // The grid starts two pixels left of and above the film (the guard band is one pixel).
    auto cell = [this](double v, int count) {
        const double c = std::floor((v + 2.0) / m_binPixels);
        return int(std::clamp(c, 0.0, double(count - 1)));
    };
    x0 = cell(minX, m_binsX);
    x1 = cell(maxX, m_binsX);
    y0 = cell(minY, m_binsY);
    y1 = cell(maxY, m_binsY);
}

void WeilerAthertonRenderer::join(std::uint32_t k, std::uint32_t list) {
    if (m_member.size() < m_pool.size()) {
        m_member.resize(m_pool.size(), kDead);
        m_stamp.resize(m_pool.size(), 0);
        m_binned.resize(m_pool.size(), 0);
    }
    m_member[k] = list;
    if (list == kOuterList) {
        ++m_outerCount[m_pool.piece(k).polygon];
    }
    if (m_binned[k] != 0) {
        return; // a piece wholly inside a clipper: already in its bins
    }
    m_binned[k] = 1;
    const FilmPiece& p = m_pool.piece(k);
    int x0, y0, x1, y1;
    binRange(p.minX, p.minY, p.maxX, p.maxY, x0, y0, x1, y1);
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            m_bins[std::size_t(y * m_binsX + x)].push_back(k);
        }
    }
}

void WeilerAthertonRenderer::leave(std::uint32_t k) {
    if (m_member[k] == kOuterList) {
        --m_outerCount[m_pool.piece(k).polygon];
    }
    m_member[k] = kDead; // the bins drop it when they next meet it
}

void WeilerAthertonRenderer::prepare(int width, int height) {
    // Step 1: the projected triangles with area, the preliminary depth sort (nearest vertex
    // first), and one piece per triangle, in that order, as the first outer list.
    const std::vector<ProjectedTriangle>& triangles = m_pipeline.triangles();
    m_polygons.clear();
    for (std::uint32_t t = 0; t < triangles.size(); ++t) {
        const ProjectedTriangle& tri = triangles[t];
        if (m_shading.transparent(tri.material)) {
            continue; // #42: the ShadingPass composites them over the opaque surface
        }
        Polygon p;
        p.nearest = 0;
        for (int k = 0; k < 3; ++k) {
            p.v[k] = Vec2d(tri.raster[k].x, tri.raster[k].y);
            p.nearest = std::max(p.nearest, tri.invZ.at(p.v[k].x, p.v[k].y));
        }
        if (!(polygonArea(p.v, 3) > kSliverArea)) {
            continue; // no area on the film
        }
        p.invZ = tri.invZ;
        p.triangle = t;
        m_polygons.push_back(p);
    }
    std::stable_sort(m_polygons.begin(), m_polygons.end(),
                     [](const Polygon& a, const Polygon& b) { return a.nearest > b.nearest; });
    // Bins of about four polygons' share of the film each, 2 to 64 pixels wide.
    const double film = double(width + 4) * double(height + 4);
    m_binPixels = std::clamp(
        std::sqrt(4.0 * film / double(std::max<std::size_t>(1, m_polygons.size()))), 2.0, 64.0);
    m_binsX = int(std::ceil((width + 4) / m_binPixels));
    m_binsY = int(std::ceil((height + 4) / m_binPixels));
    m_bins.resize(std::size_t(m_binsX) * std::size_t(m_binsY));
    for (std::vector<std::uint32_t>& bin : m_bins) {
        bin.clear();
    }
    m_pool.clear();
    m_member.clear();
    m_stamp.clear();
    m_binned.clear();
    m_outerCount.assign(m_polygons.size(), 0);
    m_lists = kOuterList;
    m_stamps = 0;
    for (std::uint32_t k = 0; k < m_polygons.size(); ++k) {
        const std::uint32_t piece = m_pool.add(k, m_polygons[k].v, 3);
        if (piece != PiecePool::kNoPiece) {
            join(piece, kOuterList);
        }
    }
    m_visiblePieces.clear();
    m_ancestors.clear();
    m_counters = {};
}

bool WeilerAthertonRenderer::hiddenBy(std::uint32_t k, std::uint32_t clipPolygon) const {
    // Step 3: behind the clip polygon at every vertex of the (convex) piece, so everywhere on it.
    const InverseDepthPlane& front = m_polygons[clipPolygon].invZ;
    const InverseDepthPlane& own = m_polygons[m_pool.piece(k).polygon].invZ;
    const Vec2d* p = m_pool.points(k);
    for (std::uint32_t i = 0; i < m_pool.piece(k).count; ++i) {
        const double f = front.at(p[i].x, p[i].y), o = own.at(p[i].x, p[i].y);
        if (o > f + kDepthTolerance * std::max(std::abs(f), std::abs(o))) {
            return false; // larger 1/z: nearer here
        }
    }
    return true;
}

bool WeilerAthertonRenderer::isAncestor(std::uint32_t polygon) const {
    return std::find(m_ancestors.begin(), m_ancestors.end(), polygon) != m_ancestors.end();
}

void WeilerAthertonRenderer::emit(std::uint32_t k) {
    leave(k);
    m_visiblePieces.push_back(k);
    ++m_counters.visible;
}

void WeilerAthertonRenderer::clipList(const FilmClipper& clipper, std::uint32_t from,
                                      std::vector<std::uint32_t>* fromPieces, std::uint32_t to,
                                      std::vector<std::uint32_t>& toPieces) {
    ++m_counters.clips;
    // The pieces of `from` whose boxes meet the clipper's, through the bins (each once).
    const std::uint32_t stamp = ++m_stamps;
    m_candidates.clear();
    int x0, y0, x1, y1;
    binRange(clipper.minX, clipper.minY, clipper.maxX, clipper.maxY, x0, y0, x1, y1);
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            std::vector<std::uint32_t>& bin = m_bins[std::size_t(y * m_binsX + x)];
            std::size_t kept = 0;
            for (const std::uint32_t k : bin) {
                if (m_member[k] == kDead) {
                    continue; // removed for good: dropped from the bin
                }
                bin[kept++] = k;
                const FilmPiece& p = m_pool.piece(k);
                if (m_member[k] != from || m_stamp[k] == stamp || p.maxX < clipper.minX ||
                    p.minX > clipper.maxX || p.maxY < clipper.minY || p.minY > clipper.maxY) {
                    continue;
                }
                m_stamp[k] = stamp;
                m_candidates.push_back(k);
            }
            bin.resize(kept);
        }
    }
    // In list order (the preliminary depth order, then age), whatever the bins' order.
    std::sort(m_candidates.begin(), m_candidates.end(), [&](std::uint32_t a, std::uint32_t b) {
        const std::uint32_t pa = m_pool.piece(a).polygon, pb = m_pool.piece(b).polygon;
        return pa != pb ? pa < pb : a < b;
    });
    // Step 2: each cut into its inside part (the inner list) and outside parts (the outer).
    for (const std::uint32_t k : m_candidates) {
        m_outside.clear();
        const std::uint32_t inside = m_pool.clip(k, clipper, m_outside);
        if (m_outside.size() == 1 && m_outside[0] == k) {
            continue; // wholly outside: stays where it is
        }
        leave(k);
        for (const std::uint32_t o : m_outside) {
            join(o, from);
            if (fromPieces != nullptr) {
                fromPieces->push_back(o);
            }
            ++m_counters.outside;
        }
        if (inside != PiecePool::kNoPiece) {
            join(inside, to);
            toPieces.push_back(inside);
            ++m_counters.inside;
        }
    }
}

void WeilerAthertonRenderer::resolve(const FilmClipper& clipper, std::uint32_t from, int depth) {
    const std::uint32_t list = ++m_lists;
    std::vector<std::uint32_t>& in = m_in[std::size_t(depth + 1)];
    in.clear();
    clipList(clipper, from, &m_in[std::size_t(depth)], list, in);
    resolveInner(clipper, list, depth + 1);
}

void WeilerAthertonRenderer::resolveInner(const FilmClipper& clipper, std::uint32_t list,
                                          int depth) {
    m_counters.depth = std::max(m_counters.depth, depth);
    m_ancestors.push_back(clipper.polygon);
    std::vector<std::uint32_t>& in = m_in[std::size_t(depth)];
    // Steps 3–4 over the inner list once; pieces cut off by a recursion are appended to it and
    // met later. (Indices, not iterators: the list grows while it is walked.)
    for (std::size_t i = 0; i < in.size(); ++i) {
        const std::uint32_t k = in[i];
        if (m_member[k] != list || m_pool.piece(k).polygon == clipper.polygon) {
            continue; // gone deeper, or the clip polygon's own (output below)
        }
        // Step 3: hidden behind the clip polygon.
        if (hiddenBy(k, clipper.polygon)) {
            leave(k);
            ++m_counters.hidden;
            continue;
        }
        // Step 4: nearer somewhere: the order is violated.
        ++m_counters.violations;
        const std::uint32_t v = m_pool.piece(k).polygon;
        if (depth + 1 >= kMaxDepth) {
            emit(k);  // the bound: output as it is, over the clip polygon's (never reached in
            continue; // the tests)
        }
        if (isAncestor(v)) {
            splitCycle(clipper.polygon, k, list, depth);
        } else {
            FilmClipper next;
            if (makeClipper(v, m_polygons[v].v, 3, next)) { // always: prepare() kept area
                resolve(next, list, depth);
            }
        }
        // Piece k lay inside v's outline, so it has gone deeper; should rounding keep it here,
        // it is dropped so that the walk always advances.
        if (m_member[k] == list) {
            leave(k);
            ++m_counters.hidden;
        }
    }
    // Step 5: what is left of the list is the clip polygon's own: visible.
    for (const std::uint32_t k : in) {
        if (m_member[k] == list) {
            emit(k);
        }
    }
    m_ancestors.pop_back();
}

void WeilerAthertonRenderer::splitCycle(std::uint32_t clipPolygon, std::uint32_t k,
                                        std::uint32_t list, int depth) {
    // Piece k (of polygon q, a clip polygon further up) and the clip polygon are each nearer
    // somewhere inside both outlines: they interpenetrate (or tie). The film line where their
    // 1/z planes are equal is the projection of the planes' intersection; q's piece is cut
    // there (#31's last remark) and the part where q is nearer becomes the clip polygon.
    const std::uint32_t q = m_pool.piece(k).polygon;
    const InverseDepthPlane& a = m_polygons[q].invZ;
    const InverseDepthPlane& b = m_polygons[clipPolygon].invZ;
    std::uint32_t nearer = k, farther = PiecePool::kNoPiece;
    const double da = a.a - b.a, db = a.b - b.b, dc = a.c - b.c;
    const double length = std::hypot(da, db);
    if (length > 0) { // else parallel planes: q is nearer on the whole piece
        const FilmLine line{da / length, db / length, dc / length}; // > 0 where q is nearer
        m_pool.split(k, line, &nearer, &farther);
    }
    if (nearer == PiecePool::kNoPiece) { // q is nearer nowhere on this piece: hidden
        leave(k);
        ++m_counters.hidden;
        return;
    }
    std::vector<std::uint32_t>& in = m_in[std::size_t(depth)];
    if (nearer != k) {
        leave(k);
        if (farther != PiecePool::kNoPiece) { // met later in the walk: hidden there
            join(farther, list);
            in.push_back(farther);
        }
    }
    FilmClipper clipper;
    if (nearer == PiecePool::kNoPiece ||
        !makeClipper(q, m_pool.points(nearer), m_pool.piece(nearer).count, clipper)) {
        if (nearer == k) {
            leave(k); // a new part was never on a list
        }
        ++m_counters.hidden; // nearer only by rounding, or a piece too complex to clip by
        return;
    }
    if (nearer != k) {
        join(nearer, list);
        in.push_back(nearer);
    }
    resolve(clipper, list, depth);
}

void WeilerAthertonRenderer::rasterise(int width, int height) {
    // Each visible piece, fan-triangulated, by the coverage rule; Z from its polygon's exact
    // plane at the pixel centre. The pieces are disjoint, so no depth test is needed.
    const std::vector<ProjectedTriangle>& triangles = m_pipeline.triangles();
    for (const std::uint32_t k : m_visiblePieces) {
        const Polygon& polygon = m_polygons[m_pool.piece(k).polygon];
        ProjectedTriangle fan = triangles[polygon.triangle];
        const Vec2d* p = m_pool.points(k);
        for (std::uint32_t i = 1; i + 1 < m_pool.piece(k).count; ++i) {
            const Vec2d* corner[3] = {&p[0], &p[i], &p[i + 1]};
            for (int c = 0; c < 3; ++c) {
                fan.raster[c].x = corner[c]->x;
                fan.raster[c].y = corner[c]->y;
            }
            TriangleCoverage cover;
            if (!setupCoverage(fan, width, height, cover)) {
                continue;
            }
            for (int j = cover.y0; j < cover.y1; ++j) {
                for (int x = cover.x0; x < cover.x1; ++x) {
                    if (!cover.covers(x, j)) {
                        continue;
                    }
                    const double invZ = polygon.invZ.at(x + 0.5, j + 0.5);
                    if (invZ > 0) { // else inside only through the vertex snapping, at the eye
                        m_visible.set(m_visible.index(x, j), polygon.triangle, float(1.0 / invZ));
                    }
                }
            }
        }
    }
}

void WeilerAthertonRenderer::shadeVectors(const Camera& camera) {
    // The output polygons with #37's model at each piece's centre and its face normal (flat);
    // the same functions the ShadingPass evaluates, without shadows.
    const FilmMapping& film = m_pipeline.film();
    const std::vector<ProjectedTriangle>& triangles = m_pipeline.triangles();
    const std::vector<SceneTriangle>& scene = m_pipeline.sceneTriangles();
    m_vectors.width = camera.width();
    m_vectors.height = camera.height();
    m_vectors.segments.clear();
    m_vectors.polygons.resize(m_visiblePieces.size()); // keeps each one's point capacity
    for (std::size_t n = 0; n < m_visiblePieces.size(); ++n) {
        const std::uint32_t k = m_visiblePieces[n];
        const Polygon& polygon = m_polygons[m_pool.piece(k).polygon];
        const SceneTriangle& source = scene[triangles[polygon.triangle].source];
        const Vec2d* p = m_pool.points(k);
        const std::uint32_t count = m_pool.piece(k).count;
        FilmPolygon& out = m_vectors.polygons[n];
        out.objectId = source.objectId;
        out.hole = false;
        out.points.assign(p, p + count);
        Vec2d centre(0.0);
        for (std::uint32_t i = 0; i < count; ++i) {
            centre += p[i];
        }
        centre /= double(count);
        const double invZ = std::max(polygon.invZ.at(centre.x, centre.y), polygon.nearest * 1e-6);
        const Vec3d world = film.worldPoint(centre.x, centre.y, 1.0 / invZ);
        const Vec3f dir = normalizedOr(Vec3f(world - film.eye), Vec3f(film.forward));
        const FacedNormals normals = faceNormals(source.faceNormal, dir);
        const ShadingMaterial& m = m_flat.materials()[std::size_t(source.material)];
        const Vec3f wf(world);
        const Vec3f colour = surfaceColor(m, wf, normals.geometricNormal);
        Vec3f rgb = ambientTerm(m_flat.ambient(), m, colour);
        for (const ShadingLight& light : m_flat.lights()) {
            const Vec3f toLight = normalizedOr(light.position - wf, normals.geometricNormal);
            if (const auto local =
                    localTerm(m, colour, normals.normal, normals.geometricNormal, toLight, -dir)) {
                rgb += light.color * *local;
            }
        }
        out.rgb = rgb;
    }
}

void WeilerAthertonRenderer::renderFrame(const Camera& camera, Framebuffer& target,
                                         FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    m_pipeline.run(camera, stats);
    {
        StageTimer timer(stats, "sort");
        prepare(camera.width(), camera.height());
    }
    {
        StageTimer timer(stats, "film clip");
        // Steps 2–6: the outer list's front piece is always one of the nearest polygon (in
        // the preliminary order) that still has pieces on it; that polygon clips the list.
        for (std::uint32_t polygon = 0; polygon < m_polygons.size(); ++polygon) {
            if (m_outerCount[polygon] == 0) {
                continue; // all of it already inside earlier clip polygons
            }
            FilmClipper clipper;
            if (!makeClipper(polygon, m_polygons[polygon].v, 3, clipper)) {
                continue; // cannot happen: prepare() kept only triangles with area
            }
            const std::uint32_t list = ++m_lists;
            m_in[0].clear();
            clipList(clipper, kOuterList, nullptr, list, m_in[0]);
            resolveInner(clipper, list, 0);
        }
    }
    {
        StageTimer timer(stats, "raster");
        m_visible.resize(camera.width(), camera.height());
        m_visible.clear();
        rasterise(camera.width(), camera.height());
    }
    {
        StageTimer timer(stats, "shading");
        shadeVectors(camera);
    }
    stats.addCount("clip polygons", m_counters.clips);
    stats.addCount("pieces inside", m_counters.inside);
    stats.addCount("pieces outside", m_counters.outside);
    stats.addCount("hidden removed", m_counters.hidden);
    stats.addCount("order violations", m_counters.violations);
    stats.addCount("recursion depth", std::uint64_t(m_counters.depth));
    stats.addCount("visible pieces", m_counters.visible);
    m_shading.shade(camera, m_pipeline, m_visible, target, stats);
    std::uint64_t own = m_polygons.capacity() * sizeof(Polygon) + m_pool.bytes() +
                        (m_member.capacity() + m_stamp.capacity() + m_outerCount.capacity() +
                         m_binned.capacity() / 4 + m_candidates.capacity() + m_outside.capacity() +
                         m_ancestors.capacity() + m_visiblePieces.capacity()) *
                            sizeof(std::uint32_t);
    for (const std::vector<std::uint32_t>& level : m_in) {
        own += level.capacity() * sizeof(std::uint32_t);
    }
    for (const std::vector<std::uint32_t>& bin : m_bins) {
        own += bin.capacity() * sizeof(std::uint32_t);
    }
    stats.peakBytes =
        std::max<std::uint64_t>(stats.peakBytes, m_pipeline.frameBytes() + m_visible.bytes() + own);
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sightline
