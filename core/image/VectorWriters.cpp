#include "core/image/VectorWriters.h"

#include "core/image/AtomicFile.h"
#include "core/image/PngWriter.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <ostream>

namespace sightline {

namespace {

// The whole text through an AtomicFile, the stream checked before the rename.
void writeText(const std::filesystem::path& path, const std::string& text) {
    writeFileAtomically(
        path, [&](std::ostream& out) { out.write(text.data(), std::streamsize(text.size())); });
}

std::string svgColour(const Vec3d& linear) {
    char text[16];
    std::snprintf(text, sizeof text, "#%02x%02x%02x", linearToSrgb8(float(linear.x)),
                  linearToSrgb8(float(linear.y)), linearToSrgb8(float(linear.z)));
    return text;
}

// Coordinates in pixels with enough digits for any film up to 16384 pixels wide.
void appendNumber(std::string& out, double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4f", v);
    out += text;
}

} // namespace

Vec3d materialColour(const Scene& scene, std::uint32_t objectId) {
    if (objectId == 0 || objectId > scene.objects.size()) {
        return Vec3d(1);
    }
    const std::size_t m = std::size_t(scene.objects[objectId - 1].material);
    return m < scene.materials.size() ? scene.materials[m].color : Vec3d(1);
}

void writeLinesJson(const std::filesystem::path& path, const VectorFrame& vectors) {
    nlohmann::json segments = nlohmann::json::array();
    for (const LineSegment& s : vectors.segments) {
        segments.push_back({{"object", s.objectId},
                            {"kind", lineKindName(s.kind)},
                            {"visible", s.visible},
                            {"a", {s.a.x, s.a.y, s.a.z}},
                            {"b", {s.b.x, s.b.y, s.b.z}}});
    }
    writeText(path, nlohmann::json{{"segments", std::move(segments)}}.dump(1) + "\n");
}

bool clipToFront(const Camera& camera, Vec3d& a, Vec3d& b, double nearDepth) {
    const double da = camera.depth(a) - nearDepth;
    const double db = camera.depth(b) - nearDepth;
    if (da < 0 && db < 0) {
        return false;
    }
    if (da < 0) {
        a += (b - a) * (da / (da - db));
    } else if (db < 0) {
        b += (a - b) * (db / (db - da));
    }
    return true;
}

std::string svgDocument(const VectorFrame& vectors, const Camera& camera, const Scene& scene) {
    const int w = camera.width();
    const int h = camera.height();
    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                      std::to_string(w) + "\" height=\"" + std::to_string(h) + "\" viewBox=\"0 0 " +
                      std::to_string(w) + " " + std::to_string(h) + "\">\n";
    out += "<rect width=\"" + std::to_string(w) + "\" height=\"" + std::to_string(h) +
           "\" fill=\"" + svgColour(scene.background) + "\"/>\n";

    // Polygons: an outer loop and the holes after it make one path, filled even-odd.
    for (std::size_t i = 0; i < vectors.polygons.size();) {
        const FilmPolygon& outer = vectors.polygons[i];
        out += "<path fill-rule=\"evenodd\" fill=\"" + svgColour(Vec3d(outer.rgb)) + "\" d=\"";
        do {
            const FilmPolygon& loop = vectors.polygons[i];
            char command = 'M';
            for (const Vec2d& p : loop.points) {
                out += command;
                appendNumber(out, p.x);
                out += ' ';
                appendNumber(out, p.y);
                command = 'L';
            }
            out += 'Z';
            ++i;
        } while (i < vectors.polygons.size() && vectors.polygons[i].hole);
        out += "\"/>\n";
    }

    // Visible segments, projected after the part behind the eye is cut away.
    const double nearDepth = 1e-6;
    for (const LineSegment& s : vectors.segments) {
        Vec3d a = s.a, b = s.b;
        if (!s.visible || !clipToFront(camera, a, b, nearDepth)) {
            continue;
        }
        const Vec3d pa = camera.toRaster(a);
        const Vec3d pb = camera.toRaster(b);
        out += "<line x1=\"";
        appendNumber(out, pa.x);
        out += "\" y1=\"";
        appendNumber(out, pa.y);
        out += "\" x2=\"";
        appendNumber(out, pb.x);
        out += "\" y2=\"";
        appendNumber(out, pb.y);
        out += "\" stroke=\"" + svgColour(materialColour(scene, s.objectId)) +
               "\" stroke-width=\"1\" stroke-linecap=\"round\"/>\n";
    }
    out += "</svg>\n";
    return out;
}

void writeSvg(const std::filesystem::path& path, const VectorFrame& vectors, const Camera& camera,
              const Scene& scene) {
    writeText(path, svgDocument(vectors, camera, scene));
}

} // namespace sightline
