// The one pass that turns a VisibilityBuffer into the Framebuffer, for every image-space
// method: per pixel with a visible triangle, the world point there, the #37 illumination of
// its material, Z, the normal N and the objectId; elsewhere the background (A = 0, Z = +inf).
//
// Shading now is flat #37 (the face normal, no shadows, no recursive terms):
//   I = ambient·ka·C + Σ_lights color_l·(kd·C·(n·L) + ks·(R·V)^shininess),
// n the face normal turned towards the eye (a surface seen from behind, e.g. an open quadric
// from inside, is lit on the side the eye sees), C the material's colour or checker cell at
// the world point, terms with n·L ≤ 0 or R·V ≤ 0 left out. N is that same eye-facing normal.
// Pixels are independent, so the pass runs in tiles on the TileScheduler: the image is the
// same for any thread count and tile size.
#pragma once

#include "core/image/Framebuffer.h"
#include "core/render/Renderer.h"
#include "core/render/TileScheduler.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/VisibilityBuffer.h"

#include <memory>
#include <vector>

namespace sightline {

class ShadingPass {
public:
    void setScene(const Scene& scene, const RenderSettings& settings);
    // Writes every pixel of `target` (sized like `visible`); times itself as "shading".
    void shade(const Camera& camera, const PolygonPipeline& pipeline,
               const VisibilityBuffer& visible, Framebuffer& target, FrameStats& stats);

private:
    std::vector<Material> m_materials;
    std::vector<PointLight> m_lights;
    Vec3d m_ambient{1};
    Vec3f m_background{0};
    std::unique_ptr<TileScheduler> m_tiles;
};

} // namespace sightline
