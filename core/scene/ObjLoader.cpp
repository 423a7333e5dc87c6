#include "core/scene/ObjLoader.h"

#include "core/scene/SceneError.h"

#include <tiny_obj_loader.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>

namespace sightline {

namespace {

std::string firstLine(const std::string& text) {
    std::string line = text.substr(0, text.find('\n'));
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) {
        line.pop_back();
    }
    return line;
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
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(name, config) || !reader.Error().empty()) {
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
