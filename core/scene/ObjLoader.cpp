#include "core/scene/ObjLoader.h"

#include "core/scene/SceneError.h"

#include <tiny_obj_loader.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <vector>

namespace sightline {

namespace {

std::string firstLine(const std::string& text) {
    std::string line = text.substr(0, text.find('\n'));
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) {
        line.pop_back();
    }
    return line;
}

// The tokens of one line, split at blanks.
std::vector<std::string_view> tokensOf(std::string_view line) {
    std::vector<std::string_view> tokens;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) {
            ++i;
        }
        std::size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') {
            ++j;
        }
        if (j > i) {
            tokens.push_back(line.substr(i, j - i));
        }
        i = j;
    }
    return tokens;
}

// What tinyobjloader accepts without a word: a coordinate that is not a number ("nan", "inf",
// "1e999", "x") read as 0 or infinity, a face index past 32 bits that wraps, a NUL byte, and a
// polygon so large that its triangulation (quadratic in its vertices) takes minutes. One pass
// over the text, before tinyobjloader parses it.
void checkObjText(const std::string& text, const std::string& name) {
    std::size_t begin = 0, lineNumber = 0;
    while (begin < text.size()) {
        std::size_t end = text.find('\n', begin);
        if (end == std::string::npos) {
            end = text.size();
        }
        ++lineNumber;
        const std::string_view line(text.data() + begin, end - begin);
        begin = end + 1;
        const auto fail = [&](const std::string& problem) {
            throw InputError(name + ":" + std::to_string(lineNumber) + ": " + problem);
        };
        if (line.find('\0') != std::string_view::npos) {
            fail("a NUL byte in the file (an OBJ file is text)");
        }
        const std::vector<std::string_view> tokens = tokensOf(line);
        if (tokens.empty() || tokens[0][0] == '#') {
            continue;
        }
        if (tokens[0] == "v" || tokens[0] == "vn") {
            if (tokens.size() < 4) {
                fail("'" + std::string(tokens[0]) + "' needs 3 coordinates");
            }
            for (std::size_t k = 1; k < 4; ++k) {
                const std::string number(tokens[k].substr(0, 64));
                char* stop = nullptr;
                const double v = std::strtod(number.c_str(), &stop);
                if (tokens[k].size() > 64 || stop != number.c_str() + number.size() ||
                    !std::isfinite(v) || std::abs(v) > kMaxObjCoordinate) {
                    fail("coordinate '" + number +
                         "' is not a finite number of magnitude at most 1e30");
                }
            }
        } else if (tokens[0] == "f") {
            if (tokens.size() - 1 > kMaxObjPolygonVertices) {
                fail("a face of " + std::to_string(tokens.size() - 1) + " vertices (at most " +
                     std::to_string(kMaxObjPolygonVertices) + ")");
            }
            for (std::size_t k = 1; k < tokens.size(); ++k) {
                // v, v/vt, v//vn, v/vt/vn: every index an integer that fits 32 bits (tinyobjloader
                // reports a zero; one past 32 bits would wrap).
                std::string_view rest = tokens[k];
                for (int part = 0; part < 3 && !rest.empty(); ++part) {
                    const std::size_t slash = rest.find('/');
                    const std::string_view index = rest.substr(0, slash);
                    rest = slash == std::string_view::npos ? std::string_view()
                                                           : rest.substr(slash + 1);
                    if (index.empty() && part > 0) {
                        continue; // v//vn
                    }
                    long long value = 0;
                    const char* first = index.data() + (!index.empty() && index[0] == '-' ? 1 : 0);
                    const auto [stop, err] =
                        std::from_chars(first, index.data() + index.size(), value);
                    if (err != std::errc() || stop != index.data() + index.size() || value < 0 ||
                        value > kMaxObjIndex) {
                        fail("face index '" + std::string(index.substr(0, 64)) +
                             "' is not an integer of magnitude at most " +
                             std::to_string(kMaxObjIndex));
                    }
                }
            }
        }
    }
}

} // namespace

