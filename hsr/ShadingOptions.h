// How the shared ShadingPass lights the visible surfaces of every image-space method
// (docs/hsr.md, "Shading"): the interpolation of #37 over a polygon (#38, #39) and whether
// lights are shadowed by a shadow Z-buffer (#41).
#pragma once

#include <optional>
#include <string_view>

namespace sightline {

enum class ShadingMode {
    Flat,    // #37 with the face normal at each pixel's world point
    Gouraud, // #38: #37 at the three vertices with their normals, colours interpolated
    Phong,   // #39: the vertex normals interpolated, #37 at each pixel
};

struct ShadingOptions {
    ShadingMode mode = ShadingMode::Phong;
    bool shadows = false;        // #41: one cube shadow map per point light
    int shadowResolution = 1024; // texels along each cube face's edge
    // #42's transparency coefficient t = t_min + (t_max − t_min)(1 − (1 − |n_z|)^p), with
    // t_max the material's `transmit`, n_z the component of the unit shading normal along the
    // camera's forward axis: a curved transparent surface grows opaque towards its silhouette.
    // Unset (the default): t = transmit everywhere, the ray tracer's non-refractive limit.
    std::optional<double> transparencyPower; // p > 0
    double transparencyMin = 0;              // t_min, clamped to [0, transmit]
    // gouraud: light each mesh vertex once per frame for all its triangles (the same image;
    // hsr/SharedVertexColors.h); false: once per triangle corner (for tests and timing).
    bool sharedVertexColors = true;
    // gouraud: light the corners that are not shared 16 at a time (the same image;
    // hsr/CornerLighting.h); false: one at a time (for tests and timing).
    bool simdVertexColors = true;
};

// "flat", "gouraud", "phong"; nullopt for anything else.
inline std::optional<ShadingMode> shadingModeFromName(std::string_view name) {
    if (name == "flat") {
        return ShadingMode::Flat;
    }
    if (name == "gouraud") {
        return ShadingMode::Gouraud;
    }
    if (name == "phong") {
        return ShadingMode::Phong;
    }
    return std::nullopt;
}

} // namespace sightline