TriangleMesh loadObj(const std::filesystem::path& path) {
    const std::string name = path.string();
    // Only regular files: a FIFO or a device named by a scene (e.g. "/dev/zero") would block
    // or never end. Checked before anything opens the path, since opening a FIFO blocks.
    {
        std::error_code ec;
        const auto status = std::filesystem::status(path, ec);
        if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
            !std::filesystem::is_directory(status)) {
            throw InputError(name + ": not a regular file");
        }
    }
    // tinyobjloader reports a missing file without the reason; check first for a clear one.
    {
        std::ifstream probe(path);
        if (!probe) {
            throw InputError(name + ": cannot open OBJ file (" + std::strerror(errno) + ")");
        }
    }
    if (std::filesystem::is_directory(path)) {
        throw InputError(name + ": is a directory, not an OBJ file");
    }

    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    config.mtl_search_path = ""; // materials come from the scene file, not from MTL files
    std::string text;
    {
        std::ifstream in(path, std::ios::binary);
        std::ostringstream all;
        all << in.rdbuf();
        text = all.str();
    }
    checkObjText(text, name);
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(text, "", config) || !reader.Error().empty()) {
        throw InputError(name + ": malformed OBJ: " + firstLine(reader.Error()));
    }

    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const std::size_t vertexCount = attrib.vertices.size() / 3;
    const std::size_t normalCount = attrib.normals.size() / 3;
    for (float c : attrib.vertices) {
        if (!std::isfinite(c)) {
            throw InputError(name + ": a vertex coordinate is not a finite number");
        }
    }

    // Vertices are keyed by (position, normal) index pairs, so a vertex shared by faces with
    // the same normal stays shared.
    TriangleMesh mesh;
    std::map<std::pair<int, int>, std::uint32_t> remap;
    bool allHaveNormals = normalCount > 0;
    std::size_t faceNumber = 0;
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        const auto& indices = shape.mesh.indices;
        for (std::size_t f = 0; f + 2 < indices.size(); f += 3) {
            ++faceNumber;
            std::array<std::uint32_t, 3> tri{};
            for (int k = 0; k < 3; ++k) {
                const tinyobj::index_t& idx = indices[f + k];
                if (idx.vertex_index < 0 || std::size_t(idx.vertex_index) >= vertexCount) {
                    throw InputError(name + ": triangle " + std::to_string(faceNumber) +
                                     ": vertex index " + std::to_string(idx.vertex_index + 1) +
                                     " is out of range (the file has " +
                                     std::to_string(vertexCount) + " vertices)");
                }
                if (idx.normal_index >= 0 && std::size_t(idx.normal_index) >= normalCount) {
                    throw InputError(name + ": triangle " + std::to_string(faceNumber) +
                                     ": normal index " + std::to_string(idx.normal_index + 1) +
                                     " is out of range (the file has " +
                                     std::to_string(normalCount) + " normals)");
                }
                allHaveNormals = allHaveNormals && idx.normal_index >= 0;
                const auto key = std::make_pair(idx.vertex_index, idx.normal_index);
                auto [it, inserted] = remap.try_emplace(key, std::uint32_t(mesh.positions.size()));
                if (inserted) {
                    const float* v = &attrib.vertices[3 * std::size_t(idx.vertex_index)];
                    mesh.positions.emplace_back(v[0], v[1], v[2]);
                    if (idx.normal_index >= 0) {
                        const float* n = &attrib.normals[3 * std::size_t(idx.normal_index)];
                        mesh.normals.emplace_back(n[0], n[1], n[2]);
                    } else {
                        mesh.normals.emplace_back(0.0f);
                    }
                }
                tri[k] = it->second;
            }
            mesh.triangles.push_back(tri);
        }
    }
    if (mesh.triangles.empty()) {
        throw InputError(name + ": the OBJ file has no faces");
    }
    // Normals that are missing for some vertices, zero or not finite are not usable: fall back
    // to none (the scene decides between flat and averaged normals).
    bool usable = allHaveNormals;
    for (Vec3f& n : mesh.normals) {
        const float len = glm::length(n);
        if (!std::isfinite(len) || len == 0.0f) {
            usable = false;
            break;
        }
        n /= len;
    }
    if (!usable) {
        mesh.normals.clear();
    }
    return mesh;
}

} // namespace sightline
